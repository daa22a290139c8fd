//! Errors while assembling a build context ([`ContextError`]), shared by the
//! context, its Dockerfile includes and its wheels.

use std::path::{Path, PathBuf};

use thiserror::Error;

/// Errors while assembling a build context.
#[derive(Debug, Error)]
pub enum ContextError {
    #[error("no build context {path}: expected a folder with a Dockerfile (image names are folders under dockerfiles/)")]
    Missing { path: PathBuf },
    #[error("cannot read {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}:{line}: {message}")]
    Dockerfile {
        path: PathBuf,
        line: usize,
        message: String,
    },
    #[error("{path}: {message}")]
    ContextYaml { path: PathBuf, message: String },
    /// A host file of `path` (context.yaml) is not there: `file`, which its
    /// hint (in `message`) or evalctl itself makes.
    #[error("{path}: {message}")]
    HostFileMissing {
        path: PathBuf,
        file: PathBuf,
        message: String,
    },
    #[error("wheel {file}: {message}")]
    Wheel { file: String, message: String },
    #[error("source {name}: {message}")]
    Source { name: String, message: String },
}

pub(super) fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> ContextError + '_ {
    move |source| ContextError::Io {
        path: path.to_path_buf(),
        source,
    }
}

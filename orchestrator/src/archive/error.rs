//! Why an archive was refused ([`ArchiveError`]).

use std::path::{Path, PathBuf};

use thiserror::Error;

/// Why an archive was refused.
#[derive(Debug, Error)]
pub enum ArchiveError {
    #[error("refused entry `{entry}`: {reason}")]
    Refused { entry: String, reason: String },
    #[error("refused: extracting would exceed {limit} bytes (decompression bomb?)")]
    TooLarge { limit: u64 },
    #[error("refused: more than {limit} entries")]
    TooManyEntries { limit: u64 },
    #[error("target {0} already exists")]
    Exists(PathBuf),
    #[error("unknown archive format (expected .tar, .tar.gz/.tgz or .zip)")]
    UnknownFormat,
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("zip: {0}")]
    Zip(#[from] zip::result::ZipError),
}

pub(super) fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> ArchiveError + '_ {
    move |source| ArchiveError::Io {
        path: path.to_path_buf(),
        source,
    }
}

//! An image as evalctl sees it, whichever half (context or engine) deals
//! with it: the labels it carries, whether a reference names a build context,
//! what ensuring it did, its row in `images list`, and the stage's errors.

use std::path::PathBuf;

use thiserror::Error;

use super::context_error::ContextError;

/// The base image evalctl bootstraps and its own images build on.
pub const BASE_IMAGE: &str = "evalctl/base:bookworm";
/// Label on every image evalctl builds: the context name.
pub const LABEL_IMAGE: &str = "evalctl.image";
/// Label on every image evalctl builds: the full context hash.
pub const LABEL_HASH: &str = "evalctl.context_hash";
/// Label on every image evalctl builds: its pinned inputs — upstream
/// sources, wheels, host files — as a JSON list of
/// [`crate::store::resources::Pinned`] (run.json `provenance.image.sources`).
pub const LABEL_SOURCES: &str = "evalctl.sources";
/// Label on an image that holds an ORB vocabulary: its sha256.
pub const LABEL_VOCABULARY: &str = "evalctl.vocabulary_sha256";

/// Errors of the images stage.
#[derive(Debug, Error)]
pub enum ImageError {
    #[error(transparent)]
    Context(#[from] ContextError),
    #[error("cannot reach the Docker engine ({0}); start dockerd (see .ci/setup.d/20-docker.sh) or set DOCKER_HOST")]
    Connect(String),
    #[cfg(feature = "docker")]
    #[error("Docker engine: {0}")]
    Engine(#[from] bollard::errors::Error),
    #[error("building {tag} failed: {message}\n  full build output: {log}")]
    Build {
        tag: String,
        message: String,
        log: PathBuf,
    },
    #[error("cannot write {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("bootstrap: {0}")]
    Bootstrap(String),
    /// A source could not be fetched or extracted (the text names it, its
    /// URLs and the mirror option).
    #[error("{0}")]
    Source(String),
}

/// Whether an image reference names a build context (`orb_slam3_wheel`)
/// rather than a full image reference (`ubuntu:20.04`, `evalctl/x:abc`).
pub fn is_context_name(image: &str) -> bool {
    !image.contains(':') && !image.contains('/')
}

/// What [`super::Images::ensure`] did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum BuildOutcome {
    /// The tag already existed: no build was invoked.
    Cached { tag: String, id: String },
    /// A build ran; its output is in `log`.
    Built {
        tag: String,
        id: String,
        log: PathBuf,
    },
}

impl BuildOutcome {
    pub fn tag(&self) -> &str {
        match self {
            BuildOutcome::Cached { tag, .. } | BuildOutcome::Built { tag, .. } => tag,
        }
    }
    /// The image ID (`sha256:…`), recorded in run.json as the image digest.
    pub fn id(&self) -> &str {
        match self {
            BuildOutcome::Cached { id, .. } | BuildOutcome::Built { id, .. } => id,
        }
    }
}

/// One image evalctl built, as `images list` shows it.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct ImageRow {
    pub name: String,
    pub tag: String,
    pub id: String,
    pub size: i64,
    pub created: i64,
    /// Whether the tag matches the context as it is in the repository now.
    pub current: bool,
}

//! Images: one Docker image per algorithm, built by evalctl through the Docker
//! Engine API (bollard), tagged by the content of its build context.
//!
//! An image is named after its build context folder `dockerfiles/<name>/`. The
//! context ([`context`]) is that folder + `runners/<runner>/` +
//! `runners/common/` (+ pinned wheels, [`wheels`]), and the tag is
//! `evalctl/<name>:<hash>` over the context and the build arguments. So
//! [`Images::ensure`] first asks the engine whether the tag exists
//! (`inspect_image`): an unchanged algorithm is never rebuilt and a changed one
//! always is, without any bookkeeping file that could go stale.
//!
//! Builds use the legacy builder (BuildKit needs buildx, absent here); the
//! engine's output streams to `<log_dir>/<name>-<hash16>.log` (written under a
//! temporary name and renamed when the build ends) with an indicatif line
//! showing the current `Step n/m`. A failed build is an error naming the log.
//!
//! Upstream sources (`images.<name>.sources` in algorithms.yaml) are fetched
//! on the host before a build ([`sources`]) and put into the context; the
//! build itself needs no network beyond Debian's packages.
//!
//! Machines without a registry cannot `FROM debian:…`, so
//! [`bootstrap::bootstrap`] creates the base image `evalctl/base:bookworm`
//! from a debootstrap root filesystem (`docker import`); the images evalctl
//! builds here start `FROM evalctl/base:bookworm`.

#[cfg(feature = "docker")]
pub mod bootstrap;
pub mod context;
pub mod sources;
pub mod wheels;

use std::path::PathBuf;

use thiserror::Error;

pub use context::{BuildContext, ContextError, SourcePin};
/// The engine half (feature `docker`): connecting, building, listing.
#[cfg(feature = "docker")]
mod engine;
#[cfg(feature = "docker")]
pub use engine::{connect, Images};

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

/// What [`Images::ensure`] did.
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

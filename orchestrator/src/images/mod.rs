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

//!
//! [`image`] holds what both halves share; [`context`] (with [`include`](mod@include) and
//! [`context_error`]), [`sources`] and [`wheels`] make a context; the engine
//! half builds it. None of them uses this file.

#[cfg(feature = "docker")]
pub mod bootstrap;
pub mod context;
pub mod context_error;
/// The engine half (feature `docker`): connecting, building, listing.
#[cfg(feature = "docker")]
mod engine;
pub mod image;
pub mod include;
pub mod sources;
pub mod wheels;

pub use context::{BuildContext, ContextError, SourcePin};
#[cfg(feature = "docker")]
pub use engine::{connect, Images};
pub use image::{
    is_context_name, BuildOutcome, ImageError, ImageRow, BASE_IMAGE, LABEL_HASH, LABEL_IMAGE,
    LABEL_SOURCES, LABEL_VOCABULARY,
};

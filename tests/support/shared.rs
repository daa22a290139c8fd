//! The read-only fixtures beside the checkout (`../shared/data`, and the pinned
//! upstream archives in `../shared/sources`). `EVALCTL_SHARED_DATA` names the
//! data folder elsewhere, for a git worktree whose parent folder is not the one
//! holding `shared/`; every area finds the fixtures through here so that the
//! variable is honoured everywhere.

use std::path::PathBuf;

use super::checkout;

/// The shared data folder: `$EVALCTL_SHARED_DATA`, else `../shared/data`
/// beside the repository.
pub fn data() -> PathBuf {
    std::env::var_os("EVALCTL_SHARED_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| checkout::repo().join("../shared/data"))
}

/// `rel` inside the shared data folder (a fixture or one of its files).
pub fn data_file(rel: &str) -> PathBuf {
    data().join(rel)
}

/// The pinned upstream source archives beside the shared data
/// (`../shared/sources`), which the image area builds from.
#[cfg(feature = "docker")]
pub fn sources() -> PathBuf {
    data().join("../sources")
}

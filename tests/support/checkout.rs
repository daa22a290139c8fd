//! The checkout these tests belong to: the shipped manifests, runners and
//! dockerfiles are read from it, never written.

use std::path::{Path, PathBuf};

/// The repository root (the folder holding `orchestrator/`).
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

//! Why a fetch failed ([`FetchError`]), with every mirror's reason.

use std::path::PathBuf;

use thiserror::Error;

use super::{hosts, mirror};

/// One mirror's failure, kept for the final error.
#[derive(Debug, Clone)]
pub struct MirrorFailure {
    pub url: String,
    pub reason: String,
    /// Set when the mirror's host cannot be reached at all (not retried).
    pub unreachable: Option<hosts::Unreachable>,
}

/// Why a fetch failed.
#[derive(Debug, Error)]
pub enum FetchError {
    #[error("{key}: every mirror failed:{}{}", fmt_failures(.failures), mirror::hint(.key))]
    AllMirrorsFailed {
        key: String,
        failures: Vec<MirrorFailure>,
    },
    #[error("not enough free space in {dir}: need {need} bytes in all ({detail}), {available} available (free space or pass another --data-root)")]
    NoSpace {
        dir: PathBuf,
        /// Everything the check asked for, margin included.
        need: u64,
        available: u64,
        /// The parts of `need` ("… to download + … to extract + … kept free").
        detail: String,
    },
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("the lock file's mutex was poisoned by a panic")]
    Poisoned,
}

fn fmt_failures(f: &[MirrorFailure]) -> String {
    if f.is_empty() {
        return " (the manifest lists no URL)".into();
    }
    f.iter()
        .map(|m| format!("\n  {}: {}", m.url, m.reason))
        .collect()
}

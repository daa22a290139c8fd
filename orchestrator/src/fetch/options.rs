//! How to fetch: [`FetchOptions`] (what `evalctl fetch` and `run` pass down to
//! every download), the HTTP client built from them, and where the pins of a
//! manifest are kept.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use super::hosts;
use crate::manifest::datasets::DatasetsManifest;

/// How to fetch. `Default` is what `evalctl fetch` uses without flags.
#[derive(Debug, Clone)]
pub struct FetchOptions {
    /// Root of the canonical layout: `<data_root>/<dataset>/<sequence>/`.
    pub data_root: PathBuf,
    /// The lock file; `None` = `datasets.lock` beside the manifest.
    pub lock_path: Option<PathBuf>,
    /// Accept a digest that differs from `datasets.lock` and record it.
    pub update_lock: bool,
    /// Parallel downloads.
    pub jobs: usize,
    /// Attempts per mirror that may fail *without progress* before the next mirror.
    pub retries: u32,
    /// An attempt with no byte for this long is a stall (cut and resumed).
    pub stall_timeout: Duration,
    pub connect_timeout: Duration,
    /// Backoff before retry n: uniform in [½, 1]·min(cap, base·2ⁿ).
    pub backoff_base: Duration,
    pub backoff_cap: Duration,
    /// Show indicatif bars (they also hide themselves when stderr is no terminal).
    pub progress: bool,
    /// Bounds on what one extraction may write.
    pub limits: crate::archive::Limits,
    /// Body bytes one mirror may send for a file, over all its attempts, as
    /// a multiple of the file's size (a Range-ignoring mirror that keeps
    /// cutting restarts from byte 0 every time): then the next mirror.
    pub max_transfer_factor: f64,
    /// The downloads will be extracted (false: `--download-only`, whose
    /// free-space check asks for the download alone).
    pub extract: bool,
    /// Hosts found unreachable so far (shared by every clone: one batch).
    pub hosts: Arc<hosts::Hosts>,
}

impl Default for FetchOptions {
    fn default() -> Self {
        Self {
            data_root: PathBuf::from("data"),
            lock_path: None,
            update_lock: false,
            jobs: 2,
            retries: 5,
            stall_timeout: Duration::from_secs(30),
            connect_timeout: Duration::from_secs(15),
            backoff_base: Duration::from_millis(500),
            backoff_cap: Duration::from_secs(30),
            progress: true,
            limits: crate::archive::Limits::default(),
            max_transfer_factor: 3.0,
            extract: true,
            hosts: Arc::new(hosts::Hosts::default()),
        }
    }
}

/// The lock file to use for `manifest` under `opts`.
pub fn lock_path(manifest: &DatasetsManifest, opts: &FetchOptions) -> PathBuf {
    opts.lock_path
        .clone()
        .unwrap_or_else(|| manifest.base_dir().join("datasets.lock"))
}

/// The HTTP client downloads use (one per batch: connections are pooled).
pub fn http_client(opts: &FetchOptions) -> reqwest::Result<reqwest::Client> {
    reqwest::Client::builder()
        .connect_timeout(opts.connect_timeout)
        .user_agent(concat!("evalctl/", env!("CARGO_PKG_VERSION")))
        .build()
}

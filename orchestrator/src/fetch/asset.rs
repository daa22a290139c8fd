//! One algorithm asset (the ORB vocabulary archive, an image's upstream
//! source): fetched by [`super::route::fetch_file`] (mirror first, then the URLs in
//! order, resumable, sha256 from the manifest or the lock), checked by the
//! caller, and only then trusted on first use in `algorithms.lock`.
//!
//! The fetcher verifies against a scratch copy of the lock entry; the real
//! lock records a digest only once the content passed the caller's check
//! (a safe extraction, a parsed vocabulary) — a captive portal's 200 page or a
//! broken archive must not become the digest every later download is held
//! to. A download that fails the check is deleted.

use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::Context;

use super::blocking::off_runtime;
use super::download::Fetched;
use super::options::{http_client, FetchOptions};
use super::pins::{Pin, Pins};
use super::progress::Progress;
use super::route::fetch_file;
use crate::manifest::datasets::Download;

/// How an asset is fetched: bounded, so an offline machine gives up within
/// seconds (here GitHub fails name resolution at once; a black-holed network
/// costs at most mirrors × 2 × `connect_timeout`).
#[derive(Debug, Clone)]
pub struct FetchSettings {
    pub connect_timeout: Duration,
    /// An attempt with no byte for this long is cut (and retried once).
    pub stall_timeout: Duration,
    /// Attempts per mirror without progress, after the first.
    pub retries: u32,
    /// Trust-on-first-use lock (`algorithms.lock` beside the manifest).
    pub lock_path: PathBuf,
    /// Accept a digest that differs from the lock and record it.
    pub update_lock: bool,
}

impl FetchSettings {
    pub fn new(lock_path: PathBuf) -> Self {
        FetchSettings {
            connect_timeout: Duration::from_secs(5),
            stall_timeout: Duration::from_secs(30),
            retries: 1,
            lock_path,
            update_lock: false,
        }
    }
}

/// What is being fetched, for messages.
pub struct Describe<'a> {
    /// Shown on the progress line (the file name).
    pub label: &'a str,
    /// The command that accepts a changed upstream (`evalctl vocab fetch --update-lock`).
    pub update_hint: &'a str,
    /// What stopped on Ctrl-C (`the official vocabulary download`).
    pub what: &'a str,
}

/// indicatif bar for the download (hidden when stderr is no terminal).
struct Bar(indicatif::ProgressBar);

impl Progress for Bar {
    fn set_total(&self, total: Option<u64>) {
        if let Some(t) = total {
            self.0.set_length(t);
        }
    }
    fn set_position(&self, pos: u64) {
        self.0.set_position(pos);
    }
    fn message(&self, msg: &str) {
        self.0.set_message(msg.to_string());
    }
}

/// Fetch `dl` to `dest` (lock key `key`), run `check` on the verified file
/// with the URL it came from (or the locked one, or the first), and record it
/// in the lock only when `check` passed. A file `check` refuses is deleted.
pub fn fetch_checked<T>(
    dl: &Download,
    key: &str,
    dest: &Path,
    settings: &FetchSettings,
    describe: &Describe<'_>,
    check: impl FnOnce(&Fetched, Option<String>) -> anyhow::Result<T>,
) -> anyhow::Result<(T, Fetched)> {
    let opts = FetchOptions {
        connect_timeout: settings.connect_timeout,
        stall_timeout: settings.stall_timeout,
        retries: settings.retries,
        backoff_base: Duration::from_millis(200),
        backoff_cap: Duration::from_secs(2),
        update_lock: settings.update_lock,
        ..FetchOptions::default()
    };
    let mut real_lock = Pins::load(&settings.lock_path)?;
    let known = real_lock.get(key).cloned();
    let lock_dir = tempfile::tempdir().context("temporary folder for the lock")?;
    let mut scratch = Pins::load(&lock_dir.path().join("algorithms.lock"))?;
    match &known {
        Some(e) if !settings.update_lock => scratch
            .record(key, e.clone())
            .context("temporary lock file")?,
        _ => {
            if settings.update_lock {
                // A changed upstream is accepted only from a fresh download.
                let _ = std::fs::remove_file(dest);
            }
        }
    }
    let lock = std::sync::Mutex::new(scratch);
    let bar =
        indicatif::ProgressBar::with_draw_target(Some(0), indicatif::ProgressDrawTarget::stderr());
    let template = format!(
        "  {} {{bytes}}/{{total_bytes}} {{binary_bytes_per_sec}} eta {{eta}} {{msg}}",
        describe.label.replace(['{', '}'], "")
    );
    if let Ok(style) = indicatif::ProgressStyle::with_template(&template) {
        bar.set_style(style);
    }
    let progress = Bar(bar);
    let interrupted = || -> anyhow::Error {
        crate::signals::Interrupted(format!(
            "{} stopped; the partial download is kept and resumes when you run the same \
             command again",
            describe.what
        ))
        .into()
    };
    // Ctrl-C / SIGTERM: stop with the partial download kept as a resumable
    // `.part` (like `evalctl fetch`), exit 130.
    let fetch = async {
        let client = http_client(&opts)?;
        let mut term = tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate())?;
        tokio::select! {
            r = fetch_file(&client, dl, key, dest, &opts, &lock, &progress) => {
                r.map_err(anyhow::Error::from)
            }
            _ = tokio::signal::ctrl_c() => Err(interrupted()),
            _ = term.recv() => Err(interrupted()),
        }
    };
    let fetched = off_runtime(|| {
        tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()?
            .block_on(fetch)
    });
    progress.0.finish_and_clear();
    let fetched = fetched.with_context(|| match &known {
        Some(e) if !settings.update_lock => format!(
            "{} holds sha256 {} ({} bytes) for {key}; `{}` accepts a changed upstream",
            settings.lock_path.display(),
            e.sha256,
            e.size,
            describe.update_hint
        ),
        _ => format!("downloading {key}"),
    })?;
    // A download reused from the cache names no mirror: the lock knows which.
    let url = fetched
        .url
        .clone()
        .or_else(|| known.as_ref().and_then(|k| k.url.clone()))
        .or_else(|| dl.urls.first().cloned());
    let out = match check(&fetched, url.clone()) {
        Ok(r) => r,
        Err(e) => {
            // Not content we accept: do not keep (or reuse) the download.
            let _ = std::fs::remove_file(&fetched.path);
            return Err(e);
        }
    };
    let entry = Pin {
        size: fetched.size,
        sha256: fetched.sha256.clone(),
        url,
    };
    if known.as_ref().map(|k| (&k.sha256, k.size)) != Some((&entry.sha256, entry.size)) {
        real_lock
            .record(key, entry)
            .with_context(|| format!("cannot write {}", settings.lock_path.display()))?;
    }
    Ok((out, fetched))
}

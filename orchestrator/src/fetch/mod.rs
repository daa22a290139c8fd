//! Fetch: turn manifest entries into sequences in the canonical layout.
//!
//! [`ensure_sequences`] is the entry point every stage uses: given a dataset
//! and a [`SequenceSelection`], it returns one [`SequenceDir`] per selected
//! sequence, fetching and adapting only those not yet present under
//! `<data_root>/<dataset>/<sequence>/` (present = `sequence.json` written by
//! the current adapter version). For each missing sequence:
//!
//! 1. **download** its archives (its own `urls`, or the shared `archives` it
//!    takes members `from`) into `<data_root>/<dataset>/.downloads/`, each
//!    once, at most `jobs` at a time, resumable and checksummed
//!    ([`download::fetch_file_for`], the mirror of `--mirror` / `EVALCTL_MIRROR`
//!    first: [`mirror`]; the lock file is [`lock::LockFile`]);
//! 2. **extract** them as untrusted input ([`crate::archive`]) into a staging
//!    directory beside the target;
//! 3. **adapt** the native layout to the canonical one ([`crate::adapt`]) in
//!    the staging directory, then rename it into place — a reader sees a
//!    complete sequence or none.
//!
//! `local` sequences skip 1–2 (the folder is read in place, copied into the
//! canonical layout); `synthetic` ones are rendered by their adapter.

pub mod asset;
pub mod download;
pub mod hash;
pub mod hosts;
pub mod lock;
pub mod mirror;
pub mod space;

use std::collections::{BTreeMap, VecDeque};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::{Deserialize, Serialize};
use thiserror::Error;

pub use download::{Fetched, NoProgress, Progress};
pub use lock::{LockEntry, LockFile};
/// The downloader with the mirror hook: every fetch goes through it.
pub use mirror::fetch_file;

pub use crate::manifest::datasets::SequenceSelection;
use crate::manifest::datasets::{Dataset, DatasetKind, DatasetsManifest, Download, Sequence};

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

/// A sequence in the canonical layout, ready for runners.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SequenceDir {
    pub dataset: String,
    pub sequence: String,
    pub kind: DatasetKind,
    pub tags: Vec<String>,
    /// `<data_root>/<dataset>/<sequence>`
    pub path: PathBuf,
    /// True when this call downloaded or adapted it (false: it was already there).
    pub fetched: bool,
}

impl SequenceDir {
    pub fn calibration(&self) -> PathBuf {
        self.path.join("calibration.yaml")
    }
    pub fn sequence_json(&self) -> PathBuf {
        self.path.join("sequence.json")
    }
}

// `SourceInfo` is part of the canonical sequence's metadata (`crate::adapt`);
// re-exported for the callers that name it through `fetch`.
pub use crate::adapt::SourceInfo;

/// Is the canonical sequence at `dir` complete and written by the current adapter?
pub fn is_present(dir: &Path, kind: DatasetKind) -> bool {
    let Ok(text) = std::fs::read_to_string(dir.join("sequence.json")) else {
        return false;
    };
    let Ok(meta) = serde_json::from_str::<crate::adapt::SequenceMeta>(&text) else {
        return false;
    };
    meta.adapter_version == crate::adapt::adapter_version(kind) && dir.join("rgb.txt").is_file()
}

/// The dataset named `dataset_name` and the sequences `selection` picks of it.
fn selected<'a>(
    manifest: &'a DatasetsManifest,
    dataset_name: &str,
    selection: &SequenceSelection,
) -> anyhow::Result<(&'a Dataset, Vec<&'a Sequence>)> {
    let dataset = manifest.dataset(dataset_name)?;
    let picked = selection
        .select(dataset)
        .map_err(|e| anyhow::anyhow!("dataset `{dataset_name}`: {e}"))?;
    Ok((dataset, picked))
}

/// The folder a `local` sequence is copied from: its `path`, relative to the
/// manifest's folder `base_dir` unless absolute.
fn local_source(seq: &Sequence, base_dir: &Path) -> PathBuf {
    let p = seq.path.clone().unwrap_or_default();
    if p.is_absolute() {
        p
    } else {
        base_dir.join(p)
    }
}

/// Download and verify the archives of the selected sequences (those not yet
/// present), without extracting them: `evalctl fetch --download-only`, e.g. on
/// a login node before the compute nodes adapt.
pub async fn download_sequences_async(
    manifest: &DatasetsManifest,
    dataset_name: &str,
    selection: &SequenceSelection,
    opts: &FetchOptions,
) -> anyhow::Result<Vec<Fetched>> {
    let (dataset, picked) = selected(manifest, dataset_name, selection)?;
    let dataset_dir = opts.data_root.join(dataset_name);
    let mut wanted: BTreeMap<String, (Download, space::Extraction)> = BTreeMap::new();
    for s in picked {
        for (_, dl) in downloads_of(dataset, s) {
            wanted
                .entry(format!("{dataset_name}/{}", dl.cache_name()))
                .or_insert((dl, space::Extraction::None));
        }
    }
    let opts = FetchOptions {
        extract: false,
        ..opts.clone()
    };
    let (done, failed) = download_all(manifest, &dataset_dir, wanted, &opts).await?;
    if !failed.is_empty() {
        let errors: Vec<String> = failed.values().map(|e| e.to_string()).collect();
        anyhow::bail!("{}", errors.join("\n"));
    }
    Ok(done.into_values().collect())
}

/// Fetch (when missing) and adapt the selected sequences of `dataset`.
///
/// Synchronous wrapper over [`ensure_sequences_async`]; safe to call from
/// inside or outside a tokio runtime (inside, it runs on its own thread).
pub fn ensure_sequences(
    manifest: &DatasetsManifest,
    dataset: &str,
    selection: &SequenceSelection,
    opts: &FetchOptions,
) -> anyhow::Result<Vec<SequenceDir>> {
    off_runtime(|| {
        let rt = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(2)
            .enable_all()
            .build()?;
        rt.block_on(ensure_sequences_async(manifest, dataset, selection, opts))
    })
}

/// Run `run` (which builds and blocks on its own tokio runtime) here, or on a
/// scoped thread when the caller is already inside a runtime (where blocking
/// on a second one would panic).
pub(crate) fn off_runtime<T: Send>(
    run: impl FnOnce() -> anyhow::Result<T> + Send,
) -> anyhow::Result<T> {
    if tokio::runtime::Handle::try_current().is_ok() {
        std::thread::scope(|s| match s.spawn(run).join() {
            Ok(r) => r,
            Err(_) => Err(anyhow::anyhow!("the fetch thread panicked")),
        })
    } else {
        run()
    }
}

/// The async form of [`ensure_sequences`]. Dropping the future (Ctrl-C)
/// leaves resumable `.part` files and no half-adapted sequence. A sequence
/// that cannot be fetched is an error here (`evalctl fetch`); see
/// [`fetch_available_async`] for the form that carries on without it.
pub async fn ensure_sequences_async(
    manifest: &DatasetsManifest,
    dataset_name: &str,
    selection: &SequenceSelection,
    opts: &FetchOptions,
) -> anyhow::Result<Vec<SequenceDir>> {
    let f = fetch_available_async(manifest, dataset_name, selection, opts).await?;
    if !f.unavailable.is_empty() {
        // One line per distinct reason (a shared archive fails for all its sequences).
        let mut reasons: Vec<&str> = Vec::new();
        for u in &f.unavailable {
            if !reasons.contains(&u.reason.as_str()) {
                reasons.push(&u.reason);
            }
        }
        anyhow::bail!("{}", reasons.join("\n"));
    }
    Ok(f.sequences)
}

/// A selected sequence that could not be fetched (or extracted and adapted).
#[derive(Debug, Clone)]
pub struct Unavailable {
    /// Where it would be (`fetched` false).
    pub dir: SequenceDir,
    /// Why: the download's error (every mirror's reason) or the extraction's.
    pub reason: String,
    /// When every mirror of its failed downloads is on a host that cannot be
    /// reached: those hosts (the summary groups sequences by them).
    pub hosts: Vec<hosts::Unreachable>,
}

/// What [`fetch_available`] made of a selection.
#[derive(Debug, Clone, Default)]
pub struct Availability {
    /// The sequences in the canonical layout, in manifest order.
    pub sequences: Vec<SequenceDir>,
    /// The others, in manifest order.
    pub unavailable: Vec<Unavailable>,
}

/// [`ensure_sequences`] that carries on without the sequences it cannot
/// fetch: they come back as [`Unavailable`] with the reason, so a batch runs
/// what is on disk (`evalctl run`, `evalctl nightly`). Errors only for what
/// no sequence could survive (the manifest, the lock file, local I/O).
pub fn fetch_available(
    manifest: &DatasetsManifest,
    dataset: &str,
    selection: &SequenceSelection,
    opts: &FetchOptions,
) -> anyhow::Result<Availability> {
    off_runtime(|| {
        let rt = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(2)
            .enable_all()
            .build()?;
        rt.block_on(fetch_available_async(manifest, dataset, selection, opts))
    })
}

/// The async form of [`fetch_available`].
pub async fn fetch_available_async(
    manifest: &DatasetsManifest,
    dataset_name: &str,
    selection: &SequenceSelection,
    opts: &FetchOptions,
) -> anyhow::Result<Availability> {
    let (dataset, picked) = selected(manifest, dataset_name, selection)?;
    let dataset_dir = opts.data_root.join(dataset_name);
    let mut out = Availability::default();
    let mut missing: Vec<&Sequence> = Vec::new();
    for s in &picked {
        let dir = dataset_dir.join(&s.name);
        if is_present(&dir, dataset.kind) {
            out.sequences
                .push(seq_dir(dataset_name, dataset, s, dir, false));
        } else {
            missing.push(s);
        }
    }
    if missing.is_empty() {
        return Ok(out);
    }

    // 1. Downloads, each distinct file once; one that some sequence
    // extracts whole counts its whole extraction in the free-space check.
    let mut wanted: BTreeMap<String, (Download, space::Extraction)> = BTreeMap::new();
    for s in &missing {
        for (members, dl) in downloads_of(dataset, s) {
            let extraction = if members.is_empty() {
                space::extraction_estimate(&dl)
            } else {
                space::Extraction::Members
            };
            let e = wanted
                .entry(format!("{dataset_name}/{}", dl.cache_name()))
                .or_insert((dl, space::Extraction::Members));
            if e.1 == space::Extraction::Members {
                e.1 = extraction;
            }
        }
    }
    let (fetched, failed) = download_all(manifest, &dataset_dir, wanted, opts).await?;
    // Local trouble (the lock file, the data root) is no sequence's own fault.
    if let Some(e) = failed
        .values()
        .find(|e| matches!(e, FetchError::Io { .. } | FetchError::Poisoned))
    {
        anyhow::bail!("{e}");
    }

    // 2 + 3. Extract and adapt, one sequence at a time (CPU and disk bound).
    for s in missing {
        let dir = dataset_dir.join(&s.name);
        let failed_here: Vec<&FetchError> = downloads_of(dataset, s)
            .iter()
            .filter_map(|(_, dl)| failed.get(&format!("{dataset_name}/{}", dl.cache_name())))
            .collect();
        if !failed_here.is_empty() {
            out.unavailable.push(Unavailable {
                dir: seq_dir(dataset_name, dataset, s, dir, false),
                reason: failed_here
                    .iter()
                    .map(|e| e.to_string())
                    .collect::<Vec<_>>()
                    .join("\n"),
                hosts: unreachable_hosts(&failed_here),
            });
            continue;
        }
        let ds = dataset.clone();
        let seq = (*s).clone();
        let name = dataset_name.to_string();
        let fetched = fetched.clone();
        let opts2 = opts.clone();
        let base = manifest.base_dir();
        let dir2 = dir.clone();
        let r = tokio::task::spawn_blocking(move || {
            prepare_sequence(&name, &ds, &seq, &fetched, &base, &dir2, &opts2)
        })
        .await
        .map_err(|e| anyhow::anyhow!("adapter task failed: {e}"))?;
        match r {
            Ok(()) => out
                .sequences
                .push(seq_dir(dataset_name, dataset, s, dir, true)),
            Err(e) => out.unavailable.push(Unavailable {
                dir: seq_dir(dataset_name, dataset, s, dir, false),
                reason: format!("{e:#}"),
                hosts: Vec::new(),
            }),
        }
    }
    // Manifest order.
    let pos = |name: &str| picked.iter().position(|s| s.name == name);
    out.sequences.sort_by_key(|d| pos(&d.sequence));
    out.unavailable.sort_by_key(|u| pos(&u.dir.sequence));
    Ok(out)
}

/// The unreachable hosts behind failed downloads, when that is all that
/// failed them (every mirror of each); else none.
fn unreachable_hosts(failed: &[&FetchError]) -> Vec<hosts::Unreachable> {
    let mut out = Vec::new();
    for e in failed {
        let FetchError::AllMirrorsFailed { failures, .. } = e else {
            return Vec::new();
        };
        if failures.is_empty() {
            return Vec::new();
        }
        for f in failures {
            match &f.unreachable {
                Some(u) => {
                    if !out.contains(u) {
                        out.push(u.clone());
                    }
                }
                None => return Vec::new(),
            }
        }
    }
    out.sort();
    out
}

/// The summary of the sequences of `dataset` that could not be fetched: one
/// line per cause, not per file ("65 sequences not fetched: cvg.cit.tum.de,
/// vision.in.tum.de do not resolve; `evalctl datasets show tum_rgbd` lists
/// them").
pub fn unavailable_summary(dataset: &str, unavailable: &[Unavailable]) -> Vec<String> {
    let mut by_hosts: BTreeMap<Vec<hosts::Unreachable>, usize> = BTreeMap::new();
    let mut other: Vec<&Unavailable> = Vec::new();
    for u in unavailable {
        if u.hosts.is_empty() {
            other.push(u);
        } else {
            *by_hosts.entry(u.hosts.clone()).or_default() += 1;
        }
    }
    let n_seq = |n: usize| {
        if n == 1 {
            "1 sequence".to_string()
        } else {
            format!("{n} sequences")
        }
    };
    let mut lines: Vec<String> = by_hosts
        .into_iter()
        .map(|(h, n)| {
            format!(
                "{} not fetched: {}; `evalctl datasets show {dataset}` lists them",
                n_seq(n),
                hosts::describe(&h)
            )
        })
        .collect();
    if let Some(first) = other.first() {
        let first_line = first.reason.lines().next().unwrap_or("");
        lines.push(format!(
            "{} not fetched ({}: {first_line}{}); each reason is in its runs' run.json (`evalctl status`)",
            n_seq(other.len()),
            first.dir.sequence,
            if first.reason.lines().count() > 1 { " …" } else { "" }
        ));
    }
    lines
}

/// What [`ensure_sequences`] would do with one selected sequence, found
/// without doing it: `evalctl run --dry-run` reports it and fetches nothing.
#[derive(Debug, Clone, PartialEq)]
pub struct PendingFetch {
    /// Where the sequence is or would be (`fetched` is always false).
    pub dir: SequenceDir,
    /// False when the sequence is already in the canonical layout.
    pub missing: bool,
    /// `download`, `copy` (kind `local`) or `render` (kind `synthetic`).
    pub action: &'static str,
    /// Bytes the action moves, when known without the data: the sum of the
    /// sizes of the sequence's archives (manifest `size`, else `datasets.lock`;
    /// a shared archive counts for every sequence that takes members from it),
    /// or the size of the local folder.
    pub bytes: Option<u64>,
    /// The `sha256` its `sequence.json` will hold, when it follows from
    /// checksums known beforehand (manifest or lock): the archive's digest, or
    /// for several archives the digest of their "file sha256" lines, as
    /// [`crate::adapt::adapt_sequence`] computes it. `None` for `local` and
    /// `synthetic` sequences (a digest of the produced files) and for
    /// archives of unknown checksum.
    pub sha256: Option<String>,
}

/// The dry-run form of [`ensure_sequences`]: what it would fetch for the
/// selection, reading only the manifest, the lock file and the data root —
/// no network, nothing written.
pub fn plan_sequences(
    manifest: &DatasetsManifest,
    dataset_name: &str,
    selection: &SequenceSelection,
    opts: &FetchOptions,
) -> anyhow::Result<Vec<PendingFetch>> {
    let (dataset, picked) = selected(manifest, dataset_name, selection)?;
    let lock = LockFile::load(&lock_path(manifest, opts))?;
    let dataset_dir = opts.data_root.join(dataset_name);
    let mut out = Vec::new();
    for s in picked {
        let path = dataset_dir.join(&s.name);
        let missing = !is_present(&path, dataset.kind);
        let dir = seq_dir(dataset_name, dataset, s, path, false);
        let (action, bytes, sha256) = match dataset.kind {
            _ if s.path.is_some() => (
                "copy",
                tree_size(&local_source(s, &manifest.base_dir())),
                None,
            ),
            DatasetKind::Synthetic => ("render", None, None),
            _ => {
                let mut bytes = Some(0u64);
                let mut lines = Vec::new();
                let downloads = downloads_of(dataset, s);
                for (_, dl) in &downloads {
                    let locked = lock.get(&format!("{dataset_name}/{}", dl.cache_name()));
                    let size = dl.size.or(locked.map(|l| l.size));
                    bytes = bytes.zip(size).map(|(a, b)| a + b);
                    let digest = dl
                        .sha256
                        .clone()
                        .or(locked.map(|l| l.sha256.clone()))
                        .map(|d| d.to_ascii_lowercase());
                    lines.push(digest.map(|d| (dl.cache_name(), d)));
                }
                let known: Option<Vec<(String, String)>> = lines.into_iter().collect();
                let sha256 = match known.as_deref() {
                    None | Some([]) => None,
                    Some([(_, one)]) => Some(one.clone()),
                    Some(many) => {
                        use sha2::Digest;
                        let mut h = sha2::Sha256::new();
                        for (file, digest) in many {
                            h.update(format!("{file} {digest}\n").as_bytes());
                        }
                        Some(hex::encode(h.finalize()))
                    }
                };
                ("download", bytes.filter(|_| !downloads.is_empty()), sha256)
            }
        };
        out.push(PendingFetch {
            dir,
            missing,
            action,
            bytes,
            sha256,
        });
    }
    Ok(out)
}

/// Total size of the regular files under `dir` (symlinks not followed);
/// `None` when it cannot be read.
fn tree_size(dir: &Path) -> Option<u64> {
    let mut total = 0u64;
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).ok()? {
            let e = e.ok()?;
            let ft = e.file_type().ok()?;
            if ft.is_dir() {
                stack.push(e.path());
            } else if ft.is_file() {
                total += e.metadata().ok()?.len();
            }
        }
    }
    Some(total)
}

fn seq_dir(name: &str, d: &Dataset, s: &Sequence, path: PathBuf, fetched: bool) -> SequenceDir {
    SequenceDir {
        dataset: name.to_string(),
        sequence: s.name.clone(),
        kind: d.kind,
        tags: s.tags.clone(),
        path,
        fetched,
    }
}

/// The downloads a sequence needs, with the members to extract from each.
fn downloads_of(d: &Dataset, s: &Sequence) -> Vec<(Vec<String>, Download)> {
    if let Some(dl) = s.own_download() {
        return vec![(Vec::new(), dl)];
    }
    s.from
        .iter()
        .filter_map(|r| {
            d.archives
                .get(&r.archive)
                .map(|a| (r.members.clone(), a.clone()))
        })
        .collect()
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

/// Download `wanted` (key → download) with at most `opts.jobs` in flight.
///
/// Each of the `jobs` downloads runs on its own thread with a current-thread
/// tokio runtime and its own client: hyper's connection task (which copies the
/// bytes out of the socket) and the receive loop share that thread, with no
/// hand-over between runtime workers, while hashing and writing run on two
/// blocking threads beside it ([`download::fetch_file_for`]): faster than the
/// shared multi-thread runtime, whose hand-overs cost CPU the 2-core budget
/// does not have (docs/benchmarks.md, "Dataset download throughput").
/// Dropping the returned future (Ctrl-C) makes every worker drop its download
/// at the next await, leaving resumable `.part` files.
async fn download_all(
    manifest: &DatasetsManifest,
    dataset_dir: &Path,
    wanted: BTreeMap<String, (Download, space::Extraction)>,
    opts: &FetchOptions,
) -> anyhow::Result<(BTreeMap<String, Fetched>, BTreeMap<String, FetchError>)> {
    let lock = Arc::new(Mutex::new(LockFile::load(&lock_path(manifest, opts))?));
    let bars = Bars::new(opts.progress);
    let n = wanted.len();
    let queue: VecDeque<Job> = wanted
        .into_iter()
        .map(|(key, (dl, extraction))| Job {
            dest: dataset_dir.join(".downloads").join(dl.cache_name()),
            bar: bars.file(&dl.cache_name()),
            key,
            dl,
            extraction,
        })
        .collect();
    let queue = Arc::new(Mutex::new(queue));
    let (tx, mut rx) = tokio::sync::mpsc::unbounded_channel::<JobResult>();
    for i in 0..opts.jobs.max(1).min(n) {
        let (queue, lock, opts, tx) = (queue.clone(), lock.clone(), opts.clone(), tx.clone());
        std::thread::Builder::new()
            .name(format!("fetch-{i}"))
            .spawn(move || download_worker(&queue, &lock, &opts, &tx))?;
    }
    drop(tx);
    let mut done = BTreeMap::new();
    let mut failed = BTreeMap::new();
    while let Some((key, r)) = rx.recv().await {
        match r {
            Ok(f) => {
                done.insert(key, f);
            }
            Err(e) => {
                failed.insert(key, e);
            }
        }
    }
    bars.finish();
    if done.len() + failed.len() < n {
        anyhow::bail!(
            "{} downloads did not finish (a download thread stopped)",
            n - done.len() - failed.len()
        );
    }
    Ok((done, failed))
}

/// One file for a download worker.
struct Job {
    key: String,
    dl: Download,
    extraction: space::Extraction,
    dest: PathBuf,
    bar: FileBar,
}

type JobResult = (String, Result<Fetched, FetchError>);

/// A download worker thread: takes jobs until the queue is empty or nobody
/// waits for the results any more.
fn download_worker(
    queue: &Mutex<VecDeque<Job>>,
    lock: &Mutex<LockFile>,
    opts: &FetchOptions,
    tx: &tokio::sync::mpsc::UnboundedSender<JobResult>,
) {
    let setup = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .map_err(|e| e.to_string())
        .and_then(|rt| {
            http_client(opts)
                .map(|c| (rt, c))
                .map_err(|e| e.to_string())
        });
    loop {
        let job = match queue.lock() {
            Ok(mut q) => q.pop_front(),
            Err(_) => None,
        };
        let Some(job) = job else { return };
        let r = match &setup {
            Ok((rt, client)) => rt.block_on(async {
                tokio::select! {
                    r = mirror::fetch_file_for(client, &job.dl, &job.key, &job.dest, opts, &job.extraction, lock, &job.bar) => Some(r),
                    _ = tx.closed() => None,
                }
            }),
            Err(e) => Some(Err(FetchError::Io {
                path: job.dest.clone(),
                source: std::io::Error::other(format!("cannot start a download thread: {e}")),
            })),
        };
        job.bar.finish();
        let Some(r) = r else { return };
        if tx.send((job.key, r)).is_err() {
            return;
        }
    }
}

/// Extract and adapt one sequence into `target` via a staging directory beside it.
fn prepare_sequence(
    dataset_name: &str,
    dataset: &Dataset,
    seq: &Sequence,
    fetched: &BTreeMap<String, Fetched>,
    base_dir: &Path,
    target: &Path,
    opts: &FetchOptions,
) -> anyhow::Result<()> {
    let parent = target
        .parent()
        .ok_or_else(|| anyhow::anyhow!("{}: no parent directory", target.display()))?;
    std::fs::create_dir_all(parent)?;
    let staging = tempfile::Builder::new()
        .prefix(&format!(".staging-{}-", seq.name))
        .tempdir_in(parent)?;
    if seq.path.is_some() {
        // A folder on disk (kind `local`, or another kind's native layout).
        let out = staging.path().join("out");
        std::fs::create_dir_all(&out)?;
        crate::adapt::adapt_folder(
            dataset_name,
            dataset,
            seq,
            &local_source(seq, base_dir),
            staging.path(),
            &out,
        )?;
        if target.exists() {
            std::fs::rename(target, staging.path().join("old"))?;
        }
        std::fs::rename(&out, target)?;
        return Ok(());
    }
    let mut sources = Vec::new();
    let raw: PathBuf = match dataset.kind {
        DatasetKind::Local => local_source(seq, base_dir),
        DatasetKind::Synthetic => staging.path().join("raw"),
        _ => {
            let raw = staging.path().join("raw");
            std::fs::create_dir_all(&raw)?;
            for (i, (members, dl)) in downloads_of(dataset, seq).into_iter().enumerate() {
                let key = format!("{dataset_name}/{}", dl.cache_name());
                let f = fetched
                    .get(&key)
                    .ok_or_else(|| anyhow::anyhow!("{key} was not downloaded"))?;
                let dest = raw.join(format!("{i}"));
                // A zip's central directory tells what it will write: refuse
                // before writing it rather than fail with ENOSPC midway.
                if opts.extract {
                    space::check_extraction(&f.path, &members, parent)?;
                }
                crate::archive::extract(&f.path, &dest, &members, &opts.limits)
                    .map_err(|e| anyhow::anyhow!("{}: {e}", f.path.display()))?;
                sources.push(SourceInfo {
                    file: dl.cache_name(),
                    url: f.url.clone(),
                    urls: dl.urls.clone(),
                    sha256: f.sha256.clone(),
                    size: f.size,
                    members,
                });
            }
            raw
        }
    };
    let out = staging.path().join("out");
    std::fs::create_dir_all(&out)?;
    crate::adapt::adapt_sequence(&crate::adapt::AdaptInput {
        dataset_name,
        dataset,
        sequence: seq,
        raw: &raw,
        out: &out,
        sources: &sources,
    })?;
    if target.exists() {
        // An incomplete or outdated sequence: move it aside, then drop it with the staging dir.
        std::fs::rename(target, staging.path().join("old"))?;
    }
    std::fs::rename(&out, target)?;
    Ok(())
}

/// indicatif bars: one per file and one overall.
struct Bars {
    multi: MultiProgress,
    overall: ProgressBar,
}

/// The per-file bar, feeding the overall bar with its deltas.
pub struct FileBar {
    multi: MultiProgress,
    bar: ProgressBar,
    overall: ProgressBar,
    last: std::sync::atomic::AtomicU64,
}

impl Bars {
    fn new(enabled: bool) -> Self {
        let multi = if enabled {
            MultiProgress::with_draw_target(ProgressDrawTarget::stderr())
        } else {
            MultiProgress::with_draw_target(ProgressDrawTarget::hidden())
        };
        // Lengths are added as servers announce them (FileBar::set_total).
        let overall = multi.add(ProgressBar::new(0));
        overall.set_style(
            ProgressStyle::with_template(
                "total {bytes}/{total_bytes} {binary_bytes_per_sec} eta {eta} {wide_bar}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        Self { multi, overall }
    }

    fn file(&self, name: &str) -> FileBar {
        let bar = self.multi.insert_before(&self.overall, ProgressBar::new(0));
        bar.set_style(
            ProgressStyle::with_template(
                "{prefix:30!} {bytes}/{total_bytes} {binary_bytes_per_sec} eta {eta} {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        bar.set_prefix(name.to_string());
        FileBar {
            multi: self.multi.clone(),
            bar,
            overall: self.overall.clone(),
            last: std::sync::atomic::AtomicU64::new(0),
        }
    }

    fn finish(&self) {
        self.overall.finish();
    }
}

impl FileBar {
    fn finish(&self) {
        self.bar.finish();
    }
}

impl Progress for FileBar {
    fn set_total(&self, total: Option<u64>) {
        if let Some(t) = total {
            let old = self.bar.length().unwrap_or(0);
            self.bar.set_length(t);
            if old == 0 {
                self.overall.inc_length(t);
            }
        }
    }
    fn set_position(&self, pos: u64) {
        use std::sync::atomic::Ordering;
        self.bar.set_position(pos);
        let last = self.last.swap(pos, Ordering::Relaxed);
        let o = self.overall.position();
        self.overall.set_position((o + pos).saturating_sub(last));
    }
    fn message(&self, msg: &str) {
        self.bar.set_message(msg.to_string());
    }
    fn warn(&self, msg: &str) {
        self.multi.suspend(|| eprintln!("evalctl: warning: {msg}"));
    }
}

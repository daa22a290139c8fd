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
//!    once, at most `jobs` at a time ([`workers`]), resumable and checksummed
//!    (`download::fetch_file_for`, the mirror of `--mirror` / `EVALCTL_MIRROR`
//!    first: [`route`], [`mirror`]; the checksum pins are [`pins::Pins`]);
//! 2. **extract** them as untrusted input ([`crate::archive`]) into a staging
//!    directory beside the target;
//! 3. **adapt** the native layout to the canonical one ([`crate::adapt`]) in
//!    the staging directory, then rename it into place — a reader sees a
//!    complete sequence or none.
//!
//! `local` sequences skip 1–2 (the folder is read in place, copied into the
//! canonical layout); `synthetic` ones are rendered by their adapter.
//! [`dry_run`] tells what this would do without doing it.
//!
//! This file holds the entry points and names the folder's files; they use
//! each other (never this file): `hash`, `hosts`, `pins`, `progress`,
//! `blocking` and `mirror` use none of the others; `error` uses `hosts` and
//! `mirror`; `options` uses `hosts`; `space` uses `error`; `download` uses
//! those; `route` adds the mirror in front of `download`; `asset` and
//! `workers` fetch through `route`; `sequences` and `dry_run` read the
//! manifest and the data root.

pub mod asset;
pub mod blocking;
pub mod download;
pub mod dry_run;
pub mod error;
pub mod hash;
pub mod hosts;
pub mod mirror;
pub mod options;
pub mod pins;
pub mod progress;
pub mod route;
pub mod sequences;
pub mod sink;
pub mod space;
pub mod workers;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

pub(crate) use blocking::off_runtime;
pub use download::Fetched;
pub use dry_run::{plan_sequences, PendingFetch};
pub use error::{FetchError, MirrorFailure};
pub use options::{http_client, lock_path, FetchOptions};
pub use pins::{Pin, Pins};
pub use progress::{FileBar, NoProgress, Progress};
/// The downloader with the mirror hook: every fetch goes through it.
pub use route::fetch_file;
use sequences::{downloads_of, local_source, selected, seq_dir};
pub use sequences::{is_present, SequenceDir};
use workers::download_all;

pub use crate::manifest::datasets::SequenceSelection;
use crate::manifest::datasets::{Dataset, DatasetKind, DatasetsManifest, Download, Sequence};

// `SourceInfo` is part of the canonical sequence's metadata (`crate::adapt`);
// re-exported for the callers that name it through `fetch`.
pub use crate::adapt::SourceInfo;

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

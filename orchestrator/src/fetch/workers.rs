//! The download worker threads: at most `jobs` files in flight, each worker
//! with its own current-thread runtime and HTTP client.

use std::collections::{BTreeMap, VecDeque};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use super::download::Fetched;
use super::error::FetchError;
use super::options::{http_client, lock_path, FetchOptions};
use super::pins::Pins;
use super::progress::{Bars, FileBar};
use super::{route, space};
use crate::manifest::datasets::{DatasetsManifest, Download};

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
pub(super) async fn download_all(
    manifest: &DatasetsManifest,
    dataset_dir: &Path,
    wanted: BTreeMap<String, (Download, space::Extraction)>,
    opts: &FetchOptions,
) -> anyhow::Result<(BTreeMap<String, Fetched>, BTreeMap<String, FetchError>)> {
    let lock = Arc::new(Mutex::new(Pins::load(&lock_path(manifest, opts))?));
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
    lock: &Mutex<Pins>,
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
                    r = route::fetch_file_for(client, &job.dl, &job.key, &job.dest, opts, &job.extraction, lock, &job.bar) => Some(r),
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

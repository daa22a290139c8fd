//! `evalctl fetch`: the sequences of a selection fetched (or only their
//! archives downloaded) on a runtime of its own that Ctrl-C ends, with one
//! line per sequence or archive; partial downloads stay for a resume.

use crate::fetch::{self, FetchOptions, SequenceSelection};
use crate::manifest::datasets::DatasetsManifest;

/// How a fetch ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fetched {
    /// Everything selected is fetched (or downloaded).
    Done,
    /// Ctrl-C: the partial downloads are kept (the command exits 130).
    Interrupted,
}

/// Fetch the sequences of `selection` of the dataset `dataset` (an alias is
/// resolved) with `opts`; `download_only`: only download and verify the
/// archives.
pub fn fetch(
    manifest: &DatasetsManifest,
    dataset: &str,
    selection: &SequenceSelection,
    opts: &FetchOptions,
    download_only: bool,
) -> anyhow::Result<Fetched> {
    let dataset = manifest.canonical_name(dataset);
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?;
    if download_only {
        let result = rt.block_on(async {
            tokio::select! {
                r = fetch::download_sequences_async(manifest, &dataset, selection, opts) => Some(r),
                _ = tokio::signal::ctrl_c() => None,
            }
        });
        return match result {
            None => Ok(interrupted()),
            Some(r) => {
                for f in r? {
                    println!("downloaded {} {} {}", f.sha256, f.size, f.path.display());
                }
                Ok(Fetched::Done)
            }
        };
    }
    let result = rt.block_on(async {
        tokio::select! {
            r = fetch::ensure_sequences_async(manifest, &dataset, selection, opts) => Some(r),
            _ = tokio::signal::ctrl_c() => None,
        }
    });
    match result {
        None => Ok(interrupted()),
        Some(r) => {
            let dirs = r?;
            for d in dirs {
                println!(
                    "{} {}",
                    if d.fetched { "fetched" } else { "present" },
                    d.path.display()
                );
            }
            Ok(Fetched::Done)
        }
    }
}

fn interrupted() -> Fetched {
    eprintln!("evalctl: interrupted; partial downloads are kept as .part files, run the same command to resume");
    Fetched::Interrupted
}

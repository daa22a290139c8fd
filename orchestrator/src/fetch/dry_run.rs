//! What a fetch would do, without doing it: `evalctl run --dry-run` reads the
//! manifest, the pins and the data root — no network, nothing written.

use std::path::Path;

use super::hash::Sha256Stream;
use super::options::{lock_path, FetchOptions};
use super::pins::Pins;
use super::sequences::{downloads_of, is_present, local_source, selected, seq_dir, SequenceDir};
use crate::manifest::datasets::{DatasetKind, DatasetsManifest, SequenceSelection};

/// What [`ensure_sequences`](super::ensure_sequences) would do with one selected sequence, found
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

/// The dry-run form of [`ensure_sequences`](super::ensure_sequences): what it would fetch for the
/// selection, reading only the manifest, the lock file and the data root —
/// no network, nothing written.
pub fn plan_sequences(
    manifest: &DatasetsManifest,
    dataset_name: &str,
    selection: &SequenceSelection,
    opts: &FetchOptions,
) -> anyhow::Result<Vec<PendingFetch>> {
    let (dataset, picked) = selected(manifest, dataset_name, selection)?;
    let lock = Pins::load(&lock_path(manifest, opts))?;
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
                        let mut h = Sha256Stream::new();
                        for (file, digest) in many {
                            h.update(format!("{file} {digest}\n").as_bytes());
                        }
                        Some(h.finish_hex())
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

//! `evalctl datasets verify`: downloaded archives re-hashed against the
//! manifest and datasets.lock, fetched sequences checked for completeness.

use std::path::{Path, PathBuf};

use anyhow::Context;

use crate::fetch::{self, FetchOptions};
use crate::manifest::datasets::DatasetsManifest;

/// Re-hash the downloaded archives of `m` (or of its dataset `only`) under
/// `data_root` against the manifest and the lock file (`lock`, default
/// datasets.lock beside the manifest), check every fetched sequence, print
/// one line each and the count; true when nothing failed.
pub fn verify(
    m: &DatasetsManifest,
    data_root: &Path,
    lock: Option<PathBuf>,
    only: Option<&str>,
) -> anyhow::Result<bool> {
    let only = only.map(|o| m.canonical_name(o));
    let only = only.as_deref();
    let opts = FetchOptions {
        lock_path: lock,
        ..FetchOptions::default()
    };
    let lock = fetch::Pins::load(&fetch::lock_path(m, &opts))?;
    let mut bad = 0usize;
    let mut checked = 0usize;
    for (name, d) in &m.datasets {
        if only.is_some_and(|o| o != name) {
            continue;
        }
        let downloads = data_root.join(name).join(".downloads");
        let mut dls: Vec<crate::manifest::datasets::Download> =
            d.archives.values().cloned().collect();
        dls.extend(d.sequences.iter().filter_map(|s| s.own_download()));
        for dl in dls {
            let file = downloads.join(dl.cache_name());
            if !file.is_file() {
                continue;
            }
            checked += 1;
            let key = format!("{name}/{}", dl.cache_name());
            let (h, size) = fetch::hash::hash_file(&file, None)
                .with_context(|| format!("cannot read {}", file.display()))?;
            let digest = h.finish_hex();
            let want = dl
                .sha256
                .clone()
                .map(|s| (s, "manifest"))
                .or_else(|| lock.get(&key).map(|e| (e.sha256.clone(), "datasets.lock")));
            match want {
                Some((w, _)) if w.eq_ignore_ascii_case(&digest) => {
                    println!("ok       {} ({size} bytes)", file.display())
                }
                Some((w, src)) => {
                    bad += 1;
                    println!(
                        "MISMATCH {}: expected {w} ({src}), actual {digest}",
                        file.display()
                    );
                }
                None => println!(
                    "unlocked {}: sha256 {digest} (not in manifest or lock)",
                    file.display()
                ),
            }
        }
        for s in &d.sequences {
            let dir = data_root.join(name).join(&s.name);
            if !dir.exists() {
                continue;
            }
            checked += 1;
            match check_sequence(&dir) {
                Ok(n) => println!("ok       {} ({n} frames)", dir.display()),
                Err(e) => {
                    bad += 1;
                    println!("BROKEN   {}: {e:#}", dir.display());
                }
            }
        }
    }
    println!("{checked} checked, {bad} failed");
    Ok(bad == 0)
}

/// A canonical sequence folder is complete: sequence.json, calibration.yaml, and every listed image.
fn check_sequence(dir: &Path) -> anyhow::Result<usize> {
    let meta = crate::adapt::SequenceMeta::load(&dir.join("sequence.json"))?;
    crate::adapt::Calibration::load(&dir.join("calibration.yaml"))?;
    let list = dir.join("rgb.txt");
    let text = std::fs::read_to_string(&list)
        .with_context(|| format!("cannot read {}", list.display()))?;
    let mut n = 0;
    for (i, l) in text.lines().enumerate() {
        let mut it = l.split_whitespace();
        let (Some(_), Some(p)) = (it.next(), it.next()) else {
            continue;
        };
        if !dir.join(p).is_file() {
            anyhow::bail!("{}:{}: image {p} is missing", list.display(), i + 1);
        }
        n += 1;
    }
    if n != meta.frames {
        anyhow::bail!(
            "rgb.txt lists {n} frames, sequence.json says {}",
            meta.frames
        );
    }
    Ok(n)
}

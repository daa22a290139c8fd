//! Scanning a results tree: every `run.json` under
//! `<results>/<dataset>/<sequence>/<algorithm>/<run-key>/`.
//!
//! The tree has a fixed depth, so the scan lists exactly four directory levels
//! (no recursive walk into run outputs, which may hold thousands of files) and
//! parses the records in parallel (rayon). A record that cannot be read or
//! parsed is reported, not fatal: `status` shows it, `run` re-plans it.

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::{RunRecord, StoreError, RUN_JSON};

/// One run directory found by [`scan`].
#[derive(Debug)]
pub struct ScannedRun {
    pub dir: PathBuf,
    pub record: Result<RunRecord, StoreError>,
}

fn subdirs(dir: &Path) -> Vec<PathBuf> {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut out: Vec<PathBuf> = rd
        .filter_map(|e| e.ok())
        .filter(|e| {
            let name = e.file_name();
            let hidden = name.to_string_lossy().starts_with('.');
            !hidden && e.file_type().map(|t| t.is_dir()).unwrap_or(false)
        })
        .map(|e| e.path())
        .collect();
    out.sort();
    out
}

/// Every run directory (one holding `run.json`) of the results root, sorted by
/// path. The `reports/` folder of the root is skipped.
pub fn run_dirs(root: &Path) -> Vec<PathBuf> {
    let datasets: Vec<PathBuf> = subdirs(root)
        .into_iter()
        .filter(|d| d.file_name().is_some_and(|n| n != "reports"))
        .collect();
    let mut dirs: Vec<PathBuf> = datasets
        .par_iter()
        .flat_map_iter(|d| {
            subdirs(d).into_iter().flat_map(|s| {
                subdirs(&s).into_iter().flat_map(|a| {
                    subdirs(&a)
                        .into_iter()
                        .filter(|k| k.join(RUN_JSON).is_file())
                })
            })
        })
        .collect();
    dirs.sort();
    dirs
}

/// Read every record of the results root.
pub fn scan(root: &Path) -> Vec<ScannedRun> {
    run_dirs(root)
        .into_par_iter()
        .map(|dir| {
            let record = RunRecord::load(&dir);
            ScannedRun { dir, record }
        })
        .collect()
}

/// Read the records of the given run directories (missing ones → `None`), in
/// parallel. This is the resume scan: the plan knows every directory.
pub fn load_many(dirs: &[PathBuf]) -> Vec<Option<Result<RunRecord, StoreError>>> {
    dirs.par_iter()
        .map(|d| {
            if d.join(RUN_JSON).is_file() {
                Some(RunRecord::load(d))
            } else {
                None
            }
        })
        .collect()
}

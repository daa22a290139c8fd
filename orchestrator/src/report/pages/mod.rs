//! The report's drill-down pages, beside `report.html` in the report folder:
//!
//! - `runs/<run key>.html`, one per run ([`run`]): the record (state, executor,
//!   attempt, timings, exit, stop reason and signals, peak memory), every field
//!   of `metrics.json`, the run's plots, the tails of its logs, its folder;
//! - `sequences/<dataset>--<sequence>.html`, one per sequence table
//!   ([`sequence`]): every algorithm's registered median-ATE trial over the
//!   ground truth (top and side views) and the interactive 3D view
//!   ([`super::view3d`]).
//!
//! Like `report.html`, every page is one self-contained file (images as `data:`
//! URIs, three.js inlined): it opens offline from `file://`. Everything a page
//! shows is read from the results store (run.json, metrics.json, poses.txt,
//! the logs, the analysis plots) and the sequence's ground truth; what cannot be
//! read is said on the page, never a failure of the report. Runner output is
//! hostile: it is shown HTML-escaped with control characters made visible.

mod parts;
pub mod paths;
pub mod run;
pub mod sequence;

use std::path::{Path, PathBuf};

use crate::fsutil::write_atomic;
use crate::report::error::ReportError;
use crate::report::model::Report;
pub use paths::{run_page, sequence_page};

/// Write every run page and every sequence page of `report` into `dir`.
pub fn write_pages(
    report: &Report,
    dir: &Path,
    files: &mut Vec<PathBuf>,
) -> Result<(), ReportError> {
    for r in &report.runs {
        let html = run::render(report, r);
        files.push(write(dir, &run_page(&r.run_key), &html)?);
    }
    for t in &report.tables {
        let Some(seq) = &t.sequence else { continue };
        let html = sequence::render(report, t)?;
        files.push(write(dir, &sequence_page(&t.dataset, seq), &html)?);
    }
    Ok(())
}

fn write(dir: &Path, rel: &str, html: &str) -> Result<PathBuf, ReportError> {
    let path = dir.join(rel);
    let mk = |source| ReportError::Write {
        path: path.clone(),
        source,
    };
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(mk)?;
    }
    write_atomic(&path, html.as_bytes()).map_err(mk)?;
    Ok(path)
}

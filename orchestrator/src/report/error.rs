//! What can go wrong while a report is generated.

use std::path::PathBuf;

/// Errors of report generation.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("no run found under {0} (run `evalctl run` first, or pass --results DIR)")]
    NoRuns(PathBuf),
    #[error("invalid report name {0:?}: use letters, digits, '-', '_' or '.' only")]
    BadName(String),
    #[error("cannot write {path}: {source}")]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error(transparent)]
    Plot(#[from] posetools::plot::PlotError),
}

//! The report's file formats: one file per format, all from the same [`Report`].
//!
//! Human formats (Markdown, LaTeX, HTML text) print a cell as `median [min–max]`
//! (just the median for one trial, `—` when no trial has the metric) with
//! [`MetricId::display`]'s precision; machine formats (JSON, CSV, and the HTML
//! `data-*` attributes) carry the full `f64` (Rust's shortest round-trip form), so a
//! reader can check every number against the `metrics.json` it came from.

pub mod csv;
pub mod html;
pub mod latex;
pub mod markdown;

use std::path::{Path, PathBuf};

use super::{Cell, Column, MetricId, Report, ReportError, Summary};
use crate::fsutil::write_atomic;

/// Write `report.{md,csv,json,tex,html}` and `runs.csv` into `dir`; report.tex
/// with `tex_columns`.
pub fn write_all(
    report: &Report,
    dir: &Path,
    tex_columns: &[Column],
) -> Result<Vec<PathBuf>, ReportError> {
    let json = serde_json::to_vec_pretty(report).map_err(|e| ReportError::Write {
        path: dir.join("report.json"),
        source: std::io::Error::other(e),
    })?;
    let outputs: Vec<(&str, Vec<u8>)> = vec![
        ("report.md", markdown::render(report).into_bytes()),
        ("report.csv", csv::render_cells(report).into_bytes()),
        ("runs.csv", csv::render_runs(report).into_bytes()),
        ("report.json", json),
        (
            "report.tex",
            latex::render(report, tex_columns).into_bytes(),
        ),
        ("report.html", html::render(report, dir)?.into_bytes()),
    ];
    let mut files = Vec::new();
    for (name, bytes) in outputs {
        let path = dir.join(name);
        write_atomic(&path, &bytes).map_err(|source| ReportError::Write {
            path: path.clone(),
            source,
        })?;
        files.push(path);
    }
    Ok(files)
}

/// `median [min–max]`, the median alone for one trial, `—` for none.
pub fn summary_text(id: MetricId, s: Option<&Summary>) -> String {
    match s {
        None => "—".into(),
        Some(s) if s.n == 1 || s.min == s.max => id.display(s.median),
        Some(s) => format!(
            "{} [{}–{}]",
            id.display(s.median),
            id.display(s.min),
            id.display(s.max)
        ),
    }
}

/// The text of one metric cell, with M6's never-converged count.
pub fn cell_text(cell: &Cell, id: MetricId) -> String {
    let base = summary_text(id, cell.get(id));
    if id == MetricId::M6 && cell.m6_never > 0 {
        let never = format!("never ×{}", cell.m6_never);
        if cell.get(id).is_some() {
            format!("{base}; {never}")
        } else {
            never
        }
    } else {
        base
    }
}

/// A run's own value of a metric for people (`—` when absent, `never` for M6 null).
pub fn run_value_text(m: Option<&crate::store::Metrics>, id: MetricId) -> String {
    match m {
        None => "—".into(),
        Some(m) => match id.value(m) {
            Some(v) => id.display(v),
            None if id == MetricId::M6 && super::never_converged(m) => "never".into(),
            None => "—".into(),
        },
    }
}

/// The text of a [`Column`] of a cell.
pub fn column_text(cell: &Cell, col: Column) -> String {
    match col {
        Column::Runs => format!("{}/{}", cell.analysed, cell.runs),
        Column::Metric(m) => cell_text(cell, m),
        Column::States => cell.states_text(),
    }
}

/// The rank column: `1`, `2`, … or `–` for an unranked (failed) row.
pub fn rank_text(cell: &Cell) -> String {
    cell.rank.map_or("–".into(), |r| r.to_string())
}

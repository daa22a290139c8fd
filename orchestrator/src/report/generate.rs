//! Writing a report: select the runs, build the [`Report`], and write every
//! format, the charts and the drill-down pages into `<results>/reports/<name>/`.

use std::path::{Path, PathBuf};

use super::collect::{collect_runs, RunRow};
use super::column::Column;
use super::error::ReportError;
use super::model::Report;
use super::{charts, compare, format, pages};

/// Options of [`generate`].
#[derive(Debug, Clone, Default)]
pub struct ReportOptions {
    /// The results root.
    pub results: PathBuf,
    /// Only this dataset.
    pub dataset: Option<String>,
    /// The report's folder name under `<results>/reports/`.
    pub name: String,
    /// Only these run directories (e.g. the runs one batch planned); `None`:
    /// every run of the tree.
    pub only: Option<Vec<PathBuf>>,
    /// The columns of report.tex (`None`: [`Column::TEX_DEFAULT`]).
    pub tex_columns: Option<Vec<Column>>,
}

/// What [`generate`] wrote.
#[derive(Debug, Clone)]
pub struct ReportOutput {
    pub dir: PathBuf,
    pub files: Vec<PathBuf>,
    pub report: Report,
}

/// The folder of report `name`: `<results>/reports/<name>/`.
pub fn report_dir(results: &Path, name: &str) -> PathBuf {
    results.join("reports").join(name)
}

/// The runs a report of `opts` covers: those of `opts.results` (of
/// `opts.dataset`), restricted to `opts.only` when given.
pub fn select_runs(opts: &ReportOptions) -> Vec<RunRow> {
    let mut runs = collect_runs(&opts.results, opts.dataset.as_deref());
    if let Some(only) = &opts.only {
        // Compared as absolute paths: `only` may be absolute (as `evalctl run`
        // plans them) while `results` was given relative, or the other way.
        let abs = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
        let keep: std::collections::BTreeSet<PathBuf> = only.iter().map(|d| abs(d)).collect();
        let root = abs(&opts.results);
        runs.retain(|r| keep.contains(&root.join(&r.dir)));
    }
    runs
}

/// Collect the runs of `opts.results`, build the report and write every format.
pub fn generate(opts: &ReportOptions) -> Result<ReportOutput, ReportError> {
    generate_with(opts, None)
}

/// [`generate`] with an optional nightly comparison section.
pub fn generate_with(
    opts: &ReportOptions,
    nightly: Option<compare::Comparison>,
) -> Result<ReportOutput, ReportError> {
    let valid = !opts.name.is_empty()
        && opts.name != "."
        && opts.name != ".."
        && opts
            .name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c));
    if !valid {
        return Err(ReportError::BadName(opts.name.clone()));
    }
    let runs = select_runs(opts);
    if runs.is_empty() {
        return Err(ReportError::NoRuns(opts.results.clone()));
    }
    let mut report = Report::build(&opts.name, &opts.results, opts.dataset.as_deref(), runs);
    report.nightly = nightly;
    let dir = report_dir(&opts.results, &opts.name);
    let mut files = Vec::new();
    report.charts = charts::write_charts(&report, &dir, &mut files)?;
    let tex_columns = match &opts.tex_columns {
        Some(c) => c.clone(),
        None => Column::parse_list(Column::TEX_DEFAULT).unwrap_or_else(|_| Column::all()),
    };
    files.extend(format::write_all(&report, &dir, &tex_columns)?);
    pages::write_pages(&report, &dir, &mut files)?;
    Ok(ReportOutput { dir, files, report })
}

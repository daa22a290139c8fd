//! The batch report: ranked tables and charts over a results tree.
//!
//! A report is rebuilt from the files of the results store alone (`run.json` is the
//! source of truth, `analysis/metrics.json` holds the numbers), so it can be
//! regenerated at any time and never disagrees with the runs it summarises.
//!
//! ## What it shows (the thesis's tables 9.1–9.6)
//! For every dataset, one table per sequence with one row per algorithm, and one
//! table over the whole dataset (all its sequences). A row's *cell* is the set of
//! trials of that algorithm on that sequence (or dataset). For every metric —
//! M1, M2(u1), M2(u2), M3, M3*, M4, M5, M6, ATE rmse, RPE rmse — the cell shows
//! the **median** over the analysed trials and the **min–max** range.
//! The median of an even count is the mean of the two middle values (the usual
//! definition, numpy's `median`). M6 is summarised over the trials that converged;
//! trials that never did are counted (`m6_never`).
//!
//! Beside the accuracy, every cell shows what its trials cost ([`cost`]): CPU
//! seconds, peak memory, median and 95th-percentile frame latency and the
//! real-time factor (marked "(paced)" when the runner fed frames at the
//! sequence's rate), median [min–max] over the trials that ran to their end;
//! `—` when not measured, never 0.
//!
//! Rows are **ranked by the median M3** (higher is better, the thesis's single
//! score), ties broken by the lower median ATE rmse. Failures are never dropped:
//! every row lists its trials' states (`analysed ×2, timed_out ×1`), a row with no
//! analysed trial is shown unranked at the bottom, and the "all runs" table lists
//! every run with its state and its own numbers.
//!
//! ## Formats (written into `<results>/reports/<name>/`)
//! `report.md`, `report.csv` (one line per cell, full precision), `report.json`
//! (the [`Report`] value: cells and every run with its metrics), `report.tex`
//! (booktabs tables), `report.html` (one self-contained file: images embedded as
//! `data:` URIs, sortable tables by inline JavaScript, no network fetch), and the
//! charts as PNG + SVG under `charts/`: box plots of ATE rmse per algorithm and
//! sequence, bar charts of the median M3 with the min–max range, and a scatter
//! of ATE rmse against the median frame latency (log axes) with the Pareto
//! front drawn and labelled.
//! `report.html` links every run to its page `runs/<run key>.html` and every
//! sequence table to `sequences/<dataset>--<sequence>.html` ([`pages`], the 3D
//! view in [`view3d`]).
//!
//! ## How the modules depend on each other
//! In one direction only, so that each can be read knowing only what is below
//! it: [`escape`] (text made safe for HTML, Markdown, LaTeX, file names)
//! imports nothing from the report; the value types ([`collect`]'s runs,
//! [`metric`], [`cost`]) come next, then [`table`] (cells ranked), then what is
//! computed from tables ([`pareto`], [`confidence`]) and [`compare`], then
//! [`model`] (the [`Report`] and how it is built). The content of the pages
//! ([`pages`], [`view3d`], the sections of [`compare`] and [`confidence`]) uses
//! only those; the document writers ([`format`](mod@format)) and [`charts`] call the
//! content, never the other way; [`generate`](mod@generate) writes it all. Modules import
//! each other by their own paths: the re-exports below are for the rest of the
//! crate.

pub mod charts;
pub mod collect;
pub mod column;
pub mod compare;
pub mod confidence;
pub mod cost;
#[cfg(test)]
mod cost_tests;
pub mod error;
pub mod escape;
pub mod format;
pub mod generate;
pub mod metric;
pub mod model;
pub mod pages;
pub mod pareto;
pub mod series;
pub mod table;
pub mod view3d;

pub use collect::{collect_runs, RunRow};
pub use column::Column;
pub use cost::CostId;
pub use error::ReportError;
pub use escape::slug;
pub use generate::{generate, generate_with, report_dir, select_runs, ReportOptions, ReportOutput};
pub use metric::{never_converged, MetricId, Summary};
pub use model::{ChartFile, Report};
pub use table::{rank_cells, Cell, Table};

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

pub mod charts;
pub mod collect;
pub mod compare;
pub mod confidence;
pub mod cost;
pub mod format;
pub mod pages;
pub mod series;
pub mod view3d;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::store::Metrics;
pub use collect::{collect_runs, RunRow};
pub use cost::CostId;

/// One column of the tables: a scalar drawn from a run's `metrics.json`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MetricId {
    M1,
    M2U1,
    M2U2,
    M3,
    M3Star,
    M4,
    M5,
    M6,
    AteRmse,
    /// The keyframe trajectory's ATE rmse (metrics.json `keyframes.ate.rmse`).
    KfAteRmse,
    RpeRmse,
}

impl MetricId {
    /// Every column, in table order.
    pub const ALL: [MetricId; 11] = [
        MetricId::M1,
        MetricId::M2U1,
        MetricId::M2U2,
        MetricId::M3,
        MetricId::M3Star,
        MetricId::M4,
        MetricId::M5,
        MetricId::M6,
        MetricId::AteRmse,
        MetricId::KfAteRmse,
        MetricId::RpeRmse,
    ];

    /// The key used in JSON, CSV and HTML attributes (the metrics.json field name,
    /// or `ate_rmse` / `rpe_rmse` for `ate.rmse` / `rpe.rmse`).
    pub fn key(self) -> &'static str {
        match self {
            MetricId::M1 => "m1",
            MetricId::M2U1 => "m2_u1",
            MetricId::M2U2 => "m2_u2",
            MetricId::M3 => "m3",
            MetricId::M3Star => "m3_star",
            MetricId::M4 => "m4",
            MetricId::M5 => "m5",
            MetricId::M6 => "m6",
            MetricId::AteRmse => "ate_rmse",
            MetricId::KfAteRmse => "kf_ate_rmse",
            MetricId::RpeRmse => "rpe_rmse",
        }
    }

    /// Column header for people.
    pub fn header(self) -> &'static str {
        match self {
            MetricId::M1 => "M1 [%]",
            MetricId::M2U1 => "M2(u1) [%]",
            MetricId::M2U2 => "M2(u2) [%]",
            MetricId::M3 => "M3",
            MetricId::M3Star => "M3*",
            MetricId::M4 => "M4 [m]",
            MetricId::M5 => "M5 [s]",
            MetricId::M6 => "M6 [s]",
            MetricId::AteRmse => "ATE rmse [m]",
            MetricId::KfAteRmse => "KF ATE rmse [m]",
            MetricId::RpeRmse => "RPE rmse [m]",
        }
    }

    /// The value of this metric in one run's metrics (None: absent, or M6 never
    /// converged — see [`never_converged`]).
    pub fn value(self, m: &Metrics) -> Option<f64> {
        match self {
            MetricId::M1 => m.m1,
            MetricId::M2U1 => m.m2_u1,
            MetricId::M2U2 => m.m2_u2,
            MetricId::M3 => m.m3,
            MetricId::M3Star => m.m3_star,
            MetricId::M4 => m.m4,
            MetricId::M5 => m.m5,
            MetricId::M6 => m.m6.flatten(),
            MetricId::AteRmse => m.ate.map(|a| a.rmse),
            MetricId::KfAteRmse => m.keyframes.as_ref().and_then(|k| k.ate).map(|a| a.rmse),
            MetricId::RpeRmse => m.rpe.map(|a| a.rmse),
        }
    }

    /// Fractions (M1, M2) are stored in [0, 1] and printed as percent.
    pub fn is_percent(self) -> bool {
        matches!(self, MetricId::M1 | MetricId::M2U1 | MetricId::M2U2)
    }

    /// Format a value for people (percent for fractions; 3 significant decimals).
    pub fn display(self, v: f64) -> String {
        match self {
            _ if self.is_percent() => format!("{:.1}", 100.0 * v),
            MetricId::M3 | MetricId::M3Star => format!("{v:.3}"),
            MetricId::M5 | MetricId::M6 => format!("{v:.2}"),
            _ => format_length(v),
        }
    }
}

/// A column of the human tables besides the rank and the algorithm (always
/// shown) and, in dataset-wide tables, the coverage (always shown there).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Column {
    /// analysed / runs.
    Runs,
    Metric(MetricId),
    /// What the trials cost (CPU, memory, latency, real-time factor).
    Cost(CostId),
    /// The runs' states (`analysed ×2, crashed ×1`).
    States,
}

impl Column {
    /// Every column, in table order (what report.md and report.html show).
    pub fn all() -> Vec<Column> {
        let mut v = vec![Column::Runs];
        v.extend(MetricId::ALL.iter().map(|&m| Column::Metric(m)));
        v.extend(CostId::ALL.iter().map(|&c| Column::Cost(c)));
        v.push(Column::States);
        v
    }

    /// report.tex's default: the columns a thesis page has room for.
    pub const TEX_DEFAULT: &'static str = "runs,m1,m3,ate";

    /// Names accepted by `--columns`.
    pub const NAMES: &'static str =
        "runs, m1, m2_u1, m2_u2, m3, m3_star, m4, m5, m6, ate (ate_rmse), kf_ate (kf_ate_rmse), rpe (rpe_rmse), cpu (cpu_s), peak_mb (peak_memory_bytes), latency (latency_median_s), latency_p95 (latency_p95_s), rtf (real_time_factor), states, all";

    /// Parse `m1,m3,ate,…` (the metric keys of metrics.json, `ate`/`rpe` for their
    /// rmse, `runs`, `states`, `all`).
    pub fn parse_list(spec: &str) -> Result<Vec<Column>, String> {
        let mut out = Vec::new();
        for name in spec.split(',').map(str::trim).filter(|n| !n.is_empty()) {
            let col = match name.to_ascii_lowercase().as_str() {
                "all" => {
                    out.extend(Column::all());
                    continue;
                }
                "runs" => Column::Runs,
                "states" => Column::States,
                "ate" => Column::Metric(MetricId::AteRmse),
                "kf_ate" => Column::Metric(MetricId::KfAteRmse),
                "rpe" => Column::Metric(MetricId::RpeRmse),
                "cpu" => Column::Cost(CostId::CpuS),
                "peak_mb" => Column::Cost(CostId::PeakMemoryBytes),
                "latency" => Column::Cost(CostId::LatencyMedianS),
                "latency_p95" => Column::Cost(CostId::LatencyP95S),
                "rtf" => Column::Cost(CostId::RealTimeFactor),
                n => match MetricId::ALL.iter().find(|m| m.key() == n) {
                    Some(&m) => Column::Metric(m),
                    None => match CostId::ALL.iter().find(|c| c.key() == n) {
                        Some(&c) => Column::Cost(c),
                        None => {
                            return Err(format!(
                                "unknown column {name:?}: use {} (comma separated)",
                                Column::NAMES
                            ))
                        }
                    },
                },
            };
            if !out.contains(&col) {
                out.push(col);
            }
        }
        if out.is_empty() {
            return Err(format!("no column given: use {}", Column::NAMES));
        }
        Ok(out)
    }

    /// Column header for people.
    pub fn header(self) -> &'static str {
        match self {
            Column::Runs => "runs",
            Column::Metric(m) => m.header(),
            Column::Cost(c) => c.header(),
            Column::States => "states",
        }
    }
}

/// Lengths in metres with enough digits for millimetre-level errors.
fn format_length(v: f64) -> String {
    if v != 0.0 && v.abs() < 0.001 {
        format!("{v:.2e}")
    } else {
        format!("{v:.4}")
    }
}

/// True when the run computed M6 and the estimate never converged (`"m6": null`).
pub fn never_converged(m: &Metrics) -> bool {
    matches!(m.m6, Some(None))
}

/// Median and range of one metric over the trials of a cell.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Number of trials that had a value.
    pub n: usize,
    pub median: f64,
    pub min: f64,
    pub max: f64,
}

impl Summary {
    /// Summary of the finite values (None when there is none). The median of an
    /// even count is the mean of the two middle values.
    pub fn of(values: &[f64]) -> Option<Summary> {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(|a, b| a.total_cmp(b));
        let n = v.len();
        let median = if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        };
        Some(Summary {
            n,
            median,
            min: v[0],
            max: v[n - 1],
        })
    }
}

/// One row of a table: an algorithm's trials on a sequence (or a whole dataset).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    pub algorithm: String,
    /// 1-based rank by median M3 within the table; None when nothing was analysed.
    pub rank: Option<usize>,
    /// Number of runs (trials) in the cell, whatever their state.
    pub runs: usize,
    /// Number of runs with metrics.
    pub analysed: usize,
    /// Runs per state name (`analysed`, `timed_out`, …).
    pub states: BTreeMap<String, usize>,
    /// Median / min / max per metric key (absent: no trial had it).
    pub metrics: BTreeMap<String, Summary>,
    /// Trials that computed M6 and never converged.
    pub m6_never: usize,
    /// The run keys of the cell, in trial order.
    pub run_keys: Vec<String>,
    /// Median / min / max per cost key ([`CostId::key`], SI units) over the
    /// trials that ran to their end (absent: none measured it).
    #[serde(default)]
    pub cost: BTreeMap<String, Summary>,
    /// Of the trials counted in `real_time_factor`, those whose runner paced
    /// the frames (their RTF says nothing about speed).
    #[serde(default)]
    pub paced: usize,
}

impl Cell {
    /// The summary of one metric.
    pub fn get(&self, m: MetricId) -> Option<&Summary> {
        self.metrics.get(m.key())
    }

    /// "analysed ×2, timed_out ×1".
    pub fn states_text(&self) -> String {
        self.states
            .iter()
            .map(|(s, n)| format!("{s} ×{n}"))
            .collect::<Vec<_>>()
            .join(", ")
    }

    fn from_runs(algorithm: &str, runs: &[&RunRow]) -> Cell {
        let mut states = BTreeMap::new();
        for r in runs {
            *states.entry(r.state.clone()).or_insert(0) += 1;
        }
        let with: Vec<&Metrics> = runs.iter().filter_map(|r| r.metrics.as_ref()).collect();
        let mut metrics = BTreeMap::new();
        for id in MetricId::ALL {
            let vals: Vec<f64> = with.iter().filter_map(|m| id.value(m)).collect();
            if let Some(s) = Summary::of(&vals) {
                metrics.insert(id.key().to_string(), s);
            }
        }
        let mut sorted: Vec<&&RunRow> = runs.iter().collect();
        sorted.sort_by_key(|r| (r.sequence.clone(), r.trial));
        let (cost, paced) = cost::summarise(runs);
        Cell {
            algorithm: algorithm.to_string(),
            rank: None,
            runs: runs.len(),
            analysed: with.len(),
            states,
            metrics,
            m6_never: with.iter().filter(|m| never_converged(m)).count(),
            run_keys: sorted.iter().map(|r| r.run_key.clone()).collect(),
            cost,
            paced,
        }
    }

    /// The summary of one cost.
    pub fn cost_of(&self, c: CostId) -> Option<&Summary> {
        self.cost.get(c.key())
    }
}

/// Rank cells in place and sort them: by median M3 descending, then median ATE
/// rmse ascending, then name; cells without M3 come last, unranked.
pub fn rank_cells(cells: &mut [Cell]) {
    let key = |c: &Cell| {
        (
            c.get(MetricId::M3).map(|s| s.median),
            c.get(MetricId::AteRmse).map(|s| s.median),
        )
    };
    cells.sort_by(|a, b| {
        let (ma, aa) = key(a);
        let (mb, ab) = key(b);
        match (ma, mb) {
            (Some(x), Some(y)) => y
                .total_cmp(&x)
                .then_with(|| {
                    aa.unwrap_or(f64::INFINITY)
                        .total_cmp(&ab.unwrap_or(f64::INFINITY))
                })
                .then_with(|| a.algorithm.cmp(&b.algorithm)),
            (Some(_), None) => std::cmp::Ordering::Less,
            (None, Some(_)) => std::cmp::Ordering::Greater,
            (None, None) => a.algorithm.cmp(&b.algorithm),
        }
    });
    for (i, c) in cells.iter_mut().enumerate() {
        c.rank = c.get(MetricId::M3).map(|_| i + 1);
    }
}

/// One ranked table: a sequence of a dataset, or the whole dataset (`sequence: None`).
///
/// A dataset-wide table is **fair**: it ranks the algorithms only over the
/// sequences every one of them ran (`compared`; an algorithm with no analysed
/// run anywhere does not narrow it — it is unranked anyway), shows each
/// algorithm's coverage (sequences it ran / `sequences`), and keeps the runs on
/// the other sequences apart (`apart`, unranked). Otherwise an algorithm run on
/// an easy sequence only would outrank one that was also tried on a hard one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Table {
    pub dataset: String,
    /// None: the dataset-wide table.
    pub sequence: Option<String>,
    pub cells: Vec<Cell>,
    /// Dataset-wide: every sequence of the dataset in the report.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sequences: Vec<String>,
    /// Dataset-wide: the sequences the ranking compares over (run by every
    /// algorithm that has an analysed run); `cells` hold only their runs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compared: Option<Vec<String>>,
    /// Dataset-wide: per algorithm, the sequences it ran (any state).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub coverage: BTreeMap<String, Vec<String>>,
    /// Dataset-wide: per algorithm, its runs on the sequences outside
    /// `compared` (unranked, `rank` None).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub apart: Vec<Cell>,
}

impl Table {
    /// "tum / fr1_xyz", "tum (all sequences)", or "tum (1 of 2 sequences: those
    /// every algorithm ran)" when the comparison leaves sequences out.
    pub fn title(&self) -> String {
        match (&self.sequence, &self.compared) {
            (Some(s), _) => format!("{} / {}", self.dataset, s),
            (None, Some(c)) if c.len() < self.sequences.len() => format!(
                "{} ({} of {} sequences: those every algorithm ran)",
                self.dataset,
                c.len(),
                self.sequences.len()
            ),
            (None, _) => format!("{} (all sequences)", self.dataset),
        }
    }

    /// "3/4": the sequences `algorithm` ran of the table's sequences (dataset-wide
    /// tables only).
    pub fn coverage_text(&self, algorithm: &str) -> Option<String> {
        if self.sequence.is_some() {
            return None;
        }
        let n = self.coverage.get(algorithm).map_or(0, Vec::len);
        Some(format!("{n}/{}", self.sequences.len()))
    }

    /// For people: which sequences the ranking compares over, and what is apart
    /// (dataset-wide tables only).
    pub fn comparison_note(&self) -> Option<String> {
        if self.sequence.is_some() {
            return None;
        }
        let compared = self.compared.as_deref().unwrap_or(&[]);
        let mut note = if compared.is_empty() {
            "Not ranked: no sequence was run by every algorithm.".to_string()
        } else if compared.len() == self.sequences.len() {
            format!(
                "Ranked over all {} sequences (every algorithm ran each): {}.",
                compared.len(),
                compared.join(", ")
            )
        } else {
            format!(
                "Ranked only over the {} of {} sequences every algorithm ran: {}.",
                compared.len(),
                self.sequences.len(),
                compared.join(", ")
            )
        };
        if !self.apart.is_empty() {
            let others: Vec<String> = self
                .apart
                .iter()
                .map(|c| {
                    let seqs = self.coverage.get(&c.algorithm).map_or(Vec::new(), |v| {
                        v.iter()
                            .filter(|s| !compared.contains(s))
                            .cloned()
                            .collect()
                    });
                    format!("{} on {}", c.algorithm, seqs.join(", "))
                })
                .collect();
            note.push_str(&format!(
                " Not compared (listed apart): {}.",
                others.join("; ")
            ));
        }
        Some(note)
    }

    /// A stable identifier for anchors and chart names.
    pub fn id(&self) -> String {
        let raw = match &self.sequence {
            Some(s) => format!("{}--{}", self.dataset, s),
            None => format!("{}--all", self.dataset),
        };
        slug(&raw)
    }
}

/// Lower-case letters, digits, `-` and `_` only (file names, HTML ids).
pub fn slug(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect()
}

/// A chart written with the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChartFile {
    pub dataset: String,
    /// "ate_box", "m3_bar" or "pareto".
    pub kind: String,
    pub title: String,
    /// Paths relative to the report directory.
    pub png: String,
    pub svg: String,
}

/// Runs of one dataset grouped by sequence (None: all sequences) and algorithm.
type BySequence<'a> = BTreeMap<Option<&'a str>, BTreeMap<&'a str, Vec<&'a RunRow>>>;

/// The whole report (what `report.json` holds).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    pub name: String,
    pub generated_at: String,
    pub results: PathBuf,
    /// The dataset filter, if any.
    pub dataset_filter: Option<String>,
    pub tables: Vec<Table>,
    /// Every run, sorted by dataset, sequence, algorithm, trial.
    pub runs: Vec<RunRow>,
    pub charts: Vec<ChartFile>,
    /// Extra sections (the nightly comparison), rendered after the tables.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nightly: Option<compare::Comparison>,
    /// Rankings with confidence, one per table ([`confidence`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub confidence: Vec<confidence::TableConfidence>,
    /// Per dataset, ATE rmse against median frame latency and its Pareto
    /// front ([`cost`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pareto: Vec<cost::Pareto>,
}

impl Report {
    /// Build the tables from runs (no I/O): per dataset, one table per sequence and
    /// one over all its sequences.
    pub fn build(
        name: &str,
        results: &Path,
        dataset_filter: Option<&str>,
        mut runs: Vec<RunRow>,
    ) -> Report {
        runs.sort_by(|a, b| {
            (&a.dataset, &a.sequence, &a.algorithm, a.trial, &a.run_key).cmp(&(
                &b.dataset,
                &b.sequence,
                &b.algorithm,
                b.trial,
                &b.run_key,
            ))
        });
        let mut by_ds: BTreeMap<&str, BySequence<'_>> = BTreeMap::new();
        for r in &runs {
            let ds = by_ds.entry(r.dataset.as_str()).or_default();
            for seq in [Some(r.sequence.as_str()), None] {
                ds.entry(seq)
                    .or_default()
                    .entry(r.algorithm.as_str())
                    .or_default()
                    .push(r);
            }
        }
        let mut tables = Vec::new();
        for (dataset, seqs) in &by_ds {
            // Sequences first (BTreeMap puts None first: move it to the end).
            let mut order: Vec<&Option<&str>> = seqs.keys().filter(|k| k.is_some()).collect();
            order.push(&None);
            for seq in order {
                let Some(algos) = seqs.get(seq) else { continue };
                if seq.is_none() {
                    tables.push(dataset_table(dataset, algos));
                    continue;
                }
                let mut cells: Vec<Cell> = algos
                    .iter()
                    .map(|(algo, rs)| Cell::from_runs(algo, rs))
                    .collect();
                rank_cells(&mut cells);
                tables.push(Table {
                    dataset: dataset.to_string(),
                    sequence: seq.map(str::to_string),
                    cells,
                    sequences: Vec::new(),
                    compared: None,
                    coverage: BTreeMap::new(),
                    apart: Vec::new(),
                });
            }
        }
        let mut report = Report {
            name: name.to_string(),
            generated_at: chrono::Utc::now().to_rfc3339_opts(chrono::SecondsFormat::Secs, true),
            results: results.to_path_buf(),
            dataset_filter: dataset_filter.map(str::to_string),
            tables,
            runs,
            charts: Vec::new(),
            nightly: None,
            confidence: Vec::new(),
            pareto: Vec::new(),
        };
        report.confidence = confidence::compute(&report);
        report.pareto = report.tables.iter().filter_map(cost::pareto).collect();
        report
    }

    /// The accuracy–latency comparison of a dataset, if any.
    pub fn pareto_of(&self, dataset: &str) -> Option<&cost::Pareto> {
        self.pareto.iter().find(|p| p.dataset == dataset)
    }

    /// The confidence section of a table, if computed.
    pub fn confidence_of(&self, table: &Table) -> Option<&confidence::TableConfidence> {
        let id = table.id();
        self.confidence.iter().find(|c| c.table == id)
    }

    /// The datasets of the report, sorted.
    pub fn datasets(&self) -> Vec<String> {
        let mut d: Vec<String> = self.tables.iter().map(|t| t.dataset.clone()).collect();
        d.dedup();
        d
    }
}

/// The fair dataset-wide table of `dataset` from every run of each algorithm
/// (see [`Table`]).
fn dataset_table(dataset: &str, algos: &BTreeMap<&str, Vec<&RunRow>>) -> Table {
    use std::collections::BTreeSet;
    let ran =
        |rs: &[&RunRow]| -> BTreeSet<String> { rs.iter().map(|r| r.sequence.clone()).collect() };
    let coverage: BTreeMap<String, Vec<String>> = algos
        .iter()
        .map(|(a, rs)| (a.to_string(), ran(rs).into_iter().collect()))
        .collect();
    let sequences: Vec<String> = coverage
        .values()
        .flatten()
        .cloned()
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    // The sequences every algorithm with a result ran; an algorithm whose
    // every run failed is unranked anyway and must not narrow the comparison
    // (with no such algorithm at all: every algorithm counts).
    let with_result: Vec<&str> = algos
        .iter()
        .filter(|(_, rs)| rs.iter().any(|r| r.metrics.is_some()))
        .map(|(a, _)| *a)
        .collect();
    let counted: Vec<&str> = if with_result.is_empty() {
        algos.keys().copied().collect()
    } else {
        with_result
    };
    let mut common: Option<BTreeSet<String>> = None;
    for a in &counted {
        let mine: BTreeSet<String> = coverage[*a].iter().cloned().collect();
        common = Some(match common {
            None => mine,
            Some(c) => c.intersection(&mine).cloned().collect(),
        });
    }
    let common = common.unwrap_or_default();
    let mut cells = Vec::new();
    let mut apart = Vec::new();
    for (algo, rs) in algos {
        let (inside, outside): (Vec<&RunRow>, Vec<&RunRow>) =
            rs.iter().partition(|r| common.contains(&r.sequence));
        if !inside.is_empty() || common.is_empty() {
            cells.push(Cell::from_runs(algo, &inside));
        }
        if !outside.is_empty() {
            apart.push(Cell::from_runs(algo, &outside));
        }
    }
    if common.is_empty() {
        // Nothing in common: nothing to rank; every run is listed apart.
        cells.clear();
    } else {
        rank_cells(&mut cells);
    }
    rank_cells(&mut apart);
    for c in &mut apart {
        c.rank = None;
    }
    Table {
        dataset: dataset.to_string(),
        sequence: None,
        cells,
        sequences,
        compared: Some(common.into_iter().collect()),
        coverage,
        apart,
    }
}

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_median_of_odd_and_even_counts() {
        let s = Summary::of(&[3.0, 1.0, 2.0]).expect("some");
        assert_eq!((s.n, s.median, s.min, s.max), (3, 2.0, 1.0, 3.0));
        let s = Summary::of(&[4.0, 1.0, 2.0, f64::NAN, 3.0]).expect("some");
        assert_eq!((s.n, s.median), (4, 2.5));
        assert!(Summary::of(&[]).is_none());
    }

    fn cell(algo: &str, m3: Option<f64>, ate: Option<f64>) -> Cell {
        let mut metrics = BTreeMap::new();
        let s = |v| Summary {
            n: 1,
            median: v,
            min: v,
            max: v,
        };
        if let Some(v) = m3 {
            metrics.insert("m3".to_string(), s(v));
        }
        if let Some(v) = ate {
            metrics.insert("ate_rmse".to_string(), s(v));
        }
        Cell {
            algorithm: algo.into(),
            rank: None,
            runs: 1,
            analysed: usize::from(m3.is_some()),
            states: BTreeMap::new(),
            metrics,
            m6_never: 0,
            run_keys: vec![],
            cost: BTreeMap::new(),
            paced: 0,
        }
    }

    #[test]
    fn ranking_by_m3_then_ate_failures_last() {
        let mut cells = vec![
            cell("failed", None, None),
            cell("b", Some(3.0), Some(0.2)),
            cell("a", Some(4.0), Some(0.5)),
            cell("c", Some(3.0), Some(0.1)),
        ];
        rank_cells(&mut cells);
        let order: Vec<_> = cells
            .iter()
            .map(|c| (c.algorithm.as_str(), c.rank))
            .collect();
        assert_eq!(
            order,
            vec![
                ("a", Some(1)),
                ("c", Some(2)),
                ("b", Some(3)),
                ("failed", None)
            ]
        );
    }

    #[test]
    fn slugs_are_file_safe() {
        assert_eq!(slug("TUM/fr1 xyz"), "tum_fr1_xyz");
    }
}

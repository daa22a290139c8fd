//! The report value ([`Report`], what `report.json` holds) and how it is built
//! from runs without any I/O: per dataset one ranked table per sequence and one
//! fair table over all its sequences, with the confidence sections and the
//! accuracy–latency comparison.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::collect::RunRow;
use super::compare;
use super::confidence;
use super::pareto::{self, Pareto};
use super::table::{rank_cells, Cell, Table};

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
    /// front ([`pareto`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pareto: Vec<Pareto>,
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
        report.confidence = confidence::compute(&report.tables, &report.runs);
        report.pareto = report.tables.iter().filter_map(pareto::pareto).collect();
        report
    }

    /// The accuracy–latency comparison of a dataset, if any.
    pub fn pareto_of(&self, dataset: &str) -> Option<&Pareto> {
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

//! One ranked table of the report and its rows: a [`Cell`] summarises an
//! algorithm's trials on a sequence (or a whole dataset), a [`Table`] ranks
//! the cells ([`rank_cells`]: by median M3, the thesis's single score).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::collect::RunRow;
use super::cost::{self, CostId};
use super::escape::slug;
use super::metric::{never_converged, MetricId, Summary};
use crate::store::Metrics;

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

    pub(super) fn from_runs(algorithm: &str, runs: &[&RunRow]) -> Cell {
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

#[cfg(test)]
mod tests {
    use super::*;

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
}

//! What the runs cost, in the report: per cell the CPU time, peak memory,
//! frame latency (median and 95th percentile) and real-time factor, as median
//! [min–max] over trials; per dataset the Pareto front of ATE rmse against the
//! median frame latency.
//!
//! The figures come from run.json `resources` (the executor's measurement,
//! [`crate::store::resources`]); peak memory falls back to the record's
//! `peak_memory_bytes` (records written before `resources`). A cell's cost is
//! summarised over the trials that ran to their end (`succeeded*`,
//! `analysed`, `analysis_failed`): a run stopped after two seconds would look
//! cheap. A value no trial measured is "not measured" (`—`), never zero.
//!
//! The real-time factor is the sequence's duration over the run's wall time.
//! When the runner fed the frames at the sequence's rate (`paced`) it is about
//! 1 whatever the algorithm's speed, so the tables mark it "(paced)": then the
//! frame latency is the measure of speed.
//!
//! ## Pareto front
//! Among the algorithm variants of one dataset — the cells of its
//! dataset-wide table, i.e. over the sequences every variant ran — each
//! variant is a point (median frame latency, ATE rmse), both medians over its
//! trials. A point is on the front when no other point is at most as large
//! on both axes and smaller on one: the variants nothing beats on accuracy
//! and speed together. Equal points are all on the front (neither beats the
//! other). Variants without a latency, or without an ATE, are listed apart.

use serde::{Deserialize, Serialize};

use super::{Cell, MetricId, RunRow, Summary, Table};

/// One cost column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CostId {
    CpuS,
    PeakMemoryBytes,
    LatencyMedianS,
    LatencyP95S,
    RealTimeFactor,
}

impl CostId {
    /// Every cost column, in table order.
    pub const ALL: [CostId; 5] = [
        CostId::CpuS,
        CostId::PeakMemoryBytes,
        CostId::LatencyMedianS,
        CostId::LatencyP95S,
        CostId::RealTimeFactor,
    ];

    /// The key in JSON, CSV and HTML attributes (SI units: seconds, bytes).
    pub fn key(self) -> &'static str {
        match self {
            CostId::CpuS => "cpu_s",
            CostId::PeakMemoryBytes => "peak_memory_bytes",
            CostId::LatencyMedianS => "latency_median_s",
            CostId::LatencyP95S => "latency_p95_s",
            CostId::RealTimeFactor => "real_time_factor",
        }
    }

    /// Column header for people (the units the text is in).
    pub fn header(self) -> &'static str {
        match self {
            CostId::CpuS => "CPU [s]",
            CostId::PeakMemoryBytes => "peak [MB]",
            CostId::LatencyMedianS => "latency median [ms]",
            CostId::LatencyP95S => "latency p95 [ms]",
            CostId::RealTimeFactor => "RTF",
        }
    }

    /// The run's own value (None: not measured). Only finite, non-negative
    /// values count.
    pub fn value(self, r: &RunRow) -> Option<f64> {
        let res = r.resources.as_ref();
        let v = match self {
            CostId::CpuS => res.and_then(|x| x.cpu_s),
            CostId::PeakMemoryBytes => res
                .and_then(|x| x.peak_memory_bytes)
                .or(r.peak_memory_bytes)
                .map(|b| b as f64),
            CostId::LatencyMedianS => res.and_then(|x| x.latency.as_ref()).map(|l| l.median_s),
            CostId::LatencyP95S => res.and_then(|x| x.latency.as_ref()).map(|l| l.p95_s),
            CostId::RealTimeFactor => res.and_then(|x| x.real_time_factor),
        };
        v.filter(|x| x.is_finite() && *x >= 0.0)
    }

    /// A value for people: CPU seconds, megabytes (10⁶ bytes), milliseconds,
    /// or the factor with `×`; three significant digits.
    pub fn display(self, v: f64) -> String {
        match self {
            CostId::CpuS => sig3(v),
            CostId::PeakMemoryBytes => sig3(v / 1e6),
            CostId::LatencyMedianS | CostId::LatencyP95S => sig3(v * 1e3),
            CostId::RealTimeFactor => format!("{}×", sig3(v)),
        }
    }
}

/// Three significant digits for values from 0.001 up (more digits above 1000
/// are kept: they are not rounded away).
pub fn sig3(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let decimals = (2 - v.abs().log10().floor() as i32).clamp(0, 3) as usize;
    format!("{v:.decimals$}")
}

/// Whether the run's execution ran to its end (its cost is the whole run's).
pub fn completed(r: &RunRow) -> bool {
    let s = r.execution_state.as_deref().unwrap_or(r.state.as_str());
    matches!(
        s,
        "succeeded" | "succeeded_forced_stop" | "analysed" | "analysis_failed"
    ) || matches!(r.state.as_str(), "analysed" | "analysis_failed")
}

/// Whether the run's runner paced the frames (None: it did not say, or no
/// resources were recorded).
pub fn paced(r: &RunRow) -> Option<bool> {
    r.resources.as_ref().and_then(|x| x.paced)
}

/// The cost summaries of a cell's runs (over the completed ones) and how many
/// of the trials with a real-time factor were paced.
pub fn summarise(runs: &[&RunRow]) -> (std::collections::BTreeMap<String, Summary>, usize) {
    let done: Vec<&&RunRow> = runs.iter().filter(|r| completed(r)).collect();
    let mut out = std::collections::BTreeMap::new();
    for id in CostId::ALL {
        let vals: Vec<f64> = done.iter().filter_map(|r| id.value(r)).collect();
        if let Some(s) = Summary::of(&vals) {
            out.insert(id.key().to_string(), s);
        }
    }
    let paced_n = done
        .iter()
        .filter(|r| CostId::RealTimeFactor.value(r).is_some() && paced(r) == Some(true))
        .count();
    (out, paced_n)
}

/// `median [min–max]` of a summary, the value alone for one trial, `—` for none.
fn summary_text(id: CostId, s: Option<&Summary>) -> String {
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

/// The text of a cost column of a cell; the real-time factor says "(paced)"
/// when its trials were paced ("(paced 2/3)" when some were).
pub fn cell_text(cell: &Cell, id: CostId) -> String {
    let s = cell.cost.get(id.key());
    let base = summary_text(id, s);
    match s {
        Some(s) if id == CostId::RealTimeFactor && cell.paced > 0 => {
            if cell.paced >= s.n {
                format!("{base} (paced)")
            } else {
                format!("{base} (paced {}/{})", cell.paced, s.n)
            }
        }
        _ => base,
    }
}

/// A run's own cost value for people (`—` when not measured).
pub fn run_text(r: &RunRow, id: CostId) -> String {
    match id.value(r) {
        None => "—".into(),
        Some(v) if id == CostId::RealTimeFactor && paced(r) == Some(true) => {
            format!("{} (paced)", id.display(v))
        }
        Some(v) => id.display(v),
    }
}

/// Which of `points` (x, y) are on the Pareto front for minimising both: not
/// dominated by any other point (at most as large on both, smaller on one).
/// Points with a non-finite coordinate are never on it, nor do they dominate.
pub fn front(points: &[(f64, f64)]) -> Vec<bool> {
    let ok = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    points
        .iter()
        .map(|p| {
            ok(p)
                && !points
                    .iter()
                    .any(|q| ok(q) && q.0 <= p.0 && q.1 <= p.1 && (q.0 < p.0 || q.1 < p.1))
        })
        .collect()
}

/// One variant of a dataset on the accuracy–latency plane.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParetoPoint {
    pub algorithm: String,
    /// Median ATE rmse over the trials, metres.
    pub ate_rmse: f64,
    /// Median over the trials of the median frame latency, seconds.
    pub latency_median_s: f64,
    pub on_front: bool,
}

/// The accuracy–latency comparison of one dataset (report.json `pareto`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Pareto {
    pub dataset: String,
    /// The variants with both medians, by latency.
    pub points: Vec<ParetoPoint>,
    /// Variants with an ATE but no latency measured.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub no_latency: Vec<String>,
    /// Variants with a latency but no ATE (no analysed trial).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub no_ate: Vec<String>,
}

impl Pareto {
    /// The variants on the front, by latency.
    pub fn front_names(&self) -> Vec<&str> {
        self.points
            .iter()
            .filter(|p| p.on_front)
            .map(|p| p.algorithm.as_str())
            .collect()
    }

    /// Sentences for people under the chart: the front, and what is not drawn.
    pub fn notes(&self) -> Vec<String> {
        let mut n = Vec::new();
        if !self.points.is_empty() {
            n.push(format!(
                "Pareto front (filled, step line; no other variant is both more accurate and faster): {}",
                self.front_names().join(", ")
            ));
        }
        if !self.no_latency.is_empty() {
            n.push(format!(
                "no latency measured: {}",
                self.no_latency.join(", ")
            ));
        }
        if !self.no_ate.is_empty() {
            n.push(format!("no ATE (not analysed): {}", self.no_ate.join(", ")));
        }
        n
    }
}

/// The Pareto comparison of a dataset from its dataset-wide table (None when
/// it has no cell).
pub fn pareto(table: &Table) -> Option<Pareto> {
    if table.sequence.is_some() || table.cells.is_empty() {
        return None;
    }
    let mut points = Vec::new();
    let (mut no_latency, mut no_ate) = (Vec::new(), Vec::new());
    for c in &table.cells {
        let ate = c.get(MetricId::AteRmse).map(|s| s.median);
        let lat = c.cost.get(CostId::LatencyMedianS.key()).map(|s| s.median);
        match (ate, lat) {
            (Some(a), Some(l)) => points.push(ParetoPoint {
                algorithm: c.algorithm.clone(),
                ate_rmse: a,
                latency_median_s: l,
                on_front: false,
            }),
            (Some(_), None) => no_latency.push(c.algorithm.clone()),
            (None, Some(_)) => no_ate.push(c.algorithm.clone()),
            (None, None) => {}
        }
    }
    if points.is_empty() && no_latency.is_empty() && no_ate.is_empty() {
        return None;
    }
    let on = front(
        &points
            .iter()
            .map(|p| (p.latency_median_s, p.ate_rmse))
            .collect::<Vec<_>>(),
    );
    for (p, f) in points.iter_mut().zip(on) {
        p.on_front = f;
    }
    points.sort_by(|a, b| {
        a.latency_median_s
            .total_cmp(&b.latency_median_s)
            .then(a.ate_rmse.total_cmp(&b.ate_rmse))
            .then(a.algorithm.cmp(&b.algorithm))
    });
    Some(Pareto {
        dataset: table.dataset.clone(),
        points,
        no_latency,
        no_ate,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::store::resources::{Latency, Resources};

    #[test]
    fn the_front_keeps_exactly_the_non_dominated_points() {
        // a beats c on both; b is faster than a but less accurate; d equals a.
        let pts = [(10.0, 0.02), (5.0, 0.05), (20.0, 0.03), (10.0, 0.02)];
        assert_eq!(front(&pts), vec![true, true, false, true], "ties stay");
        // Same latency, worse accuracy: dominated; same accuracy, slower: too.
        assert_eq!(
            front(&[(10.0, 0.02), (10.0, 0.03), (11.0, 0.02)]),
            vec![true, false, false]
        );
        assert_eq!(front(&[(3.0, 7.0)]), vec![true], "a single point");
        assert_eq!(front(&[]), Vec::<bool>::new());
        // A strict trade-off: every point on the front.
        let line: Vec<(f64, f64)> = (1..=6).map(|i| (i as f64, 1.0 / i as f64)).collect();
        assert!(front(&line).iter().all(|&f| f));
        // A chain: only the best.
        let chain: Vec<(f64, f64)> = (1..=6).map(|i| (i as f64, i as f64)).collect();
        assert_eq!(front(&chain).iter().filter(|&&f| f).count(), 1);
        assert!(front(&chain)[0]);
        // NaN neither joins nor dominates.
        assert_eq!(front(&[(f64::NAN, 0.0), (1.0, 1.0)]), vec![false, true]);
    }

    fn row(state: &str, res: Option<Resources>) -> RunRow {
        let mut r: RunRow = serde_json::from_value(serde_json::json!({
            "dataset": "d", "sequence": "s", "algorithm": "a", "trial": 0,
            "run_key": "k", "state": state, "dir": "d/s/a/k", "metrics": null,
        }))
        .expect("row");
        r.resources = res;
        r
    }

    fn res(cpu: f64, mem: u64, lat: f64, rtf: f64, paced: Option<bool>) -> Resources {
        Resources {
            wall_s: 10.0,
            cpu_s: Some(cpu),
            peak_memory_bytes: Some(mem),
            latency: Some(Latency {
                frames: 100,
                median_s: lat,
                p95_s: 2.0 * lat,
                max_s: 3.0 * lat,
                file: "extra/frame_times.txt".into(),
            }),
            real_time_factor: Some(rtf),
            paced,
            ..Default::default()
        }
    }

    #[test]
    fn costs_are_median_min_max_over_the_completed_trials() {
        let rows = [
            row(
                "analysed",
                Some(res(4.0, 300_000_000, 0.030, 1.0, Some(true))),
            ),
            row(
                "analysed",
                Some(res(2.0, 100_000_000, 0.020, 1.0, Some(true))),
            ),
            row(
                "analysis_failed",
                Some(res(3.0, 200_000_000, 0.025, 0.9, Some(false))),
            ),
            row(
                "analysed",
                Some(res(5.0, 400_000_000, 0.040, 1.1, Some(true))),
            ),
            // Cut short: its cost is not the run's.
            row("crashed", Some(res(0.1, 1_000, 0.001, 50.0, None))),
            // Measured nothing: does not count as zero.
            row("analysed", None),
        ];
        let refs: Vec<&RunRow> = rows.iter().collect();
        let (cost, paced_n) = summarise(&refs);
        let s = |k: &str| cost.get(k).map(|s| (s.n, s.median, s.min, s.max));
        assert_eq!(s("cpu_s"), Some((4, 3.5, 2.0, 5.0)));
        assert_eq!(
            s("peak_memory_bytes"),
            Some((4, 250_000_000.0, 100_000_000.0, 400_000_000.0))
        );
        assert_eq!(s("latency_median_s"), Some((4, 0.0275, 0.020, 0.040)));
        assert_eq!(s("latency_p95_s"), Some((4, 0.055, 0.040, 0.080)));
        assert_eq!(s("real_time_factor"), Some((4, 1.0, 0.9, 1.1)));
        assert_eq!(paced_n, 3);
        // The text: median [min–max] in the display units; RTF marked.
        let mut cell = crate::report::Cell {
            algorithm: "a".into(),
            rank: None,
            runs: 6,
            analysed: 4,
            states: Default::default(),
            metrics: Default::default(),
            m6_never: 0,
            run_keys: vec![],
            cost,
            paced: paced_n,
        };
        assert_eq!(cell_text(&cell, CostId::CpuS), "3.50 [2.00–5.00]");
        assert_eq!(cell_text(&cell, CostId::PeakMemoryBytes), "250 [100–400]");
        assert_eq!(cell_text(&cell, CostId::LatencyMedianS), "27.5 [20.0–40.0]");
        assert_eq!(
            cell_text(&cell, CostId::RealTimeFactor),
            "1.00× [0.900×–1.10×] (paced 3/4)"
        );
        cell.paced = 4;
        assert!(cell_text(&cell, CostId::RealTimeFactor).ends_with("(paced)"));
        cell.cost.clear();
        for id in CostId::ALL {
            assert_eq!(cell_text(&cell, id), "—", "not measured is not 0");
        }
        // A run's own values; the record's peak memory when resources are absent.
        let mut old = row("analysed", None);
        old.peak_memory_bytes = Some(5_000_000);
        assert_eq!(run_text(&old, CostId::PeakMemoryBytes), "5.00");
        assert_eq!(run_text(&old, CostId::CpuS), "—");
        assert_eq!(run_text(&rows[0], CostId::RealTimeFactor), "1.00× (paced)");
        assert_eq!(run_text(&rows[2], CostId::RealTimeFactor), "0.900×");
    }
}

//! What the runs cost, in the report: per cell the CPU time, peak memory,
//! frame latency (median and 95th percentile) and real-time factor, as median
//! [min–max] over trials (per dataset the Pareto front of ATE rmse against the
//! median frame latency is [`super::pareto`]).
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

use serde::{Deserialize, Serialize};

use super::collect::RunRow;
use super::metric::Summary;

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::format::text::cost_cell_text as cell_text;
    use crate::store::resources::{Latency, Resources};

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
        let mut cell = crate::report::table::Cell {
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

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

//! The columns of the human tables: which of them a table shows, in which
//! order, and how `--columns` names them.

use super::cost::CostId;
use super::metric::MetricId;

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

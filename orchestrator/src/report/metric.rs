//! The accuracy metrics a report shows ([`MetricId`]: a scalar of a run's
//! `metrics.json`) and what a cell makes of a metric over its trials
//! ([`Summary`]: median and range).

use serde::{Deserialize, Serialize};

use crate::store::Metrics;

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
}

//! Summary statistics of an error series.
//!
//! [`Statistics`] holds what evo's `PE.get_all_statistics()` reports, with the
//! same definitions (numpy semantics):
//!
//! ```text
//! n       number of errors
//! sse     Σ e_i²
//! rmse    sqrt(sse / n)
//! mean    Σ e_i / n
//! median  middle value of the sorted series; mean of the two middle values when n is even
//! std     population standard deviation sqrt(Σ (e_i − mean)² / n)   (numpy.std, ddof = 0)
//! min/max smallest / largest error
//! ```
//!
//! The JSON field names (`n rmse mean median std min max sse`) are the contract
//! used by `evalctl ape --json`, `rpe --json` and `analysis/metrics.json`.

use serde::{Deserialize, Serialize};

use crate::par;

/// Summary statistics of one error series (see the module docs for definitions).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Statistics {
    pub n: usize,
    pub rmse: f64,
    pub mean: f64,
    pub median: f64,
    pub std: f64,
    pub min: f64,
    pub max: f64,
    pub sse: f64,
}

impl Statistics {
    /// The seven statistics by evo's names, in evo's order (rmse, mean, median, std,
    /// min, max, sse): what the CLI prints and the Python results hold.
    pub fn named(&self) -> [(&'static str, f64); 7] {
        [
            ("rmse", self.rmse),
            ("mean", self.mean),
            ("median", self.median),
            ("std", self.std),
            ("min", self.min),
            ("max", self.max),
            ("sse", self.sse),
        ]
    }

    /// Statistics of `errors`; `None` for an empty series (no statistic is defined).
    ///
    /// Runs in O(n): the median uses selection, not a full sort.
    pub fn from_errors(errors: &[f64]) -> Option<Statistics> {
        let n = errors.len();
        if n == 0 {
            return None;
        }
        let nf = n as f64;
        // The median (a copy and a selection) beside the sums, which stay one
        // sequential loop each (their order decides the rounding).
        let (median, (mean, sse, min, max, var)) = par::join(
            n >= par::PAR_MIN,
            || median(errors),
            || {
                let mut sum = 0.0;
                let mut sse = 0.0;
                let mut min = f64::INFINITY;
                let mut max = f64::NEG_INFINITY;
                for &e in errors {
                    sum += e;
                    sse += e * e;
                    min = min.min(e);
                    max = max.max(e);
                }
                let mean = sum / nf;
                // Two-pass variance, as numpy: stable for small spreads around a large mean.
                let var = errors.iter().map(|e| (e - mean) * (e - mean)).sum::<f64>() / nf;
                (mean, sse, min, max, var)
            },
        );
        Some(Statistics {
            n,
            rmse: (sse / nf).sqrt(),
            mean,
            median,
            std: var.sqrt(),
            min,
            max,
            sse,
        })
    }
}

/// Median with numpy semantics (mean of the two middle values for even n).
/// Returns NaN for an empty slice.
pub fn median(values: &[f64]) -> f64 {
    let n = values.len();
    if n == 0 {
        return f64::NAN;
    }
    let mut v = Vec::with_capacity(n);
    crate::mem::advise_huge_pages(&v);
    v.extend_from_slice(values);
    let mid = n / 2;
    let (lower, m, _) = v.select_nth_unstable_by(mid, f64::total_cmp);
    let upper = *m;
    if n % 2 == 1 {
        upper
    } else {
        // The largest of the lower half is the other middle value.
        let lower_max = lower.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lower_max + upper) / 2.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_match_numpy() {
        // numpy: e = [3, 1, 4, 1, 5, 9]; mean 3.8333333, median 3.5, std 2.7335365
        let s = Statistics::from_errors(&[3.0, 1.0, 4.0, 1.0, 5.0, 9.0]).expect("non-empty");
        assert_eq!(s.n, 6);
        assert!((s.mean - 23.0 / 6.0).abs() < 1e-12);
        assert!((s.median - 3.5).abs() < 1e-12);
        assert!((s.std - 2.733_536_577_809_454).abs() < 1e-12);
        assert!((s.sse - 133.0).abs() < 1e-12);
        assert!((s.rmse - (133.0f64 / 6.0).sqrt()).abs() < 1e-12);
        assert_eq!((s.min, s.max), (1.0, 9.0));
    }

    #[test]
    fn odd_median_and_empty() {
        assert_eq!(median(&[5.0, 1.0, 3.0]), 3.0);
        assert!(Statistics::from_errors(&[]).is_none());
    }
}

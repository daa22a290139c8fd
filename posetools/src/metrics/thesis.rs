//! The thesis's scoring metrics M1–M6 and M3* (DESIGN.md, "The thesis metrics").
//!
//! Inputs: the ground truth's `m` samples, and the `n` estimate poses that were
//! associated with a ground-truth pose, each with `d_i`, its position error after
//! registration (metres), and its timestamp. Thresholds `u1 < u2` (defaults
//! 1 cm and 10 cm).
//!
//! ```text
//! M1  tracked time                 n / m
//! M2  tracked with quality u       (1/n) Σ [d_i ≤ u]              for u = u1 and u = u2
//! M3  quality score in [0, 5]      (1/m) Σ f(d_i)
//!     f(x) = 5 − sqrt(x/u1)                    x ≤ u1       (5 … 4)
//!            4 · (1 − ((x − u1)/(u2 − u1))²)   u1 < x ≤ u2  (4 … 0; 3 halfway)
//!            0                                 x > u2
//! M3* quality while tracking       (1/n) Σ f(d_i) = M3 / M1
//! M4  mean position error          (1/n) Σ d_i
//! M5  initialisation time          t(first associated estimate) − t(first ground truth)
//! M6  time to convergence          t(first associated estimate with d_i ≤ u1)
//!                                  − t(first ground truth); none when never reached
//! ```
//!
//! Choices where DESIGN.md leaves room (documented, tested):
//! - `n` counts the estimate poses that **got a ground-truth match** (the
//!   association's pairs: estimate poses inside the ground truth's time span
//!   and within the tolerance). Poses before the ground truth starts or after it
//!   ends carry no error and do not count; so M1 ≤ 1 when each ground-truth
//!   sample is matched at most once (one-to-one or interpolated sync at the
//!   ground-truth rate). `m` is the caller's choice of reference count; the
//!   natural one is the ground truth's sample count, which is the number of
//!   frames the algorithm could have tracked when the ground truth is sampled
//!   at the frame rate (KITTI, ICL-NUIM, TUM via one-to-one association). For
//!   a ground truth sampled faster than the camera (TUM's 100 Hz mocap vs
//!   30 Hz frames), pass the number of frames inside the ground truth's span.
//! - M5 and M6 use the first **associated** estimate pose: an estimate that
//!   starts before the ground truth (EuRoC's ground truth starts late) is then
//!   initialised at the ground truth's start, not at a negative time.
//! - With `n = 0` (nothing tracked): M1 = M3 = 0, M2 = M3* = 0, M4, M5, M6 none.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Default `u1`: 1 cm.
pub const DEFAULT_U1: f64 = 0.01;
/// Default `u2`: 10 cm.
pub const DEFAULT_U2: f64 = 0.10;

/// The two quality thresholds (metres).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Thresholds {
    pub u1: f64,
    pub u2: f64,
}

impl Default for Thresholds {
    fn default() -> Self {
        Thresholds {
            u1: DEFAULT_U1,
            u2: DEFAULT_U2,
        }
    }
}

/// Why the metrics cannot be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ThesisError {
    #[error("thresholds must satisfy 0 < u1 < u2 (got u1 = {u1} m, u2 = {u2} m)")]
    BadThresholds { u1: f64, u2: f64 },
    #[error("the ground truth has no sample (m = 0): M1 and M3 are undefined")]
    EmptyGroundTruth,
    #[error("{stamps} timestamps but {errors} errors: pass one stamp per associated pose")]
    LengthMismatch { stamps: usize, errors: usize },
    #[error("position error {value} of pose {index} is not a finite, non-negative number")]
    BadError { index: usize, value: f64 },
}

/// M1–M6 and M3* of one estimate (field names as in `analysis/metrics.json`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ThesisMetrics {
    pub u1: f64,
    pub u2: f64,
    /// `m`.
    pub n_groundtruth: usize,
    /// `n`.
    pub n_matched: usize,
    pub m1: f64,
    pub m2_u1: f64,
    pub m2_u2: f64,
    pub m3: f64,
    pub m3_star: f64,
    pub m4: Option<f64>,
    pub m5: Option<f64>,
    pub m6: Option<f64>,
}

/// The quality function `f` of M3 (see the module docs).
pub fn quality(x: f64, u1: f64, u2: f64) -> f64 {
    if x <= u1 {
        5.0 - (x.max(0.0) / u1).sqrt()
    } else if x <= u2 {
        let r = (x - u1) / (u2 - u1);
        4.0 * (1.0 - r * r)
    } else {
        0.0
    }
}

/// Compute the metrics.
///
/// - `m`: number of ground-truth samples (see the module docs);
/// - `gt_first_stamp`: the ground truth's first timestamp;
/// - `stamps`, `errors`: per associated estimate pose, its timestamp and its
///   registered position error `d_i`, in time order.
pub fn thesis_metrics(
    m: usize,
    gt_first_stamp: f64,
    stamps: &[f64],
    errors: &[f64],
    thresholds: &Thresholds,
) -> Result<ThesisMetrics, ThesisError> {
    let Thresholds { u1, u2 } = *thresholds;
    if !(u1.is_finite() && u2.is_finite() && u1 > 0.0 && u2 > u1) {
        return Err(ThesisError::BadThresholds { u1, u2 });
    }
    if m == 0 {
        return Err(ThesisError::EmptyGroundTruth);
    }
    if stamps.len() != errors.len() {
        return Err(ThesisError::LengthMismatch {
            stamps: stamps.len(),
            errors: errors.len(),
        });
    }
    if let Some((index, &value)) = errors
        .iter()
        .enumerate()
        .find(|(_, d)| !(d.is_finite() && **d >= 0.0))
    {
        return Err(ThesisError::BadError { index, value });
    }
    let n = errors.len();
    let mf = m as f64;
    let nf = n as f64;
    let sum_f: f64 = errors.iter().map(|&d| quality(d, u1, u2)).sum();
    let within = |u: f64| errors.iter().filter(|&&d| d <= u).count() as f64;
    let (m2_u1, m2_u2, m3_star, m4) = if n == 0 {
        (0.0, 0.0, 0.0, None)
    } else {
        (
            within(u1) / nf,
            within(u2) / nf,
            sum_f / nf,
            Some(errors.iter().sum::<f64>() / nf),
        )
    };
    let m5 = stamps.first().map(|t| t - gt_first_stamp);
    let m6 = stamps
        .iter()
        .zip(errors)
        .find(|(_, &d)| d <= u1)
        .map(|(t, _)| t - gt_first_stamp);
    Ok(ThesisMetrics {
        u1,
        u2,
        n_groundtruth: m,
        n_matched: n,
        m1: nf / mf,
        m2_u1,
        m2_u2,
        m3: sum_f / mf,
        m3_star,
        m4,
        m5,
        m6,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: Thresholds = Thresholds { u1: 0.01, u2: 0.1 };

    #[test]
    fn quality_function_landmarks() {
        assert_eq!(quality(0.0, 0.01, 0.1), 5.0);
        // x = u1/4: 5 − sqrt(1/4) = 4.5
        assert!((quality(0.0025, 0.01, 0.1) - 4.5).abs() < 1e-12);
        // f(u1) = 4 from both sides
        assert!((quality(0.01, 0.01, 0.1) - 4.0).abs() < 1e-12);
        assert!((quality(0.01 + 1e-12, 0.01, 0.1) - 4.0).abs() < 1e-9);
        // halfway between u1 and u2: 4·(1 − 1/4) = 3
        assert!((quality(0.055, 0.01, 0.1) - 3.0).abs() < 1e-12);
        assert!(quality(0.1, 0.01, 0.1).abs() < 1e-12);
        assert_eq!(quality(0.2, 0.01, 0.1), 0.0);
    }

    #[test]
    fn hand_computed_metrics() {
        // m = 10 ground-truth samples from t = 100 s; 5 estimate poses tracked
        // from t = 101 s with errors 0.05, 0.02, 0.01, 0.0025, 0.2 m.
        let stamps = [101.0, 101.5, 102.0, 102.5, 103.0];
        let d = [0.055, 0.02, 0.01, 0.0025, 0.2];
        let r = thesis_metrics(10, 100.0, &stamps, &d, &T).expect("metrics");
        // f: 3, 4·(1 − (1/9)²) = 3.950617…, 4, 4.5, 0  → Σ = 15.450617…
        let f2 = 4.0 * (1.0 - (0.01f64 / 0.09).powi(2));
        let sum = 3.0 + f2 + 4.0 + 4.5 + 0.0;
        assert_eq!(r.n_groundtruth, 10);
        assert_eq!(r.n_matched, 5);
        assert!((r.m1 - 0.5).abs() < 1e-15);
        assert!((r.m2_u1 - 2.0 / 5.0).abs() < 1e-15); // 0.01 and 0.0025
        assert!((r.m2_u2 - 4.0 / 5.0).abs() < 1e-15); // all but 0.2
        assert!((r.m3 - sum / 10.0).abs() < 1e-12);
        assert!((r.m3_star - sum / 5.0).abs() < 1e-12);
        assert!((r.m3_star - r.m3 / r.m1).abs() < 1e-12);
        let mean = (0.055 + 0.02 + 0.01 + 0.0025 + 0.2) / 5.0;
        assert!((r.m4.expect("m4") - mean).abs() < 1e-15);
        assert_eq!(r.m5, Some(1.0));
        // First d ≤ u1 is the third pose (exactly u1), at 102 s.
        assert_eq!(r.m6, Some(2.0));
    }

    #[test]
    fn never_converged_gives_no_m6() {
        let r = thesis_metrics(4, 0.0, &[0.5, 1.0], &[0.02, 0.03], &T).expect("metrics");
        assert_eq!(r.m6, None);
        assert_eq!(r.m5, Some(0.5));
        assert_eq!(r.m2_u1, 0.0);
        assert_eq!(r.m2_u2, 1.0);
    }

    #[test]
    fn nothing_tracked() {
        let r = thesis_metrics(4, 0.0, &[], &[], &T).expect("metrics");
        assert_eq!((r.m1, r.m3, r.m3_star), (0.0, 0.0, 0.0));
        assert_eq!((r.m4, r.m5, r.m6), (None, None, None));
    }

    #[test]
    fn configurable_thresholds_and_bad_input() {
        let t = Thresholds { u1: 0.1, u2: 1.0 };
        let r = thesis_metrics(1, 0.0, &[0.0], &[0.55], &t).expect("metrics");
        assert!((r.m3 - 3.0).abs() < 1e-12);
        assert!(matches!(
            thesis_metrics(1, 0.0, &[0.0], &[0.1], &Thresholds { u1: 0.1, u2: 0.1 }),
            Err(ThesisError::BadThresholds { .. })
        ));
        assert_eq!(
            thesis_metrics(0, 0.0, &[], &[], &T),
            Err(ThesisError::EmptyGroundTruth)
        );
        assert!(matches!(
            thesis_metrics(3, 0.0, &[0.0], &[f64::NAN], &T),
            Err(ThesisError::BadError { index: 0, .. })
        ));
        assert!(matches!(
            thesis_metrics(3, 0.0, &[0.0, 1.0], &[0.1], &T),
            Err(ThesisError::LengthMismatch { .. })
        ));
    }
}

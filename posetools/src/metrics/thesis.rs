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

use crate::register::presets::RegistrationMethod;
use crate::register::umeyama::RegistrationError;
use crate::register::Sim3;
use crate::stats::Statistics;
use crate::sync::{associate, Association, SyncError, SyncOptions};
use crate::track::Track;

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

/// Matched pairs with the estimate registered onto the ground truth.
#[derive(Debug, Clone, PartialEq)]
pub struct Registered {
    /// The association; `association.estimate` is already transformed.
    pub association: Association,
    /// The transform applied to the estimate.
    pub transform: Sim3,
    /// How many matched pairs the transform was estimated from (robust
    /// methods drop outliers; all pairs otherwise).
    pub inliers: usize,
}

/// Why an estimate could not be scored.
#[derive(Debug, Error)]
pub enum ScoreError {
    #[error(transparent)]
    Sync(#[from] SyncError),
    #[error("registration failed: {0}")]
    Registration(#[from] RegistrationError),
    #[error(transparent)]
    Metrics(#[from] ThesisError),
}

/// Associate `est` with `gt` in time, estimate the registration on the matched
/// positions, and apply it to the matched estimate poses.
pub fn register_associated(
    gt: &Track,
    est: &Track,
    sync: &SyncOptions,
    method: &RegistrationMethod,
) -> Result<Registered, ScoreError> {
    let mut association = associate(gt, est, sync)?;
    let reg = method.estimate(
        &association.estimate.positions,
        &association.reference.positions,
    )?;
    association.estimate.transform(&reg.transform);
    Ok(Registered {
        association,
        transform: reg.transform,
        inliers: reg.inliers.len(),
    })
}

/// Options of [`score_tracks`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScoreOptions {
    pub sync: SyncOptions,
    pub registration: RegistrationMethod,
    pub thresholds: Thresholds,
    /// `m`, the number of samples the estimate could have tracked; `None`: the
    /// ground truth's sample count. Pass [`frames_in_span`] of the sequence's
    /// frame stamps when the ground truth is sampled faster than the camera.
    pub reference_count: Option<usize>,
}

/// The number of frames (camera stamps) inside the ground truth's time span,
/// widened by `tolerance` on both ends and capped at the ground truth's sample
/// count: the natural `m` of M1/M3 for a ground truth sampled faster than the
/// camera (TUM's 100 Hz motion capture against 30 Hz frames). Falls back to the
/// ground truth's count when no frame falls inside (stamps in another clock).
pub fn frames_in_span(frame_stamps: &[f64], gt: &Track, tolerance: f64) -> usize {
    let (Some(&t0), Some(&t1)) = (gt.stamps.first(), gt.stamps.last()) else {
        return 0;
    };
    let n = frame_stamps
        .iter()
        .filter(|&&t| t >= t0 - tolerance && t <= t1 + tolerance)
        .count();
    if n == 0 {
        gt.len()
    } else {
        n.min(gt.len())
    }
}

/// The thesis metrics of an estimate, with the ATE and the registration used.
#[derive(Debug, Clone, PartialEq)]
pub struct Score {
    pub metrics: ThesisMetrics,
    /// Poses in the estimate file (matched or not).
    pub n_estimate: usize,
    /// Statistics of the `d_i` (the translational APE); `None` when n = 0.
    pub ate: Option<Statistics>,
    pub transform: Sim3,
    /// Pairs the registration was estimated from.
    pub registration_inliers: usize,
    /// Per matched pose, in time order: estimate stamp (+ offset) and `d_i`.
    pub stamps: Vec<f64>,
    pub errors: Vec<f64>,
}

/// Score an estimate against a ground truth: associate (with `opts.sync`),
/// register (with `opts.registration`), then compute M1–M6 with `m` =
/// `opts.reference_count` (default: the ground truth's sample count) and the
/// ATE of the `d_i`.
///
/// An empty estimate (an algorithm that never initialised) scores n = 0:
/// M1 = M3 = 0 and no ATE, rather than an error. Stamps are the estimate's
/// plus the sync offset, i.e. in the ground truth's clock.
pub fn score_tracks(gt: &Track, est: &Track, opts: &ScoreOptions) -> Result<Score, ScoreError> {
    if gt.is_empty() {
        return Err(ThesisError::EmptyGroundTruth.into());
    }
    if est.is_empty() {
        let m = opts.reference_count.unwrap_or(gt.len());
        let metrics = thesis_metrics(m, gt.stamps[0], &[], &[], &opts.thresholds)?;
        return Ok(Score {
            metrics,
            n_estimate: 0,
            ate: None,
            transform: Sim3::identity(),
            registration_inliers: 0,
            stamps: Vec::new(),
            errors: Vec::new(),
        });
    }
    let reg = register_associated(gt, est, &opts.sync, &opts.registration)?;
    let a = &reg.association;
    let offset = a.options.offset;
    let mut pairs: Vec<(f64, f64)> = (0..a.len())
        .map(|k| {
            (
                a.estimate.stamps[k] + offset,
                (a.reference.positions[k] - a.estimate.positions[k]).norm(),
            )
        })
        .collect();
    // Association order is chronological already; sort anyway (stable), M5/M6
    // depend on it.
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let (stamps, errors): (Vec<f64>, Vec<f64>) = pairs.into_iter().unzip();
    let m = opts.reference_count.unwrap_or(gt.len());
    let metrics = thesis_metrics(m, gt.stamps[0], &stamps, &errors, &opts.thresholds)?;
    Ok(Score {
        metrics,
        n_estimate: est.len(),
        ate: Statistics::from_errors(&errors),
        transform: reg.transform,
        registration_inliers: reg.inliers,
        stamps,
        errors,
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

    #[test]
    fn score_tracks_end_to_end() {
        use crate::register::scale::Fit;
        use nalgebra::{UnitQuaternion, Vector3};
        // Ground truth: 20 poses at 10 Hz on a helix from t = 5 s. The estimate
        // tracks poses 4..20 in a scaled, rotated frame; pose 4 is 5 cm off,
        // the rest exact after registration except for that pull.
        let mut gt = Track::new();
        for k in 0..20 {
            let f = k as f64 * 0.3;
            gt.push(
                5.0 + 0.1 * k as f64,
                Vector3::new(f.cos(), f.sin(), 0.1 * f),
                UnitQuaternion::identity(),
            );
        }
        let tf = Sim3::new(
            UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
            Vector3::new(1.0, 2.0, 3.0),
            2.0,
        );
        let mut est = gt.crop(Some(5.35), None).transformed(&tf.inverse());
        assert_eq!(est.len(), 16);
        let opts = ScoreOptions {
            sync: SyncOptions::default(),
            registration: RegistrationMethod::LeastSquares(Fit::SIM3),
            thresholds: Thresholds::default(),
            reference_count: None,
        };
        let s = score_tracks(&gt, &est, &opts).expect("score");
        assert_eq!(s.metrics.n_groundtruth, 20);
        assert_eq!(s.metrics.n_matched, 16);
        assert!((s.metrics.m1 - 0.8).abs() < 1e-12);
        assert!((s.metrics.m3 - 4.0).abs() < 1e-6, "{:?}", s.metrics); // f(0)=5 ·16/20
        assert!((s.metrics.m5.expect("m5") - 0.4).abs() < 1e-9);
        assert!((s.metrics.m6.expect("m6") - 0.4).abs() < 1e-9);
        assert!(s.ate.expect("ate").rmse < 1e-9);
        // Perturb the first tracked pose by 30 cm (in estimate units, ×2 in GT):
        // the registration no longer converges at once; M6 moves later.
        est.positions[0].x += 0.3;
        let robust = ScoreOptions {
            registration: RegistrationMethod::Robust {
                preset: crate::register::presets::Preset::GRansac5cm,
                fit: Fit::SIM3,
                seed: 1,
            },
            ..opts
        };
        let s = score_tracks(&gt, &est, &robust).expect("score");
        assert_eq!(s.registration_inliers, 15);
        assert!((s.errors[0] - 0.6).abs() < 1e-9, "{}", s.errors[0]);
        assert!((s.metrics.m6.expect("m6") - 0.5).abs() < 1e-9);
        assert!((s.metrics.m5.expect("m5") - 0.4).abs() < 1e-9);
        // m from the frames: of frames at 10 Hz from 4.8 s to 7.2 s, the 20
        // inside the ground truth's span 5.0…6.9 s (± 10 ms) count; frames in
        // another clock fall back to the ground-truth count.
        let frames: Vec<f64> = (0..25).map(|k| 4.8 + 0.1 * k as f64).collect();
        assert_eq!(frames_in_span(&frames, &gt, 0.01), 20);
        assert_eq!(frames_in_span(&[0.0, 1.0], &gt, 0.01), 20); // no overlap: fallback
        let sparse: Vec<f64> = (0..5).map(|k| 5.0 + 0.4 * k as f64).collect();
        assert_eq!(frames_in_span(&sparse, &gt, 0.01), 5);
        let with_m = ScoreOptions {
            reference_count: Some(32),
            ..robust
        };
        let s = score_tracks(&gt, &est, &with_m).expect("score");
        assert!((s.metrics.m1 - 0.5).abs() < 1e-12);
        // An empty estimate: nothing tracked, no error.
        let s = score_tracks(&gt, &Track::new(), &opts).expect("score");
        assert_eq!((s.metrics.m1, s.metrics.m6), (0.0, None));
    }
}

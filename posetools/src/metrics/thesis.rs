//! The thesis's scoring metrics M1–M6 and M3* (docs/design.md, "The thesis metrics M1–M6").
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
//! Choices where the thesis's definitions leave room (documented, tested):
//! - `m` counts the **samples the algorithm could have tracked** ([`Reference`]):
//!   the camera frames (rgb.txt stamps) inside the ground truth's time span
//!   (± the association tolerance), or the ground-truth samples when no frame
//!   list is given, no frame falls inside (stamps in another clock), or the
//!   ground truth is sampled more sparsely than the camera.
//! - `n` counts **those samples that have an estimate** ([`tracked_samples`]):
//!   each reference sample is paired with at most one estimate pose and each
//!   estimate pose with at most one sample (TUM `associate.py`, greedy by |Δt|,
//!   |Δt| < tolerance), among the estimate poses that got a ground-truth match
//!   (they carry `d_i`). So `n ≤ m`, M1 ∈ [0, 1] and M3 ∈ [0, 5] whatever the
//!   estimate's rate: a VIO reporting at IMU rate or an interpolating tracker
//!   tracks each frame once, not ten times. [`thesis_metrics`] refuses `n > m`.
//!   The `d_i` of M2–M4 and the stamps of M5/M6 are those of the paired poses.
//!   (The ATE of [`score_tracks`] stays over every ground-truth match, as evo's.)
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
use crate::sync::{associate, one_to_one_stamps, Association, SyncError, SyncOptions};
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
    #[error(
        "{n} tracked samples for m = {m}: pass at most one pose per reference sample \
         (see thesis::tracked_samples)"
    )]
    MoreTrackedThanReference { n: usize, m: usize },
}

/// What `m` (and so `n`) counts; see the module docs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ReferenceKind {
    /// The camera frames inside the ground truth's time span.
    Frames,
    /// The ground-truth samples.
    #[default]
    GroundTruth,
}

impl ReferenceKind {
    /// What m and n count, for people (metrics.json, metrics.txt, CLI).
    pub fn describe(self, tolerance: f64) -> String {
        match self {
            ReferenceKind::Frames => format!(
                "m = camera frames (rgb.txt) inside the ground truth's time span (± {tolerance} s); \
                 n = those frames with an estimate pose within {tolerance} s \
                 (each frame and each pose counted at most once)"
            ),
            ReferenceKind::GroundTruth => format!(
                "m = ground-truth samples; n = those samples with an estimate pose within \
                 {tolerance} s (each sample and each pose counted at most once)"
            ),
        }
    }
}

/// The samples an estimate could have tracked: the `m` of M1/M3.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    pub kind: ReferenceKind,
    /// Their stamps, sorted.
    pub stamps: Vec<f64>,
}

impl Reference {
    /// Every ground-truth sample.
    pub fn groundtruth(gt: &Track) -> Reference {
        Reference {
            kind: ReferenceKind::GroundTruth,
            stamps: gt.stamps.clone(),
        }
    }

    /// The frames (camera stamps) inside the ground truth's time span, widened by
    /// `tolerance` on both ends: the natural reference for a ground truth sampled
    /// faster than the camera (TUM's 100 Hz motion capture against 30 Hz frames).
    /// Falls back to the ground-truth samples when no frame falls inside (stamps
    /// in another clock) or when the ground truth has fewer samples than that.
    pub fn frames(frame_stamps: &[f64], gt: &Track, tolerance: f64) -> Reference {
        let (Some(&t0), Some(&t1)) = (gt.stamps.first(), gt.stamps.last()) else {
            return Reference::groundtruth(gt);
        };
        let mut inside: Vec<f64> = frame_stamps
            .iter()
            .copied()
            .filter(|&t| t >= t0 - tolerance && t <= t1 + tolerance)
            .collect();
        if inside.is_empty() || inside.len() > gt.len() {
            return Reference::groundtruth(gt);
        }
        inside.sort_by(f64::total_cmp);
        Reference {
            kind: ReferenceKind::Frames,
            stamps: inside,
        }
    }

    /// `m`.
    pub fn len(&self) -> usize {
        self.stamps.len()
    }

    /// True when there is no sample (an empty ground truth).
    pub fn is_empty(&self) -> bool {
        self.stamps.is_empty()
    }
}

/// The reference samples that have an estimate, each with the stamp and `d_i`
/// of its estimate pose, in time order: reference samples and estimate poses
/// paired one-to-one (greedy by |Δt|, |Δt| < `tolerance`). `stamps[i]` and
/// `errors[i]` belong to the same estimate pose; estimate stamps must be in
/// the reference's clock (add the sync offset first).
pub fn tracked_samples(
    reference: &[f64],
    stamps: &[f64],
    errors: &[f64],
    tolerance: f64,
) -> (Vec<f64>, Vec<f64>) {
    let mut sorted_ref;
    let reference = if reference.windows(2).all(|w| w[0] <= w[1]) {
        reference
    } else {
        sorted_ref = reference.to_vec();
        sorted_ref.sort_by(f64::total_cmp);
        &sorted_ref[..]
    };
    let k = stamps.len().min(errors.len());
    let mut pairs: Vec<(f64, f64)> = one_to_one_stamps(reference, &stamps[..k], tolerance)
        .into_iter()
        .map(|(_, j)| (stamps[j], errors[j]))
        .collect();
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    pairs.into_iter().unzip()
}

/// M1–M6 and M3* of one estimate (field names as in `analysis/metrics.json`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ThesisMetrics {
    pub u1: f64,
    pub u2: f64,
    /// `m`: the samples the estimate could have tracked (see `reference`).
    pub n_groundtruth: usize,
    /// `n`: those samples that have an estimate pose.
    pub n_matched: usize,
    /// What `m` and `n` count.
    #[serde(default)]
    pub reference: ReferenceKind,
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

/// Compute the metrics from `n ≤ m` tracked samples (the low-level formulas;
/// [`thesis_metrics_on`] pairs the samples first).
///
/// - `m`: number of reference samples (see the module docs);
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
    if n > m {
        return Err(ThesisError::MoreTrackedThanReference { n, m });
    }
    let mf = m as f64;
    let nf = n as f64;
    // `+ 0.0`: the float sum of no term is −0.0 (std's Sum starts there), which
    // reports print as "-0.000"; nothing tracked scores M3 = +0.
    let sum_f: f64 = errors.iter().map(|&d| quality(d, u1, u2)).sum::<f64>() + 0.0;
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
        reference: ReferenceKind::GroundTruth,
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

/// M1–M6 of an estimate against a [`Reference`]: pairs each reference sample
/// with at most one estimate pose ([`tracked_samples`]), then [`thesis_metrics`]
/// with `m` = the reference's samples and `n` = the paired ones.
///
/// `stamps`, `errors`: every estimate pose that got a ground-truth match, its
/// stamp (in the ground truth's clock) and `d_i`.
pub fn thesis_metrics_on(
    reference: &Reference,
    gt_first_stamp: f64,
    stamps: &[f64],
    errors: &[f64],
    tolerance: f64,
    thresholds: &Thresholds,
) -> Result<ThesisMetrics, ThesisError> {
    if stamps.len() != errors.len() {
        return Err(ThesisError::LengthMismatch {
            stamps: stamps.len(),
            errors: errors.len(),
        });
    }
    let (s, d) = tracked_samples(&reference.stamps, stamps, errors, tolerance);
    let mut t = thesis_metrics(reference.len(), gt_first_stamp, &s, &d, thresholds)?;
    t.reference = reference.kind;
    Ok(t)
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
pub struct ScoreOptions<'a> {
    pub sync: SyncOptions,
    pub registration: RegistrationMethod,
    pub thresholds: Thresholds,
    /// The sequence's frame stamps (rgb.txt): `m` counts the frames inside the
    /// ground truth's span ([`Reference::frames`]); `None`: the ground-truth
    /// samples. Pass them when the ground truth is sampled faster than the camera.
    pub frames: Option<&'a [f64]>,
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
    /// Per matched pose (every ground-truth match, the ATE's poses), in time
    /// order: estimate stamp (+ offset) and `d_i`.
    pub stamps: Vec<f64>,
    pub errors: Vec<f64>,
}

/// Score an estimate against a ground truth: associate (with `opts.sync`),
/// register (with `opts.registration`), then compute M1–M6 against the
/// [`Reference`] (the frames of `opts.frames` inside the ground truth's span,
/// else the ground-truth samples; `n` = those with an estimate, one pose each)
/// and the ATE of every matched pose.
///
/// An empty estimate (an algorithm that never initialised) scores n = 0:
/// M1 = M3 = 0 and no ATE, rather than an error. Stamps are the estimate's
/// plus the sync offset, i.e. in the ground truth's clock.
pub fn score_tracks(gt: &Track, est: &Track, opts: &ScoreOptions) -> Result<Score, ScoreError> {
    if gt.is_empty() {
        return Err(ThesisError::EmptyGroundTruth.into());
    }
    let tolerance = opts.sync.max_diff;
    let reference = match opts.frames {
        Some(f) => Reference::frames(f, gt, tolerance),
        None => Reference::groundtruth(gt),
    };
    if est.is_empty() {
        let metrics = thesis_metrics_on(
            &reference,
            gt.stamps[0],
            &[],
            &[],
            tolerance,
            &opts.thresholds,
        )?;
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
    let metrics = thesis_metrics_on(
        &reference,
        gt.stamps[0],
        &stamps,
        &errors,
        tolerance,
        &opts.thresholds,
    )?;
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
            frames: None,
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
        // another clock fall back to the ground-truth samples.
        let frames: Vec<f64> = (0..25).map(|k| 4.8 + 0.1 * k as f64).collect();
        let r = Reference::frames(&frames, &gt, 0.01);
        assert_eq!((r.len(), r.kind), (20, ReferenceKind::Frames));
        let r = Reference::frames(&[0.0, 1.0], &gt, 0.01); // no overlap: fallback
        assert_eq!((r.len(), r.kind), (20, ReferenceKind::GroundTruth));
        let sparse: Vec<f64> = (0..5).map(|k| 5.0 + 0.4 * k as f64).collect();
        assert_eq!(Reference::frames(&sparse, &gt, 0.01).len(), 5);
        // Frames at 2.5 Hz, the estimate at 10 Hz from 5.4 s: of the frames
        // 5.0, 5.4, 5.8, 6.2, 6.6 the last four have an estimate → M1 = 4/5,
        // not 16/5 (every estimate pose counted).
        let with_frames = ScoreOptions {
            frames: Some(&sparse),
            ..robust
        };
        let s = score_tracks(&gt, &est, &with_frames).expect("score");
        assert_eq!((s.metrics.n_groundtruth, s.metrics.n_matched), (5, 4));
        assert_eq!(s.metrics.reference, ReferenceKind::Frames);
        assert!((s.metrics.m1 - 0.8).abs() < 1e-12);
        assert_eq!(s.ate.expect("ate").n, 16, "the ATE keeps every match");
        // An empty estimate: nothing tracked, no error.
        let s = score_tracks(&gt, &Track::new(), &opts).expect("score");
        assert_eq!((s.metrics.m1, s.metrics.m6), (0.0, None));
        // +0, not −0 (the empty float sum): reports print "0.000", not "-0.000".
        for v in [s.metrics.m1, s.metrics.m3, s.metrics.m3_star] {
            assert!(v == 0.0 && v.is_sign_positive(), "{:?}", s.metrics);
        }
    }

    /// Frames at 10 Hz over 10 s, a ground truth at 100 Hz, and an estimate at
    /// `rate` × the frame rate with error 0.02 m everywhere (f = 3.95…).
    fn rate_case(rate: f64) -> ThesisMetrics {
        let frames: Vec<f64> = (0..100).map(|k| 10.0 + 0.1 * k as f64).collect();
        let mut gt = Track::new();
        for k in 0..1000 {
            gt.push(
                10.0 + 0.01 * k as f64,
                nalgebra::Vector3::zeros(),
                nalgebra::UnitQuaternion::identity(),
            );
        }
        let n_est = (100.0 * rate).round() as usize;
        let stamps: Vec<f64> = (0..n_est).map(|k| 10.0 + 0.1 / rate * k as f64).collect();
        let errors = vec![0.02; stamps.len()];
        let r = Reference::frames(&frames, &gt, 0.01);
        thesis_metrics_on(&r, 10.0, &stamps, &errors, 0.01, &T).expect("metrics")
    }

    #[test]
    fn estimates_faster_than_the_camera_track_each_frame_once() {
        let f = quality(0.02, T.u1, T.u2);
        // 10×: 1000 poses for 100 frames → every frame tracked once.
        let r = rate_case(10.0);
        assert_eq!((r.n_groundtruth, r.n_matched), (100, 100));
        assert_eq!(r.reference, ReferenceKind::Frames);
        assert!((r.m1 - 1.0).abs() < 1e-12);
        assert!((r.m3 - f).abs() < 1e-12 && r.m3 <= 5.0);
        // 1×: the same.
        let r = rate_case(1.0);
        assert_eq!((r.n_groundtruth, r.n_matched), (100, 100));
        assert!((r.m1 - 1.0).abs() < 1e-12);
        // 0.5×: every other frame.
        let r = rate_case(0.5);
        assert_eq!((r.n_groundtruth, r.n_matched), (100, 50));
        assert!((r.m1 - 0.5).abs() < 1e-12);
        assert!((r.m3 - 0.5 * f).abs() < 1e-12);
        assert!((r.m3_star - f).abs() < 1e-12);
        // The low-level formulas refuse more tracked samples than m.
        assert_eq!(
            thesis_metrics(1, 0.0, &[0.0, 0.1], &[0.0, 0.0], &T),
            Err(ThesisError::MoreTrackedThanReference { n: 2, m: 1 })
        );
    }

    #[test]
    fn m1_and_m3_stay_in_range_for_random_inputs() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(15);
        for case in 0..500 {
            // Random frames, ground truth and estimate rates, spans, offsets,
            // duplicates and errors (0 … 0.3 m, beyond u2).
            let n_frames = rng.random_range(1..60);
            let mut frames: Vec<f64> = (0..n_frames).map(|_| rng.random_range(0.0..3.0)).collect();
            frames.sort_by(f64::total_cmp);
            let mut gt = Track::new();
            let g0: f64 = rng.random_range(-0.5..1.0);
            let dg: f64 = rng.random_range(0.002..0.2);
            for k in 0..rng.random_range(1..300) {
                gt.push(
                    g0 + dg * k as f64,
                    nalgebra::Vector3::zeros(),
                    nalgebra::UnitQuaternion::identity(),
                );
            }
            let n_est = rng.random_range(0..2000);
            let mut stamps: Vec<f64> = (0..n_est)
                .map(|_| {
                    if rng.random_bool(0.3) {
                        frames[rng.random_range(0..frames.len())]
                    } else {
                        rng.random_range(-0.5..3.5)
                    }
                })
                .collect();
            stamps.sort_by(f64::total_cmp);
            let errors: Vec<f64> = stamps.iter().map(|_| rng.random_range(0.0..0.3)).collect();
            let tol = rng.random_range(0.001..0.05);
            let with_frames = rng.random_bool(0.7);
            let r = if with_frames {
                Reference::frames(&frames, &gt, tol)
            } else {
                Reference::groundtruth(&gt)
            };
            let t = thesis_metrics_on(&r, gt.stamps[0], &stamps, &errors, tol, &T)
                .unwrap_or_else(|e| panic!("case {case}: {e}"));
            assert!(t.n_matched <= t.n_groundtruth, "case {case}: {t:?}");
            assert!((0.0..=1.0).contains(&t.m1), "case {case}: M1 {}", t.m1);
            assert!((0.0..=5.0).contains(&t.m3), "case {case}: M3 {}", t.m3);
            assert!((0.0..=5.0).contains(&t.m3_star), "case {case}: {t:?}");
            assert!((0.0..=1.0).contains(&t.m2_u1) && (0.0..=1.0).contains(&t.m2_u2));
        }
    }
}

//! The KITTI odometry segment metric, exactly as the devkit's `evaluate_odometry.cpp`.
//!
//! Given ground-truth poses `G_k` and estimated poses `E_k` (camera-to-world,
//! frame-aligned: pair `k` is the same instant), the devkit computes:
//!
//! ```text
//! dist[0] = 0,  dist[k] = dist[k−1] + ‖p(G_k) − p(G_{k−1})‖     (ground truth only)
//! for first = 0, 10, 20, …                          (step_size = 10: "every second")
//!   for len in 100, 200, …, 800 m:
//!     last = the first k ≥ first with dist[k] > dist[first] + len  (strictly greater)
//!            — no such k: this (first, len) is skipped
//!     ΔG = G_first⁻¹ · G_last,   ΔE = E_first⁻¹ · E_last
//!     P  = ΔE⁻¹ · ΔG                                 (the pose error)
//!     r_err = acos(max(min(½(tr R(P) − 1), 1), −1)) / len      (rad per metre)
//!     t_err = ‖t(P)‖ / len                                      (metre per metre)
//! t_err, r_err of the sequence = plain means over all (first, len) segments
//! ```
//!
//! We report `t_err_percent = 100 · mean t_err` and
//! `r_err_deg_per_100m = 100 · (180/π) · mean r_err` (the units of the KITTI
//! leaderboard and of `kitti-odom-eval`), plus the same two means per length.
//!
//! The `acos` form is the devkit's; near 1 it resolves angles only down to
//! ~1e-8 rad (`acos(1 − ε) ≈ sqrt(2ε)`), so identical tracks give an `r_err` of
//! that order rather than exactly 0.
//!
//! Differences from the devkit, on purpose:
//! - we compute in `f64`; the devkit stores distances and errors in `float`
//!   (its results agree with ours to ~1e-6 relative);
//! - the devkit's per-length plots drop a length with fewer than 3 segments; our
//!   per-length table lists every length with its segment count;
//! - the segment lengths and the step are configurable ([`KittiConfig`]), the
//!   defaults being the devkit's. When no segment fits (a ground truth shorter
//!   than the shortest length, e.g. 90 m against 100 m) the devkit divides 0 by 0;
//!   we return `None` for the two means (JSON `null`) and say why.

use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::track::Track;

/// The devkit's segment lengths (metres).
pub const KITTI_LENGTHS: [f64; 8] = [100.0, 200.0, 300.0, 400.0, 500.0, 600.0, 700.0, 800.0];
/// The devkit's start-frame step.
pub const KITTI_STEP: usize = 10;

/// Segment lengths and start step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KittiConfig {
    pub lengths: Vec<f64>,
    pub step: usize,
}

impl Default for KittiConfig {
    fn default() -> Self {
        KittiConfig {
            lengths: KITTI_LENGTHS.to_vec(),
            step: KITTI_STEP,
        }
    }
}

/// One evaluated segment (the devkit's `errors` struct, minus `speed`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct KittiSegment {
    pub first_frame: usize,
    pub last_frame: usize,
    /// Nominal length (metres).
    pub length: f64,
    /// Translation error per metre (m/m).
    pub t_err: f64,
    /// Rotation error per metre (rad/m).
    pub r_err: f64,
}

/// The two means over the segments of one length.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct KittiLength {
    pub length: f64,
    pub segments: usize,
    pub t_err_percent: Option<f64>,
    pub r_err_deg_per_100m: Option<f64>,
}

/// The metric of one sequence.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KittiResult {
    /// Mean translation error over all segments, percent (`None`: no segment).
    pub t_err_percent: Option<f64>,
    /// Mean rotation error over all segments, degrees per 100 m.
    pub r_err_deg_per_100m: Option<f64>,
    /// Number of segments evaluated.
    pub segments: usize,
    /// Path length of the ground truth (metres).
    pub path_length: f64,
    /// Per length.
    pub per_length: Vec<KittiLength>,
    /// Every segment.
    pub segment_errors: Vec<KittiSegment>,
}

/// Why the metric cannot be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum KittiError {
    #[error(
        "the ground truth has {gt} poses and the estimate {est}: the KITTI metric needs \
         frame-aligned pairs (associate the tracks first)"
    )]
    LengthMismatch { gt: usize, est: usize },
    #[error("segment lengths must be positive and finite and the step at least 1")]
    BadConfig,
}

/// The devkit's `trajectoryDistances`.
pub fn trajectory_distances(gt: &[Isometry3<f64>]) -> Vec<f64> {
    let mut dist = Vec::with_capacity(gt.len());
    let mut acc = 0.0;
    for (k, g) in gt.iter().enumerate() {
        if k > 0 {
            acc += (g.translation.vector - gt[k - 1].translation.vector).norm();
        }
        dist.push(acc);
    }
    dist
}

/// The devkit's `lastFrameFromSegmentLength`: the first frame `k ≥ first` whose
/// distance exceeds `dist[first] + len` (strictly), if any.
pub fn last_frame_from_segment_length(dist: &[f64], first: usize, len: f64) -> Option<usize> {
    let target = dist[first] + len;
    (first..dist.len()).find(|&k| dist[k] > target)
}

/// The devkit's `rotationError` (radians), with its clamped `acos` form.
pub fn rotation_error(pose_error: &Isometry3<f64>) -> f64 {
    let m = pose_error.rotation.to_rotation_matrix();
    let m = m.matrix();
    let d = 0.5 * (m[(0, 0)] + m[(1, 1)] + m[(2, 2)] - 1.0);
    d.clamp(-1.0, 1.0).acos()
}

/// The metric on frame-aligned pose sequences (see the module docs).
pub fn kitti_errors(
    gt: &[Isometry3<f64>],
    est: &[Isometry3<f64>],
    cfg: &KittiConfig,
) -> Result<KittiResult, KittiError> {
    if gt.len() != est.len() {
        return Err(KittiError::LengthMismatch {
            gt: gt.len(),
            est: est.len(),
        });
    }
    if cfg.step == 0 || cfg.lengths.iter().any(|l| !(l.is_finite() && *l > 0.0)) {
        return Err(KittiError::BadConfig);
    }
    let dist = trajectory_distances(gt);
    let mut segs = Vec::new();
    for first in (0..gt.len()).step_by(cfg.step) {
        for &len in &cfg.lengths {
            let Some(last) = last_frame_from_segment_length(&dist, first, len) else {
                continue;
            };
            let delta_gt = gt[first].inverse() * gt[last];
            let delta_est = est[first].inverse() * est[last];
            let pose_error = delta_est.inverse() * delta_gt;
            segs.push(KittiSegment {
                first_frame: first,
                last_frame: last,
                length: len,
                t_err: pose_error.translation.vector.norm() / len,
                r_err: rotation_error(&pose_error) / len,
            });
        }
    }
    let (t, r) = means(segs.iter());
    let per_length = cfg
        .lengths
        .iter()
        .map(|&len| {
            let of_len = segs.iter().filter(|s| s.length == len);
            let (t, r) = means(of_len.clone());
            KittiLength {
                length: len,
                segments: of_len.count(),
                t_err_percent: t.map(to_percent),
                r_err_deg_per_100m: r.map(to_deg_per_100m),
            }
        })
        .collect();
    Ok(KittiResult {
        t_err_percent: t.map(to_percent),
        r_err_deg_per_100m: r.map(to_deg_per_100m),
        segments: segs.len(),
        path_length: dist.last().copied().unwrap_or(0.0),
        per_length,
        segment_errors: segs,
    })
}

/// The metric on two frame-aligned tracks (pair `k` = pose `k` of each, e.g.
/// the two sides of a `sync::Association`).
pub fn kitti_tracks(gt: &Track, est: &Track, cfg: &KittiConfig) -> Result<KittiResult, KittiError> {
    let g: Vec<Isometry3<f64>> = (0..gt.len()).map(|k| gt.pose(k).isometry()).collect();
    let e: Vec<Isometry3<f64>> = (0..est.len()).map(|k| est.pose(k).isometry()).collect();
    kitti_errors(&g, &e, cfg)
}

fn means<'a>(segs: impl Iterator<Item = &'a KittiSegment>) -> (Option<f64>, Option<f64>) {
    let (mut t, mut r, mut n) = (0.0, 0.0, 0usize);
    for s in segs {
        t += s.t_err;
        r += s.r_err;
        n += 1;
    }
    if n == 0 {
        (None, None)
    } else {
        (Some(t / n as f64), Some(r / n as f64))
    }
}

fn to_percent(x: f64) -> f64 {
    x * 100.0
}

fn to_deg_per_100m(x: f64) -> f64 {
    x.to_degrees() * 100.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion, Vector3};

    /// A straight drive along x with 1 m between frames: dist[k] = k exactly.
    fn straight(n: usize) -> Vec<Isometry3<f64>> {
        (0..n)
            .map(|k| {
                Isometry3::from_parts(
                    Translation3::new(k as f64, 0.0, 0.0),
                    UnitQuaternion::identity(),
                )
            })
            .collect()
    }

    #[test]
    fn last_frame_is_the_first_strictly_beyond_the_length() {
        let dist: Vec<f64> = (0..301).map(|k| k as f64).collect();
        // dist[100] = 100 is not > 0 + 100: the devkit takes frame 101.
        assert_eq!(last_frame_from_segment_length(&dist, 0, 100.0), Some(101));
        assert_eq!(last_frame_from_segment_length(&dist, 190, 100.0), Some(291));
        assert_eq!(last_frame_from_segment_length(&dist, 200, 100.0), None);
    }

    #[test]
    fn scale_drift_by_hand() {
        // The estimate drives 1 % too far: E_k at 1.01·k. Segment (first, len)
        // spans len+1 m of ground truth (last = first + len + 1), so
        // P = ΔE⁻¹ΔG translates by (len+1)(1 − 1.01) and t_err = 0.01 (len+1)/len.
        // 301 frames: len 100 has starts 0,10,…,190 (20 segments: 190+101 = 291 ≤ 300),
        // len 200 has 0…90 (10 segments), len ≥ 300 none.
        let gt = straight(301);
        let est: Vec<_> = gt
            .iter()
            .map(|g| {
                Isometry3::from_parts(Translation3::from(g.translation.vector * 1.01), g.rotation)
            })
            .collect();
        let r = kitti_errors(&gt, &est, &KittiConfig::default()).expect("kitti");
        assert_eq!(r.segments, 30);
        assert_eq!(r.per_length[0].segments, 20);
        assert_eq!(r.per_length[1].segments, 10);
        assert_eq!(r.per_length[2].segments, 0);
        assert_eq!(r.per_length[2].t_err_percent, None);
        let t100 = 1.01; // percent: 100 · 0.01 · 101/100
        let t200 = 1.005;
        assert!((r.per_length[0].t_err_percent.expect("t") - t100).abs() < 1e-9);
        assert!((r.per_length[1].t_err_percent.expect("t") - t200).abs() < 1e-9);
        let want = (20.0 * t100 + 10.0 * t200) / 30.0;
        assert!(
            (r.t_err_percent.expect("t") - want).abs() < 1e-9,
            "{:?}",
            r.t_err_percent
        );
        assert!(r.r_err_deg_per_100m.expect("r").abs() < 1e-12);
        assert_eq!(r.path_length, 300.0);
    }

    #[test]
    fn heading_drift_by_hand() {
        // Same positions, but the estimate's heading turns ω = 1 mrad per frame
        // about z. ΔE has rotation Rz((last − first)ω) = Rz((len+1)ω), ΔG none,
        // so P's angle is (len+1)ω and r_err = (len+1)ω/len rad/m.
        // Translation: ΔE⁻¹ΔG has translation R_Δᵀ(d − R_firstᵀ d), d = (len+1, 0, 0):
        // ‖·‖ = 2 (len+1) sin(first·ω/2).
        let w = 1e-3;
        let gt = straight(301);
        let est: Vec<_> = gt
            .iter()
            .enumerate()
            .map(|(k, g)| {
                Isometry3::from_parts(
                    g.translation,
                    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), k as f64 * w),
                )
            })
            .collect();
        let r = kitti_errors(&gt, &est, &KittiConfig::default()).expect("kitti");
        let mut want_r = 0.0;
        let mut want_t = 0.0;
        for s in &r.segment_errors {
            let l = s.length;
            assert_eq!(s.last_frame, s.first_frame + l as usize + 1);
            assert!((s.r_err - (l + 1.0) * w / l).abs() < 1e-12);
            let t = 2.0 * (l + 1.0) * (s.first_frame as f64 * w / 2.0).sin() / l;
            assert!((s.t_err - t).abs() < 1e-12, "{s:?} vs {t}");
            want_r += s.r_err;
            want_t += s.t_err;
        }
        let n = r.segments as f64;
        assert!(
            (r.r_err_deg_per_100m.expect("r") - (want_r / n).to_degrees() * 100.0).abs() < 1e-9
        );
        assert!((r.t_err_percent.expect("t") - want_t / n * 100.0).abs() < 1e-9);
        // len 100: 101 mrad over 100 m = 0.05787 deg/m = 5.787 deg/100 m.
        let r100 = r.per_length[0].r_err_deg_per_100m.expect("r100");
        assert!((r100 - (101e-3_f64).to_degrees()).abs() < 1e-9, "{r100}");
    }

    #[test]
    fn rotation_error_clamps_like_the_devkit() {
        let p = Isometry3::from_parts(
            Translation3::new(0.0, 0.0, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.3),
        );
        assert!((rotation_error(&p) - 0.3).abs() < 1e-12);
        assert_eq!(rotation_error(&Isometry3::identity()), 0.0);
        let half_turn = Isometry3::from_parts(
            Translation3::new(0.0, 0.0, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI),
        );
        assert!((rotation_error(&half_turn) - std::f64::consts::PI).abs() < 1e-7);
    }

    #[test]
    fn a_short_sequence_has_no_segment() {
        let gt = straight(91);
        let r = kitti_errors(&gt, &gt, &KittiConfig::default()).expect("kitti");
        assert_eq!(r.segments, 0);
        assert_eq!(r.t_err_percent, None);
        assert_eq!(r.r_err_deg_per_100m, None);
        assert_eq!(r.path_length, 90.0);
        // Shorter custom lengths do fit: 10 m segments start at 0…70 (8 of them).
        let cfg = KittiConfig {
            lengths: vec![10.0],
            step: 10,
        };
        let r = kitti_errors(&gt, &gt, &cfg).expect("kitti");
        assert_eq!(r.segments, 8);
        assert_eq!(r.t_err_percent, Some(0.0));
    }

    #[test]
    fn mismatched_lengths_and_bad_config_are_errors() {
        let a = straight(10);
        let b = straight(9);
        assert!(matches!(
            kitti_errors(&a, &b, &KittiConfig::default()),
            Err(KittiError::LengthMismatch { gt: 10, est: 9 })
        ));
        let cfg = KittiConfig {
            lengths: vec![-1.0],
            step: 10,
        };
        assert_eq!(kitti_errors(&a, &a, &cfg), Err(KittiError::BadConfig));
    }
}

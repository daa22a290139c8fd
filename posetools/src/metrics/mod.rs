//! Error metrics: each metric's exact definition is written next to its code.
//!
//! - [`ape`]: absolute pose error per matched pair (evo `metrics.APE`).
//! - [`rpe`]: relative pose error over pose pairs selected by a delta in frames,
//!   metres, seconds, degrees or radians (evo `metrics.RPE`), and the TUM
//!   benchmark's `evaluate_rpe.py --fixed_delta`.
//!
//! [`prepare`] is the common front half of `evalctl ape` and `evalctl rpe`, in
//! evo's order: crop the ground truth to `[t_start, t_end]` (evo crops the
//! reference only, before syncing) → synchronise in time ([`crate::sync`]) →
//! estimate the alignment on the matched pairs and apply it to the estimate
//! ([`crate::register::align`]) → optionally project both onto a plane (after
//! alignment, as evo's `--project_to_plane`).
//!
//! ## Pose relations ([`PoseRelation`]), as evo's `PoseRelation`
//! With `E` the error pose (APE: `E = P⁻¹·Q`, P estimate, Q reference, evo's
//! `ape_base(x_t = est, x_t* = ref)`; RPE: `E = (Qᵢ⁻¹Qⱼ)⁻¹ (Pᵢ⁻¹Pⱼ)`):
//! - `trans`: ‖t(E)‖ — for APE equal to the point distance ‖p − q‖ (evo `trans_part`/`point_distance`);
//! - `rot`: ‖R(E) − I‖_F (Frobenius; evo `rot_part`, dimensionless);
//! - `full`: ‖E − I₄‖_F (evo `full`);
//! - `angle-deg` / `angle-rad`: the rotation angle of R(E) (evo `angle_deg`/`angle_rad`);
//! - `point-distance`: APE ‖p − q‖; RPE |‖qᵢ − qⱼ‖ − ‖pᵢ − pⱼ‖| (evo `point_distance`);
//! - `x` / `y` / `z` (APE only, not in evo): |p − q| along one world axis.

pub mod ape;
pub mod kitti;
pub mod rpe;
pub mod thesis;

#[cfg(test)]
mod par_tests;
#[cfg(test)]
mod reference_tests;

use nalgebra::{Isometry3, Matrix3, Matrix4, UnitQuaternion};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::par;
use crate::register::align::{alignment, AlignMode, AlignWindow};
use crate::register::presets::Preset;
use crate::register::scale::Fit;
use crate::register::umeyama::{shape, RegistrationError, Shape};
use crate::register::Sim3;
use crate::stats::Statistics;
use crate::sync::{associate, associate_owned, Association, SyncError, SyncOptions};
use crate::track::Track;

/// Which scalar is taken from the error pose (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum PoseRelation {
    #[default]
    Trans,
    Rot,
    Full,
    AngleDeg,
    AngleRad,
    PointDistance,
    X,
    Y,
    Z,
}

impl PoseRelation {
    /// The unit of the error values.
    pub fn unit(self) -> &'static str {
        match self {
            PoseRelation::Trans
            | PoseRelation::PointDistance
            | PoseRelation::X
            | PoseRelation::Y
            | PoseRelation::Z => "m",
            PoseRelation::AngleDeg => "deg",
            PoseRelation::AngleRad => "rad",
            PoseRelation::Rot | PoseRelation::Full => "",
        }
    }

    /// Scalar error of an error pose `E = (R, t)` for the relations defined on it.
    #[inline]
    pub(crate) fn of_error_pose(self, e: &Isometry3<f64>) -> f64 {
        match self {
            PoseRelation::Trans | PoseRelation::PointDistance => e.translation.vector.norm(),
            PoseRelation::Rot => (rot_matrix(&e.rotation) - Matrix3::identity()).norm(),
            PoseRelation::Full => (e.to_homogeneous() - Matrix4::identity()).norm(),
            PoseRelation::AngleRad => rotation_angle(&e.rotation),
            PoseRelation::AngleDeg => rotation_angle(&e.rotation).to_degrees(),
            PoseRelation::X => e.translation.vector.x.abs(),
            PoseRelation::Y => e.translation.vector.y.abs(),
            PoseRelation::Z => e.translation.vector.z.abs(),
        }
    }
}

#[inline]
fn rot_matrix(q: &UnitQuaternion<f64>) -> Matrix3<f64> {
    *q.to_rotation_matrix().matrix()
}

/// Rotation angle in [0, π] of a unit quaternion: 2·atan2(‖v‖, |w|) — the norm
/// of the rotation vector, as scipy's `Rotation.as_rotvec` that evo uses.
#[inline]
pub fn rotation_angle(q: &UnitQuaternion<f64>) -> f64 {
    let c = q.quaternion();
    2.0 * c.imag().norm().atan2(c.w.abs())
}

/// A projection plane (evo `--project_to_plane`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Plane {
    Xy,
    Xz,
    Yz,
}

impl Plane {
    /// Project a track onto the plane: the normal coordinate becomes 0 and the
    /// orientation becomes the rotation about the plane's normal by that axis's
    /// static x-y-z Euler angle (exactly evo's `PosePath3D.project`).
    pub fn project(self, track: &mut Track) {
        let axis = match self {
            Plane::Xy => 2,
            Plane::Xz => 1,
            Plane::Yz => 0,
        };
        for p in &mut track.positions {
            p[axis] = 0.0;
        }
        for q in &mut track.orientations {
            // evo: angle = euler_from_matrix(R, "sxyz")[null_dim]; R = exp(angle · normal).
            // nalgebra's euler_angles() is the same static x-y-z convention.
            let (rx, ry, rz) = q.euler_angles();
            let (angle, ax) = match self {
                Plane::Xy => (rz, nalgebra::Vector3::z_axis()),
                Plane::Xz => (ry, nalgebra::Vector3::y_axis()),
                Plane::Yz => (rx, nalgebra::Vector3::x_axis()),
            };
            *q = UnitQuaternion::from_axis_angle(&ax, angle);
        }
    }
}

/// Options of [`prepare`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PrepareOptions {
    pub sync: SyncOptions,
    /// Crop the ground truth to stamps ≥ t_start (absolute seconds).
    pub t_start: Option<f64>,
    /// Crop the ground truth to stamps ≤ t_end (absolute seconds).
    pub t_end: Option<f64>,
    pub align: AlignMode,
    pub align_window: AlignWindow,
    /// Robust registration instead of plain Umeyama for `Se3`/`Sim3`
    /// (a thesis preset, [`crate::register::presets`]); ignored for other modes.
    pub robust: Option<Preset>,
    /// RANSAC seed for `robust` (results are deterministic for a seed).
    pub seed: u64,
    pub project: Option<Plane>,
}

impl PrepareOptions {
    /// The estimate poses that can match at all: all of them, or with
    /// `t_start`/`t_end` those whose stamp (+ offset) lies in the window
    /// (± `max_diff`), so that a deliberate window does not count as a poor
    /// match ([`crate::sync::sparse_match_warning`]).
    pub fn matchable(&self, est: &Track) -> usize {
        if self.t_start.is_none() && self.t_end.is_none() {
            return est.len();
        }
        let lo = self.t_start.unwrap_or(f64::NEG_INFINITY) - self.sync.max_diff;
        let hi = self.t_end.unwrap_or(f64::INFINITY) + self.sync.max_diff;
        est.stamps
            .iter()
            .filter(|&&t| (lo..=hi).contains(&(t + self.sync.offset)))
            .count()
    }
}

/// Matched, aligned pairs ready for a metric.
#[derive(Debug, Clone, PartialEq)]
pub struct Prepared {
    /// The association; `association.estimate` is already aligned.
    pub association: Association,
    /// The transform applied to the estimate.
    pub alignment: Sim3,
    /// The shape of the estimate positions the alignment was fitted on (for
    /// `se3`, `sim3`, `scale`; `None` otherwise): planar sets are reported, not
    /// refused (see [`crate::register::umeyama`]).
    pub geometry: Option<Shape>,
}

/// Why an evaluation could not be computed.
#[derive(Debug, Error)]
pub enum MetricError {
    #[error(transparent)]
    Sync(#[from] SyncError),
    #[error("alignment failed: {0}")]
    Registration(#[from] RegistrationError),
    #[error("{0}")]
    Pairs(String),
    #[error(
        "the time window {} leaves no ground-truth pose: check --t-start/--t-end against the \
         ground truth's time stamps (seconds)",
        window_text(*t_start, *t_end)
    )]
    EmptyWindow {
        t_start: Option<f64>,
        t_end: Option<f64>,
    },
}

/// "from 2000000000 s to the end" for an error message.
fn window_text(t_start: Option<f64>, t_end: Option<f64>) -> String {
    let from = t_start.map_or("the start".to_string(), |t| format!("{t} s"));
    let to = t_end.map_or("the end".to_string(), |t| format!("{t} s"));
    format!("from {from} to {to}")
}

/// Crop → sync → align → project (see the module docs).
pub fn prepare(gt: &Track, est: &Track, opts: &PrepareOptions) -> Result<Prepared, MetricError> {
    let cropped;
    let gt = if opts.t_start.is_some() || opts.t_end.is_some() {
        cropped = crop(gt, opts)?;
        &cropped
    } else {
        gt
    };
    finish(associate(gt, est, &opts.sync)?, opts)
}

/// [`prepare`] consuming the tracks (lower peak memory on large tracks, see
/// [`crate::sync::associate_owned`]).
pub fn prepare_owned(
    gt: Track,
    est: Track,
    opts: &PrepareOptions,
) -> Result<Prepared, MetricError> {
    let gt = if opts.t_start.is_some() || opts.t_end.is_some() {
        crop(&gt, opts)?
    } else {
        gt
    };
    finish(associate_owned(gt, est, &opts.sync)?, opts)
}

fn crop(gt: &Track, opts: &PrepareOptions) -> Result<Track, MetricError> {
    let cropped = gt.crop(opts.t_start, opts.t_end);
    if cropped.is_empty() {
        return Err(MetricError::EmptyWindow {
            t_start: opts.t_start,
            t_end: opts.t_end,
        });
    }
    Ok(cropped)
}

fn finish(mut association: Association, opts: &PrepareOptions) -> Result<Prepared, MetricError> {
    // The shape and the registration read the same positions: side by side
    // on a large track (par::join; each computed as it is alone).
    let assoc = &association;
    let (geometry, tf) = par::join(
        assoc.estimate.len() >= par::PAR_MIN,
        || {
            matches!(
                opts.align,
                AlignMode::Se3 | AlignMode::Sim3 | AlignMode::Scale
            )
            .then(|| {
                let n = opts.align_window.count(&assoc.estimate);
                shape(&assoc.estimate.positions[..n])
            })
        },
        || -> Result<Sim3, MetricError> {
            Ok(match (opts.robust, opts.align) {
                (Some(preset), AlignMode::Se3 | AlignMode::Sim3) => {
                    let n = opts.align_window.count(&assoc.estimate);
                    let fit = if opts.align == AlignMode::Sim3 {
                        Fit::SIM3
                    } else {
                        Fit::SE3
                    };
                    preset
                        .register(
                            &assoc.estimate.positions[..n],
                            &assoc.reference.positions[..n],
                            &fit,
                            opts.seed,
                        )?
                        .transform
                }
                _ => alignment(
                    &assoc.reference,
                    &assoc.estimate,
                    opts.align,
                    opts.align_window,
                )?,
            })
        },
    );
    let tf = tf?;
    if opts.align != AlignMode::None {
        association.estimate.transform(&tf);
    }
    if let Some(plane) = opts.project {
        plane.project(&mut association.reference);
        plane.project(&mut association.estimate);
    }
    Ok(Prepared {
        association,
        alignment: tf,
        geometry,
    })
}

/// An error series and its statistics.
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorSeries {
    pub errors: Vec<f64>,
    pub stats: Statistics,
}

impl ErrorSeries {
    pub(crate) fn new(errors: Vec<f64>) -> Result<Self, MetricError> {
        let stats = Statistics::from_errors(&errors)
            .ok_or_else(|| MetricError::Pairs("no error values to summarise".into()))?;
        Ok(ErrorSeries { errors, stats })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matchable_counts_the_estimate_inside_the_window_with_offset_and_max_diff() {
        let mut est = Track::new();
        for i in 0..11 {
            est.push(
                i as f64,
                nalgebra::Vector3::zeros(),
                UnitQuaternion::identity(),
            );
        }
        let mut opts = PrepareOptions::default();
        assert_eq!(opts.matchable(&est), 11);
        opts.t_start = Some(3.0);
        opts.t_end = Some(6.0);
        opts.sync.max_diff = 0.5;
        opts.sync.offset = 1.0;
        // t + 1 in [2.5, 6.5]: t = 2, 3, 4, 5.
        assert_eq!(opts.matchable(&est), 4);
        opts.t_end = None;
        // t + 1 ≥ 2.5: t = 2 … 10.
        assert_eq!(opts.matchable(&est), 9);
    }
}

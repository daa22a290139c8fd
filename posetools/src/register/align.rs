//! Alignment modes: the transform applied to the estimate before measuring.
//!
//! Every mode returns a [`Sim3`] `x ↦ s·R·x + t` computed from the *matched*
//! pairs (after time sync), which the caller applies to the estimate
//! (positions `p ← s·R·p + t`, orientations `q ← R·q`), exactly as evo's
//! `traj_est.align(...)` / `align_origin(...)`:
//!
//! | [`AlignMode`] | evo | transform |
//! |---|---|---|
//! | `None` | (default) | identity |
//! | `Origin` | `--align_origin` | the SE3 `T = G₀ · E₀⁻¹` mapping the first estimate pose onto the first ground-truth pose |
//! | `Se3` | `-a` | Umeyama, `s = 1` |
//! | `Sim3` | `-as` | Umeyama with scale |
//! | `Scale` | `-s` | only the Umeyama scale `s` (R = I, t = 0): evo computes the full Sim3 and applies just its scale; its printout shows the unused R and t, we report the transform actually applied |
//! | `PosYaw` | rpg_trajectory_evaluation `posyaw` | rotation about the world z axis + translation, no scale: `θ = atan2(A, B)` with `A = Σ (e_x g_y − e_y g_x)`, `B = Σ (e_x g_x + e_y g_y)` over centred positions (maximises `Σ gᵢ·Rz(θ)eᵢ`), `t = μ_g − Rz(θ) μ_e` |
//!
//! [`AlignWindow`] restricts the pairs the transform is *estimated* from (it is
//! still applied to the whole estimate): the first N pairs (evo `--n_to_align`)
//! or the pairs within the first T seconds of the estimate. `Origin` always
//! uses the first pair.

use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use super::umeyama::{umeyama, RegistrationError};
use super::Sim3;
use crate::track::Track;

/// Which transform to estimate (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum AlignMode {
    #[default]
    None,
    Origin,
    Se3,
    Sim3,
    Scale,
    PosYaw,
}

impl AlignMode {
    /// The name used on the command line and in metrics.json.
    pub fn name(self) -> &'static str {
        match self {
            AlignMode::None => "none",
            AlignMode::Origin => "origin",
            AlignMode::Se3 => "se3",
            AlignMode::Sim3 => "sim3",
            AlignMode::Scale => "scale",
            AlignMode::PosYaw => "posyaw",
        }
    }
}

/// Which matched pairs the transform is estimated from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub enum AlignWindow {
    /// Every pair (default).
    #[default]
    All,
    /// The first N pairs (evo `--n_to_align N`).
    FirstN(usize),
    /// The pairs whose estimate stamp is within T seconds of the first one.
    FirstSeconds(f64),
}

impl AlignWindow {
    /// How many leading pairs of `estimate` the window covers.
    pub fn count(&self, estimate: &Track) -> usize {
        match *self {
            AlignWindow::All => estimate.len(),
            AlignWindow::FirstN(n) => n.min(estimate.len()),
            AlignWindow::FirstSeconds(t) => match estimate.stamps.first() {
                Some(&t0) => estimate.stamps.partition_point(|&s| s - t0 <= t),
                None => 0,
            },
        }
    }
}

/// Estimate the alignment of `estimate` onto `reference`, two matched tracks
/// (pair `k` = `reference[k]` ↔ `estimate[k]`).
pub fn alignment(
    reference: &Track,
    estimate: &Track,
    mode: AlignMode,
    window: AlignWindow,
) -> Result<Sim3, RegistrationError> {
    let n = window.count(estimate).min(reference.len());
    let src = &estimate.positions[..n];
    let dst = &reference.positions[..n];
    match mode {
        AlignMode::None => Ok(Sim3::identity()),
        AlignMode::Origin => {
            if reference.is_empty() || estimate.is_empty() {
                return Err(RegistrationError::TooFewPoints { needed: 1, got: 0 });
            }
            // T = G0 · E0⁻¹ (evo align_origin: traj_ref_origin · inv(traj_origin)).
            let r = reference.orientations[0] * estimate.orientations[0].inverse();
            let t = reference.positions[0] - r * estimate.positions[0];
            Ok(Sim3::new(r, t, 1.0))
        }
        AlignMode::Se3 => umeyama(src, dst, false),
        AlignMode::Sim3 => umeyama(src, dst, true),
        AlignMode::Scale => {
            let full = umeyama(src, dst, true)?;
            Ok(Sim3::new(
                UnitQuaternion::identity(),
                Vector3::zeros(),
                full.scale,
            ))
        }
        AlignMode::PosYaw => pos_yaw(src, dst),
    }
}

/// 4-DoF alignment: yaw about z + translation (rpg_trajectory_evaluation's
/// `align_umeyama(known_scale=True, yaw_only=True)`).
pub fn pos_yaw(src: &[Vector3<f64>], dst: &[Vector3<f64>]) -> Result<Sim3, RegistrationError> {
    let n = src.len().min(dst.len());
    if n < 2 {
        return Err(RegistrationError::TooFewPoints { needed: 2, got: n });
    }
    let inv = 1.0 / n as f64;
    let mu_e = src[..n].iter().sum::<Vector3<f64>>() * inv;
    let mu_g = dst[..n].iter().sum::<Vector3<f64>>() * inv;
    let (mut a, mut b) = (0.0, 0.0);
    for (e, g) in src[..n].iter().zip(&dst[..n]) {
        let e = e - mu_e;
        let g = g - mu_g;
        a += e.x * g.y - e.y * g.x;
        b += e.x * g.x + e.y * g.y;
    }
    if a.abs() + b.abs() <= f64::MIN_POSITIVE {
        return Err(RegistrationError::Degenerate {
            shape: "without horizontal extent",
            singular_values: [0.0; 3],
        });
    }
    let theta = a.atan2(b);
    let r = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta);
    let t = mu_g - r * mu_e;
    Ok(Sim3::new(r, t, 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_track(rng: &mut ChaCha8Rng, n: usize) -> Track {
        let mut t = Track::new();
        for i in 0..n {
            t.push(
                i as f64 * 0.03,
                Vector3::new(
                    rng.random_range(-5.0..5.0),
                    rng.random_range(-5.0..5.0),
                    rng.random_range(-2.0..2.0),
                ),
                UnitQuaternion::from_euler_angles(
                    rng.random_range(-3.0..3.0),
                    rng.random_range(-1.5..1.5),
                    rng.random_range(-3.0..3.0),
                ),
            );
        }
        t
    }

    /// Property: a random Sim3 applied to a random track is recovered to 1e-9.
    #[test]
    fn random_sim3_is_recovered() {
        let mut rng = ChaCha8Rng::seed_from_u64(20261213);
        for _ in 0..50 {
            let n = rng.random_range(4..400);
            let est = random_track(&mut rng, n);
            let tf = Sim3::new(
                UnitQuaternion::from_euler_angles(
                    rng.random_range(-3.1..3.1),
                    rng.random_range(-1.5..1.5),
                    rng.random_range(-3.1..3.1),
                ),
                Vector3::new(
                    rng.random_range(-100.0..100.0),
                    rng.random_range(-100.0..100.0),
                    rng.random_range(-100.0..100.0),
                ),
                rng.random_range(0.01..100.0),
            );
            let gt = est.transformed(&tf);
            let got = alignment(&gt, &est, AlignMode::Sim3, AlignWindow::All).expect("regular");
            assert!((got.scale - tf.scale).abs() <= 1e-9 * tf.scale);
            assert!(got.rotation.angle_to(&tf.rotation) < 1e-9);
            assert!(
                (got.translation - tf.translation).norm() < 1e-9 * (1.0 + tf.translation.norm())
            );
            let s = alignment(&gt, &est, AlignMode::Scale, AlignWindow::All).expect("regular");
            assert!((s.scale - tf.scale).abs() <= 1e-9 * tf.scale);
            assert_eq!(s.rotation, UnitQuaternion::identity());
        }
    }

    #[test]
    fn origin_maps_first_pose_exactly_and_window_counts() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let est = random_track(&mut rng, 20);
        let gt = random_track(&mut rng, 20);
        let tf = alignment(&gt, &est, AlignMode::Origin, AlignWindow::All).expect("ok");
        let moved = est.transformed(&tf);
        assert!((moved.positions[0] - gt.positions[0]).norm() < 1e-12);
        assert!(moved.orientations[0].angle_to(&gt.orientations[0]) < 1e-12);
        assert_eq!(AlignWindow::FirstN(5).count(&est), 5);
        assert_eq!(AlignWindow::FirstN(500).count(&est), 20);
        // stamps 0, 0.03, 0.06, 0.09 are within 0.1 s of the first.
        assert_eq!(AlignWindow::FirstSeconds(0.1).count(&est), 4);
    }

    #[test]
    fn pos_yaw_recovers_yaw_and_translation() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let est = random_track(&mut rng, 50);
        let tf = Sim3::new(
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 2.5),
            Vector3::new(1.0, -2.0, 0.5),
            1.0,
        );
        let gt = est.transformed(&tf);
        let got = alignment(&gt, &est, AlignMode::PosYaw, AlignWindow::All).expect("ok");
        assert!(got.rotation.angle_to(&tf.rotation) < 1e-12);
        assert!((got.translation - tf.translation).norm() < 1e-12);
    }
}

//! A smooth, hand-held-like camera trajectory with translation.
//!
//! Position and viewing direction are sums of sines with incommensurate
//! frequencies and seeded phases (so the path never repeats exactly and is
//! C∞-smooth, like a person walking with a camera); a small, faster "tremor"
//! term on yaw, pitch and roll plays the role of look-at jitter. Monocular SLAM
//! needs parallax to initialise, so the camera always translates (~0.5 m/s at
//! speed 1) while looking roughly at the walls 1.5–4 m away.
//!
//! Camera frame: OpenCV/TUM (`x` right, `y` down, `z` forward). The pose
//! returned is camera-to-world (TUM ground-truth convention).

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::scene::ROOM;

/// Seeded phases of the sum-of-sines trajectory.
#[derive(Debug, Clone)]
pub struct Trajectory {
    phase: [f64; 16],
    yaw0: f64,
    speed: f64,
}

/// A camera pose, camera-to-world.
#[derive(Debug, Clone, Copy)]
pub struct CameraPose {
    pub rotation: Matrix3<f64>,
    pub position: Vector3<f64>,
}

impl CameraPose {
    pub fn quaternion(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(self.rotation))
    }
}

impl Trajectory {
    /// `speed` scales time along the path (1 = ~0.5 m/s, ~15°/s of turning).
    pub fn new(seed: u64, speed: f64) -> Trajectory {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x7AA3);
        let mut phase = [0.0; 16];
        for p in &mut phase {
            *p = rng.random_range(0.0..std::f64::consts::TAU);
        }
        Trajectory {
            phase,
            yaw0: rng.random_range(0.0..std::f64::consts::TAU),
            speed,
        }
    }

    /// Pose at time `t` seconds after the start.
    pub fn pose(&self, t: f64) -> CameraPose {
        let s = t * self.speed;
        let p = &self.phase;
        let (cx, cy) = (ROOM[0] as f64 * 0.5, ROOM[1] as f64 * 0.5);
        let position = Vector3::new(
            cx + 1.0 * (0.31 * s + p[0]).sin() + 0.35 * (0.73 * s + p[1]).sin(),
            cy + 0.8 * (0.23 * s + p[2]).sin() + 0.3 * (0.91 * s + p[3]).sin(),
            1.45 + 0.15 * (0.47 * s + p[4]).sin() + 0.05 * (1.3 * s + p[5]).sin(),
        );
        // Slow look-around plus tremor (2–5 Hz, a few milliradians).
        let tremor = |a: usize| {
            0.003 * (2.1 * 2.0 * std::f64::consts::PI * t + p[a]).sin()
                + 0.002 * (4.7 * 2.0 * std::f64::consts::PI * t + p[a + 1]).sin()
        };
        let yaw = self.yaw0
            + 0.12 * s
            + 0.5 * (0.2 * s + p[6]).sin()
            + 0.25 * (0.53 * s + p[7]).sin()
            + tremor(8);
        let pitch = -0.08 + 0.12 * (0.37 * s + p[10]).sin() + tremor(11);
        let roll = 0.04 * (0.61 * s + p[13]).sin() + tremor(14);
        CameraPose {
            rotation: look_rotation(yaw, pitch, roll),
            position,
        }
    }
}

/// Camera-to-world rotation for a camera looking along heading `yaw` (about
/// world `z`), tilted by `pitch` (positive = up) and rolled by `roll` about
/// its optical axis. Columns are the camera's x (right), y (down), z (forward)
/// axes in world coordinates.
pub fn look_rotation(yaw: f64, pitch: f64, roll: f64) -> Matrix3<f64> {
    let f = Vector3::new(
        yaw.cos() * pitch.cos(),
        yaw.sin() * pitch.cos(),
        pitch.sin(),
    );
    let up = Vector3::z();
    let r0 = f.cross(&up).normalize();
    let d0 = f.cross(&r0);
    let (s, c) = roll.sin_cos();
    let r = r0 * c + d0 * s;
    let d = f.cross(&r);
    Matrix3::from_columns(&[r, d, f])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_is_proper_and_looks_forward() {
        let r = look_rotation(0.3, -0.1, 0.05);
        assert!((r.determinant() - 1.0).abs() < 1e-12);
        assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-12);
        // Camera y (down) has a negative world z component for small pitch/roll.
        assert!(r.column(1).z < -0.9);
    }

    #[test]
    fn path_translates_smoothly_and_stays_in_the_room() {
        let tr = Trajectory::new(1, 1.0);
        let mut len = 0.0;
        let mut prev = tr.pose(0.0).position;
        for k in 1..=300 {
            let p = tr.pose(k as f64 / 30.0).position;
            let step = (p - prev).norm();
            assert!(step < 0.05, "step {step} at frame {k}");
            len += step;
            prev = p;
            for a in 0..3 {
                assert!(p[a] > 0.5 && p[a] < ROOM[a] as f64 - 0.5, "{p:?}");
            }
        }
        assert!(len > 2.0 && len < 10.0, "path length {len}");
    }
}

//! Applying a similarity transform ([`Sim3`], from [`crate::register`]) to a
//! [`Track`]. Kept apart from the track model so that `track` does not depend
//! on `register` (which depends on `track`): no import cycle.

use crate::par;
use crate::register::Sim3;
use crate::track::Track;

impl Track {
    /// Apply a similarity transform to every pose (in place):
    /// `p ← s·R·p + t`, `q ← R·q` (the orientation is not scaled).
    pub fn transform(&mut self, tf: &Sim3) {
        // Elementwise (par: the same bits on any number of threads).
        par::for_each_mut(&mut self.positions, |_, p| *p = tf.apply_point(p));
        par::for_each_mut(&mut self.orientations, |_, q| *q = tf.rotation * *q);
    }

    /// A transformed copy of this track (see [`Track::transform`]).
    pub fn transformed(&self, tf: &Sim3) -> Track {
        let mut out = self.clone();
        out.transform(tf);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector3};

    fn line_track(n: usize, step: f64) -> Track {
        let mut t = Track::new();
        for i in 0..n {
            t.push(
                i as f64 * 0.1,
                Vector3::new(i as f64 * step, 0.0, 0.0),
                UnitQuaternion::identity(),
            );
        }
        t
    }

    #[test]
    fn transform_scales_positions_not_orientations() {
        let mut t = line_track(3, 1.0);
        let rot = UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2);
        let tf = Sim3::new(rot, Vector3::new(1.0, 2.0, 3.0), 2.0);
        t.transform(&tf);
        // (2,0,0) rotated 90° about z, scaled ×2, shifted: (1, 2+4, 3)
        assert!((t.positions[2] - Vector3::new(1.0, 6.0, 3.0)).norm() < 1e-12);
        assert!(t.orientations[2].angle_to(&rot) < 1e-12);
    }
}

//! Spatial registration of an estimate onto a ground truth.
//!
//! A registration is a similarity transform [`Sim3`] `x ↦ s·R·x + t` that maps
//! estimate positions onto the matched ground-truth positions. SE3 is the case
//! `s = 1`. The closed form (Umeyama 1991, the SVD form of Horn's method) lives in
//! [`umeyama`]; robust variants build on it.

pub mod align;
pub mod gnc;
pub mod presets;
pub mod ransac;
pub mod robust;
pub mod scale;
pub mod umeyama;

use nalgebra::{Matrix3, Matrix4, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// A similarity transform `x ↦ s·R·x + t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sim3 {
    pub rotation: UnitQuaternion<f64>,
    pub translation: Vector3<f64>,
    pub scale: f64,
}

impl Default for Sim3 {
    fn default() -> Self {
        Self::identity()
    }
}

impl Sim3 {
    /// Build from parts.
    pub fn new(rotation: UnitQuaternion<f64>, translation: Vector3<f64>, scale: f64) -> Self {
        Sim3 {
            rotation,
            translation,
            scale,
        }
    }

    /// The identity transform.
    pub fn identity() -> Self {
        Sim3::new(UnitQuaternion::identity(), Vector3::zeros(), 1.0)
    }

    /// `s·R·p + t`.
    pub fn apply_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p * self.scale + self.translation
    }

    /// The composition `self ∘ other` (apply `other` first).
    pub fn compose(&self, other: &Sim3) -> Sim3 {
        Sim3 {
            rotation: self.rotation * other.rotation,
            translation: self.rotation * other.translation * self.scale + self.translation,
            scale: self.scale * other.scale,
        }
    }

    /// The inverse transform.
    pub fn inverse(&self) -> Sim3 {
        let r_inv = self.rotation.inverse();
        let s_inv = 1.0 / self.scale;
        Sim3 {
            rotation: r_inv,
            translation: -(r_inv * self.translation) * s_inv,
            scale: s_inv,
        }
    }

    /// The rotation as a 3×3 matrix.
    pub fn rotation_matrix(&self) -> Matrix3<f64> {
        *self.rotation.to_rotation_matrix().matrix()
    }

    /// The homogeneous 4×4 matrix `[sR t; 0 1]`.
    pub fn to_matrix(&self) -> Matrix4<f64> {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(self.rotation_matrix() * self.scale));
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.translation);
        m
    }

    /// Rotation angle in degrees.
    pub fn angle_deg(&self) -> f64 {
        self.rotation.angle().to_degrees()
    }
}

/// Serializable form of a [`Sim3`]: the fields evalctl prints with `--json`
/// (`rotation` as a row-major 3×3, `translation`, `scale`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sim3Record {
    pub rotation: [[f64; 3]; 3],
    pub translation: [f64; 3],
    pub scale: f64,
}

impl From<&Sim3> for Sim3Record {
    fn from(tf: &Sim3) -> Self {
        let r = tf.rotation_matrix();
        Sim3Record {
            rotation: [
                [r[(0, 0)], r[(0, 1)], r[(0, 2)]],
                [r[(1, 0)], r[(1, 1)], r[(1, 2)]],
                [r[(2, 0)], r[(2, 1)], r[(2, 2)]],
            ],
            translation: [tf.translation.x, tf.translation.y, tf.translation.z],
            scale: tf.scale,
        }
    }
}

impl From<&Sim3Record> for Sim3 {
    fn from(r: &Sim3Record) -> Self {
        let m = Matrix3::from_row_slice(&[
            r.rotation[0][0],
            r.rotation[0][1],
            r.rotation[0][2],
            r.rotation[1][0],
            r.rotation[1][1],
            r.rotation[1][2],
            r.rotation[2][0],
            r.rotation[2][1],
            r.rotation[2][2],
        ]);
        let rot = nalgebra::Rotation3::from_matrix(&m);
        Sim3::new(
            UnitQuaternion::from_rotation_matrix(&rot),
            Vector3::from(r.translation),
            r.scale,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_and_compose_round_trip() {
        let tf = Sim3::new(
            UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1),
            Vector3::new(1.0, -2.0, 0.5),
            1.7,
        );
        let id = tf.compose(&tf.inverse());
        let p = Vector3::new(0.3, 0.4, -5.0);
        assert!((id.apply_point(&p) - p).norm() < 1e-12);
        assert!((id.scale - 1.0).abs() < 1e-12);
        let rec = Sim3Record::from(&tf);
        let back = Sim3::from(&rec);
        assert!((back.apply_point(&p) - tf.apply_point(&p)).norm() < 1e-12);
    }
}

//! Closed-form least-squares registration (Umeyama 1991; Horn 1987 in SVD form).
//!
//! Given matched point sets `x_i` (estimate) and `y_i` (ground truth), find the
//! similarity `s, R, t` minimising `Σ ‖y_i − (s·R·x_i + t)‖²`:
//!
//! ```text
//! μx, μy           means;  σx² = (1/n) Σ ‖x_i − μx‖²
//! Σxy = (1/n) Σ (y_i − μy)(x_i − μx)ᵀ = U D Vᵀ   (SVD)
//! S = diag(1, 1, det(U)·det(V) < 0 ? −1 : 1)
//! R = U S Vᵀ;   s = tr(D S) / σx²   (1 for SE3);   t = μy − s R μx
//! ```
//!
//! This is exactly evo's `geometry.umeyama_alignment`. Collinear (or coincident)
//! point sets make the rotation non-unique: the second singular value of `Σxy`
//! vanishes. We detect that and return [`RegistrationError::Degenerate`] instead
//! of a silently arbitrary rotation.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use thiserror::Error;

use super::Sim3;

/// Why a registration could not be computed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum RegistrationError {
    #[error("registration needs at least {needed} matched poses, got {got}")]
    TooFewPoints { needed: usize, got: usize },
    #[error(
        "degenerate geometry: the positions are {shape} (singular values of the \
         cross-covariance {singular_values:?}); the rotation is not unique"
    )]
    Degenerate {
        shape: &'static str,
        singular_values: [f64; 3],
    },
    #[error("the estimate has no spatial extent (all positions coincide): scale is undefined")]
    ZeroSpread,
}

/// Relative threshold on singular values below which we call the geometry degenerate.
pub const DEGENERACY_TOL: f64 = 1e-10;

/// Umeyama's closed form. `with_scale = false` gives SE3 (s = 1).
///
/// `src` are the estimate positions, `dst` the matched ground-truth positions.
pub fn umeyama(
    src: &[Vector3<f64>],
    dst: &[Vector3<f64>],
    with_scale: bool,
) -> Result<Sim3, RegistrationError> {
    let n = src.len().min(dst.len());
    if n < 3 {
        return Err(RegistrationError::TooFewPoints { needed: 3, got: n });
    }
    let inv_n = 1.0 / n as f64;
    let mu_x = src[..n].iter().sum::<Vector3<f64>>() * inv_n;
    let mu_y = dst[..n].iter().sum::<Vector3<f64>>() * inv_n;
    let mut cov = Matrix3::zeros();
    let mut sigma_x = 0.0;
    for (x, y) in src[..n].iter().zip(&dst[..n]) {
        let dx = x - mu_x;
        let dy = y - mu_y;
        cov += dy * dx.transpose();
        sigma_x += dx.norm_squared();
    }
    cov *= inv_n;
    sigma_x *= inv_n;
    if sigma_x <= f64::MIN_POSITIVE {
        return Err(RegistrationError::ZeroSpread);
    }

    let svd = cov.svd(true, true);
    let (u, v_t) = match (svd.u, svd.v_t) {
        (Some(u), Some(v_t)) => (u, v_t),
        _ => {
            return Err(RegistrationError::Degenerate {
                shape: "not decomposable",
                singular_values: [0.0; 3],
            })
        }
    };
    // nalgebra does not sort singular values; sort descending for the check.
    let mut sv = [
        svd.singular_values[0],
        svd.singular_values[1],
        svd.singular_values[2],
    ];
    sv.sort_by(|a, b| b.total_cmp(a));
    if sv[0] <= 0.0 || sv[1] <= DEGENERACY_TOL * sv[0] {
        return Err(RegistrationError::Degenerate {
            shape: "collinear",
            singular_values: sv,
        });
    }

    let mut s_diag = Vector3::new(1.0, 1.0, 1.0);
    if u.determinant() * v_t.determinant() < 0.0 {
        // Flip the axis of the smallest singular value.
        let (imin, _) = svd
            .singular_values
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .unwrap_or((2, &0.0));
        s_diag[imin] = -1.0;
    }
    let r = u * Matrix3::from_diagonal(&s_diag) * v_t;
    let scale = if with_scale {
        svd.singular_values.dot(&s_diag) / sigma_x
    } else {
        1.0
    };
    let t = mu_y - r * mu_x * scale;
    let rot = UnitQuaternion::from_matrix(&r);
    Ok(Sim3::new(rot, t, scale))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_known_sim3() {
        let tf = Sim3::new(
            UnitQuaternion::from_euler_angles(0.4, 0.1, -2.0),
            Vector3::new(3.0, -1.0, 2.0),
            0.37,
        );
        let src: Vec<Vector3<f64>> = (0..50)
            .map(|i| {
                let f = i as f64;
                Vector3::new(f.sin() * 2.0, (0.3 * f).cos(), 0.05 * f)
            })
            .collect();
        let dst: Vec<Vector3<f64>> = src.iter().map(|p| tf.apply_point(p)).collect();
        let est = umeyama(&src, &dst, true).expect("non-degenerate");
        assert!((est.scale - tf.scale).abs() < 1e-12);
        assert!(est.rotation.angle_to(&tf.rotation) < 1e-12);
        assert!((est.translation - tf.translation).norm() < 1e-12);
    }

    #[test]
    fn collinear_points_are_degenerate() {
        let src: Vec<Vector3<f64>> = (0..10).map(|i| Vector3::new(i as f64, 0.0, 0.0)).collect();
        let dst = src.clone();
        assert!(matches!(
            umeyama(&src, &dst, false),
            Err(RegistrationError::Degenerate { .. })
        ));
    }
}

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
//!
//! Planar point sets (a ground robot, a car on flat road) are reported too
//! ([`shape`], the `geometry` of [`crate::metrics::Prepared`]) but not refused:
//! the thesis lists them with the degenerate cases, yet for point-to-point
//! registration the optimum is unique whenever `rank Σxy ≥ m − 1 = 2`
//! (Umeyama 1991, §III) — the sign matrix `S` fixes the one free axis, so the
//! rotation of a planar set is exactly recovered (tested below). What a planar
//! estimate cannot tell is a mirror image from the true one; `S` always picks
//! the proper rotation.

use nalgebra::{Matrix3, SymmetricEigen, UnitQuaternion, Vector3};
use serde::Serialize;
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

/// Relative spread below which a principal axis counts as flat in [`shape`]:
/// a set whose smallest principal standard deviation is ≤ 1e-6 of the largest
/// (1 µm over 1 m) is planar; with two such axes it is collinear.
pub const FLATNESS_TOL: f64 = 1e-6;

/// What a point set spans.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ShapeKind {
    /// Fewer than two distinct points.
    Coincident,
    /// On a line: the rotation about it is free, registration is refused.
    Collinear,
    /// On a plane: registration is still unique (see the module docs).
    Planar,
    /// Spans all three dimensions.
    Volumetric,
}

/// The shape of a point set and its principal standard deviations (metres,
/// descending): the square roots of the eigenvalues of its covariance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Shape {
    pub kind: ShapeKind,
    pub spreads: [f64; 3],
}

/// Classify `points` by the singular values of their scatter (see [`FLATNESS_TOL`]).
pub fn shape(points: &[Vector3<f64>]) -> Shape {
    let n = points.len();
    if n == 0 {
        return Shape {
            kind: ShapeKind::Coincident,
            spreads: [0.0; 3],
        };
    }
    let mu = points.iter().sum::<Vector3<f64>>() / n as f64;
    let mut cov = Matrix3::zeros();
    for p in points {
        let d = p - mu;
        cov += d * d.transpose();
    }
    cov /= n as f64;
    let eig = SymmetricEigen::new(cov).eigenvalues;
    let mut spreads = [eig[0], eig[1], eig[2]].map(|e| e.max(0.0).sqrt());
    spreads.sort_by(|a, b| b.total_cmp(a));
    let flat = |s: f64| s <= FLATNESS_TOL * spreads[0];
    let kind = if spreads[0] <= f64::MIN_POSITIVE || !spreads[0].is_finite() {
        ShapeKind::Coincident
    } else if flat(spreads[1]) {
        ShapeKind::Collinear
    } else if flat(spreads[2]) {
        ShapeKind::Planar
    } else {
        ShapeKind::Volumetric
    };
    Shape { kind, spreads }
}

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
    closed_form(cov, sigma_x, mu_x, mu_y, with_scale)
}

/// Weighted Umeyama: minimise `Σ w_i ‖y_i − (s·R·x_i + t)‖²` (`w_i ≥ 0`).
///
/// The same closed form with weighted means `μx = Σ w_i x_i / W`, weighted
/// cross-covariance `Σxy = (1/W) Σ w_i (y_i − μy)(x_i − μx)ᵀ` and spread
/// `σx² = (1/W) Σ w_i ‖x_i − μx‖²` (`W = Σ w_i`). Equal weights give
/// [`umeyama`]. Needs at least three pairs of positive weight; negative or
/// non-finite weights count as 0. The non-minimal solver of GNC
/// ([`super::gnc`]).
pub fn weighted_umeyama(
    src: &[Vector3<f64>],
    dst: &[Vector3<f64>],
    weights: &[f64],
    with_scale: bool,
) -> Result<Sim3, RegistrationError> {
    let n = src.len().min(dst.len()).min(weights.len());
    let w = |i: usize| {
        let v = weights[i];
        if v.is_finite() && v > 0.0 {
            v
        } else {
            0.0
        }
    };
    let positive = (0..n).filter(|&i| w(i) > 0.0).count();
    if positive < 3 {
        return Err(RegistrationError::TooFewPoints {
            needed: 3,
            got: positive,
        });
    }
    let total: f64 = (0..n).map(w).sum();
    let inv_w = 1.0 / total;
    let mut mu_x = Vector3::zeros();
    let mut mu_y = Vector3::zeros();
    for i in 0..n {
        mu_x += src[i] * w(i);
        mu_y += dst[i] * w(i);
    }
    mu_x *= inv_w;
    mu_y *= inv_w;
    let mut cov = Matrix3::zeros();
    let mut sigma_x = 0.0;
    for i in 0..n {
        let wi = w(i);
        if wi == 0.0 {
            continue;
        }
        let dx = src[i] - mu_x;
        let dy = dst[i] - mu_y;
        cov += dy * dx.transpose() * wi;
        sigma_x += dx.norm_squared() * wi;
    }
    cov *= inv_w;
    sigma_x *= inv_w;
    closed_form(cov, sigma_x, mu_x, mu_y, with_scale)
}

/// The SVD step shared by [`umeyama`] and [`weighted_umeyama`].
fn closed_form(
    cov: Matrix3<f64>,
    sigma_x: f64,
    mu_x: Vector3<f64>,
    mu_y: Vector3<f64>,
    with_scale: bool,
) -> Result<Sim3, RegistrationError> {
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

    /// A planar set (z = 0, a ground robot) is reported planar and its Sim3 is
    /// still recovered exactly: rank Σxy = 2 suffices (Umeyama 1991).
    #[test]
    fn planar_sets_are_reported_and_still_registered_exactly() {
        let src: Vec<Vector3<f64>> = (0..40)
            .map(|i| {
                let a = i as f64 * 0.3;
                Vector3::new(2.0 * a.cos() + 0.1 * a, a.sin(), 0.0)
            })
            .collect();
        let sh = shape(&src);
        assert_eq!(sh.kind, ShapeKind::Planar);
        assert!(sh.spreads[2] < 1e-12 && sh.spreads[1] > 0.1, "{sh:?}");
        let tf = Sim3::new(
            UnitQuaternion::from_euler_angles(0.7, -0.4, 2.5),
            Vector3::new(-1.0, 4.0, 0.5),
            2.5,
        );
        let dst: Vec<_> = src.iter().map(|p| tf.apply_point(p)).collect();
        assert_eq!(shape(&dst).kind, ShapeKind::Planar);
        let est = umeyama(&src, &dst, true).expect("planar is not degenerate");
        assert!(est.rotation.angle_to(&tf.rotation) < 1e-9);
        assert!((est.translation - tf.translation).norm() < 1e-9);
        assert!((est.scale - tf.scale).abs() < 1e-9);
    }

    #[test]
    fn shapes_of_lines_points_and_volumes() {
        let line: Vec<_> = (0..10)
            .map(|i| Vector3::new(1.0, 2.0, 3.0) * i as f64)
            .collect();
        assert_eq!(shape(&line).kind, ShapeKind::Collinear);
        assert_eq!(
            shape(&[Vector3::new(1.0, 1.0, 1.0); 5]).kind,
            ShapeKind::Coincident
        );
        assert_eq!(shape(&[]).kind, ShapeKind::Coincident);
        let cube: Vec<_> = (0..8)
            .map(|i| Vector3::new((i & 1) as f64, ((i >> 1) & 1) as f64, (i >> 2) as f64))
            .collect();
        let sh = shape(&cube);
        assert_eq!(sh.kind, ShapeKind::Volumetric);
        // Unit cube corners: every principal std is 0.5.
        assert!(sh.spreads.iter().all(|s| (s - 0.5).abs() < 1e-12), "{sh:?}");
    }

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
    fn weighted_umeyama_with_equal_weights_is_umeyama() {
        let tf = Sim3::new(
            UnitQuaternion::from_euler_angles(-0.9, 0.5, 1.3),
            Vector3::new(-2.0, 0.5, 7.0),
            3.1,
        );
        let src: Vec<Vector3<f64>> = (0..30)
            .map(|i| {
                let f = i as f64;
                Vector3::new((0.7 * f).sin(), f.cos() * 1.5, 0.1 * f)
            })
            .collect();
        // Noisy targets, so the fit is not exact and the comparison is real.
        let dst: Vec<Vector3<f64>> = src
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let f = i as f64;
                tf.apply_point(p)
                    + Vector3::new((3.1 * f).sin(), (1.7 * f).cos(), (2.3 * f).sin()) * 0.05
            })
            .collect();
        for with_scale in [true, false] {
            let a = umeyama(&src, &dst, with_scale).expect("fit");
            for w in [1.0, 0.37] {
                let b = weighted_umeyama(&src, &dst, &vec![w; src.len()], with_scale).expect("fit");
                assert!(a.rotation.angle_to(&b.rotation) < 1e-12);
                assert!((a.scale - b.scale).abs() < 1e-12);
                assert!((a.translation - b.translation).norm() < 1e-12);
            }
        }
        // Zero weights drop pairs: weighting a subset 1 and the rest 0 is the
        // subset's fit, and a wrecked pair of weight 0 does not matter.
        let mut bad = dst.clone();
        bad[3] += Vector3::new(50.0, 0.0, 0.0);
        let mut w = vec![1.0; src.len()];
        w[3] = 0.0;
        let sub: Vec<usize> = (0..src.len()).filter(|&i| i != 3).collect();
        let xs: Vec<_> = sub.iter().map(|&i| src[i]).collect();
        let ys: Vec<_> = sub.iter().map(|&i| dst[i]).collect();
        let a = umeyama(&xs, &ys, true).expect("fit");
        let b = weighted_umeyama(&src, &bad, &w, true).expect("fit");
        assert!(a.rotation.angle_to(&b.rotation) < 1e-12);
        assert!((a.scale - b.scale).abs() < 1e-12);
        assert!((a.translation - b.translation).norm() < 1e-12);
        assert!(matches!(
            weighted_umeyama(&src, &dst, &[1.0, 1.0, 0.0], true),
            Err(RegistrationError::TooFewPoints { got: 2, .. })
        ));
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

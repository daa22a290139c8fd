//! Scale estimators for Sim3 registration (the thesis's eq. 7.8 and 7.9).
//!
//! A monocular estimate is only known up to scale, so a Sim3 registration must
//! estimate `s` in `y ≈ s·R·x + t`. The rotation does not depend on the scale
//! (it comes from the SVD of the cross-covariance), so the two estimators below
//! share Umeyama's rotation and differ only in `s` (then `t = μy − s·R·μx`):
//!
//! - **a-priori radial ratio** (eq. 7.8, our reading): the ratio of the two
//!   point clouds' radial spreads about their centroids, computed *before* the
//!   rotation is known:
//!   `s = sqrt( Σ‖y_i − μy‖² / Σ‖x_i − μx‖² )`.
//!   This is Horn's (1987) *symmetric* scale: registering `y` onto `x` gives
//!   exactly `1/s`. Noise on either side inflates that side's spread, so the
//!   estimate is biased when the noise is large relative to the track's extent.
//! - **a-posteriori projection** (eq. 7.9, our reading): the least-squares scale
//!   once the rotation is known — the projection of the centred targets onto the
//!   rotated centred sources:
//!   `s = Σ (y_i − μy)·R(x_i − μx) / Σ‖x_i − μx‖²`.
//!   This equals Umeyama's (1991) `tr(DS)/σx²`, the scale evo uses.
//!
//! The thesis is not available here: these are the estimators that the names
//! denote in the registration literature, and the reading we document. Without
//! noise both return the true scale; [`ScaleEstimator::Projection`] is the
//! default (it is the least-squares optimum, and what evo and the TUM tools do).

use nalgebra::Vector3;

use super::umeyama::{umeyama, RegistrationError};
use super::Sim3;

/// How a Sim3 registration estimates its scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ScaleEstimator {
    /// Eq. 7.8: `sqrt(Σ‖y−μy‖² / Σ‖x−μx‖²)` (Horn's symmetric scale).
    RadialRatio,
    /// Eq. 7.9: `Σ(y−μy)·R(x−μx) / Σ‖x−μx‖²` (Umeyama's least-squares scale).
    #[default]
    Projection,
}

impl ScaleEstimator {
    /// The name used on the command line and in reports.
    pub fn name(&self) -> &'static str {
        match self {
            ScaleEstimator::RadialRatio => "radial-ratio",
            ScaleEstimator::Projection => "projection",
        }
    }
}

impl std::str::FromStr for ScaleEstimator {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "radial-ratio" | "radial" | "a-priori" => Ok(ScaleEstimator::RadialRatio),
            "projection" | "a-posteriori" | "umeyama" => Ok(ScaleEstimator::Projection),
            other => Err(format!(
                "unknown scale estimator '{other}': use radial-ratio or projection"
            )),
        }
    }
}

/// How to fit one closed-form registration: SE3 or Sim3, and which scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Fit {
    /// Estimate a scale (Sim3) or keep `s = 1` (SE3).
    pub with_scale: bool,
    /// The scale estimator when `with_scale`.
    pub scale: ScaleEstimator,
}

impl Default for Fit {
    fn default() -> Self {
        Fit::SIM3
    }
}

impl Fit {
    /// Sim3 with Umeyama's scale.
    pub const SIM3: Fit = Fit {
        with_scale: true,
        scale: ScaleEstimator::Projection,
    };
    /// SE3 (no scale).
    pub const SE3: Fit = Fit {
        with_scale: false,
        scale: ScaleEstimator::Projection,
    };

    /// Fit `dst ≈ s·R·src + t` on all pairs.
    pub fn fit(
        &self,
        src: &[Vector3<f64>],
        dst: &[Vector3<f64>],
    ) -> Result<Sim3, RegistrationError> {
        let tf = umeyama(src, dst, self.with_scale)?;
        if !self.with_scale || self.scale == ScaleEstimator::Projection {
            return Ok(tf);
        }
        let s = radial_ratio(src, dst)?;
        Ok(with_scale(src, dst, &tf, s))
    }

    /// Fit on the pairs at `indices` only.
    pub fn fit_subset(
        &self,
        src: &[Vector3<f64>],
        dst: &[Vector3<f64>],
        indices: &[usize],
    ) -> Result<Sim3, RegistrationError> {
        let xs: Vec<Vector3<f64>> = indices.iter().map(|&i| src[i]).collect();
        let ys: Vec<Vector3<f64>> = indices.iter().map(|&i| dst[i]).collect();
        self.fit(&xs, &ys)
    }
}

/// Eq. 7.8: `sqrt(Σ‖y−μy‖² / Σ‖x−μx‖²)` over the first `min(len)` pairs.
pub fn radial_ratio(src: &[Vector3<f64>], dst: &[Vector3<f64>]) -> Result<f64, RegistrationError> {
    let n = src.len().min(dst.len());
    if n < 2 {
        return Err(RegistrationError::TooFewPoints { needed: 2, got: n });
    }
    let (mx, my) = centroids(&src[..n], &dst[..n]);
    let sx: f64 = src[..n].iter().map(|x| (x - mx).norm_squared()).sum();
    let sy: f64 = dst[..n].iter().map(|y| (y - my).norm_squared()).sum();
    if sx <= f64::MIN_POSITIVE {
        return Err(RegistrationError::ZeroSpread);
    }
    Ok((sy / sx).sqrt())
}

/// Eq. 7.9 for a given rotation: `Σ(y−μy)·R(x−μx) / Σ‖x−μx‖²`.
pub fn projection_scale(
    src: &[Vector3<f64>],
    dst: &[Vector3<f64>],
    rotation: &nalgebra::UnitQuaternion<f64>,
) -> Result<f64, RegistrationError> {
    let n = src.len().min(dst.len());
    if n < 2 {
        return Err(RegistrationError::TooFewPoints { needed: 2, got: n });
    }
    let (mx, my) = centroids(&src[..n], &dst[..n]);
    let mut num = 0.0;
    let mut den = 0.0;
    for (x, y) in src[..n].iter().zip(&dst[..n]) {
        let dx = x - mx;
        num += (y - my).dot(&(rotation * dx));
        den += dx.norm_squared();
    }
    if den <= f64::MIN_POSITIVE {
        return Err(RegistrationError::ZeroSpread);
    }
    Ok(num / den)
}

/// Replace the scale of `tf` by `s` and re-derive `t = μy − s·R·μx`.
fn with_scale(src: &[Vector3<f64>], dst: &[Vector3<f64>], tf: &Sim3, s: f64) -> Sim3 {
    let n = src.len().min(dst.len());
    let (mx, my) = centroids(&src[..n], &dst[..n]);
    Sim3::new(tf.rotation, my - tf.rotation * mx * s, s)
}

fn centroids(src: &[Vector3<f64>], dst: &[Vector3<f64>]) -> (Vector3<f64>, Vector3<f64>) {
    let inv = 1.0 / src.len().max(1) as f64;
    (
        src.iter().sum::<Vector3<f64>>() * inv,
        dst.iter().sum::<Vector3<f64>>() * inv,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    fn cloud() -> Vec<Vector3<f64>> {
        (0..30)
            .map(|i| {
                let f = i as f64;
                Vector3::new(f.cos() * 3.0, (0.7 * f).sin(), 0.1 * f)
            })
            .collect()
    }

    #[test]
    fn both_estimators_recover_an_exact_scale() {
        let tf = Sim3::new(
            UnitQuaternion::from_euler_angles(0.2, -0.5, 2.5),
            Vector3::new(-4.0, 1.0, 9.0),
            3.25,
        );
        let x = cloud();
        let y: Vec<_> = x.iter().map(|p| tf.apply_point(p)).collect();
        for est in [ScaleEstimator::RadialRatio, ScaleEstimator::Projection] {
            let fit = Fit {
                with_scale: true,
                scale: est,
            };
            let got = fit.fit(&x, &y).expect("fit");
            assert!((got.scale - 3.25).abs() < 1e-12, "{est:?}: {}", got.scale);
            assert!((got.translation - tf.translation).norm() < 1e-11);
        }
        let p = projection_scale(&x, &y, &tf.rotation).expect("scale");
        assert!((p - 3.25).abs() < 1e-12);
    }

    #[test]
    fn radial_ratio_is_symmetric_and_projection_is_not() {
        // With noise, Horn's scale of y→x is exactly the reciprocal of x→y;
        // Umeyama's least-squares scale is not (it shrinks towards the noisier side).
        let x = cloud();
        let y: Vec<_> = x
            .iter()
            .enumerate()
            .map(|(i, p)| p * 2.0 + Vector3::new((i as f64 * 1.3).sin(), 0.0, 0.3) * 0.4)
            .collect();
        let a = radial_ratio(&x, &y).expect("ratio");
        let b = radial_ratio(&y, &x).expect("ratio");
        assert!((a * b - 1.0).abs() < 1e-12);
        let fa = Fit::SIM3.fit(&x, &y).expect("fit").scale;
        let fb = Fit::SIM3.fit(&y, &x).expect("fit").scale;
        assert!((fa * fb - 1.0).abs() > 1e-3, "{fa} {fb}");
        // The projection never exceeds the radial ratio (Cauchy–Schwarz).
        assert!(fa <= a + 1e-12);
    }

    #[test]
    fn zero_spread_is_an_error() {
        let x = vec![Vector3::new(1.0, 1.0, 1.0); 5];
        assert_eq!(radial_ratio(&x, &x), Err(RegistrationError::ZeroSpread));
    }
}

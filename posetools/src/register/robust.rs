//! Outlier pre-filter and filtered least squares (the thesis's LS* and LS**).
//!
//! A least-squares registration (LS, [`super::scale::Fit`]) is pulled by every
//! pair, so a few gross outliers — a SLAM system that jumped, a relocalisation
//! in the wrong place — wreck it. The thesis's first remedy is a *pre-filter*:
//!
//! 1. fit LS on the current set of pairs;
//! 2. compute each pair's residual vector `r_i = y_i − (s·R·x_i + t)`;
//! 3. turn the residuals into distances: **Mahalanobis**
//!    `d_i = sqrt((r_i − r̄)ᵀ C⁺ (r_i − r̄))` with `r̄` and `C` the mean and
//!    covariance (1/(n−1)) of the residuals of the current set (`C⁺`: the
//!    pseudo-inverse, so a planar or exact residual cloud does not blow up), or
//!    **Euclidean** `d_i = ‖r_i‖`;
//! 4. drop the pairs beyond Tukey's upper interquartile fence
//!    `d_i > Q3 + k·(Q3 − Q1)`, `k = 1.5` (inner fence, "outliers") or
//!    `k = 3` (outer fence, "far outliers"); quartiles by linear interpolation
//!    (numpy's default). Only the upper fence matters: distances are ≥ 0 and a
//!    pair that fits too well is no outlier.
//!
//! **LS\*** is one pass of this (filter, then refit on the survivors);
//! **LS\*\*** iterates the pass on the survivors until no pair is dropped (or a
//! round limit is hit). The filter never shrinks the set below
//! [`MIN_KEEP`] pairs: it then stops and keeps the previous set.
//!
//! Our reading of the thesis (not available here): the filter works on the LS
//! residuals rather than on raw positions, because the residuals are what an
//! outlier disturbs; Mahalanobis rather than Euclidean because the residual
//! cloud of a scaled, noisy estimate is anisotropic. Its known weakness, which
//! the registration study shows: with many outliers the LS fit and the
//! covariance are so distorted that the outliers mask each other.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use super::scale::Fit;
use super::umeyama::RegistrationError;
use super::Sim3;

/// The filter never keeps fewer pairs than this (a Sim3 needs 3 non-collinear).
pub const MIN_KEEP: usize = 4;

/// Tukey's inner fence factor.
pub const INNER_FENCE: f64 = 1.5;
/// Tukey's outer fence factor.
pub const OUTER_FENCE: f64 = 3.0;

/// How a residual vector becomes a scalar distance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Distance {
    /// Mahalanobis distance w.r.t. the residuals' own mean and covariance.
    Mahalanobis,
    /// Plain Euclidean norm of the residual.
    Euclidean,
}

/// The interquartile outlier filter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutlierFilter {
    pub distance: Distance,
    /// Fence factor `k` in `Q3 + k·IQR` (1.5 or 3 in the thesis).
    pub fence: f64,
}

impl Default for OutlierFilter {
    fn default() -> Self {
        OutlierFilter {
            distance: Distance::Mahalanobis,
            fence: INNER_FENCE,
        }
    }
}

impl OutlierFilter {
    /// The distances of the residual vectors (Mahalanobis or Euclidean).
    pub fn distances(&self, residuals: &[Vector3<f64>]) -> Vec<f64> {
        match self.distance {
            Distance::Euclidean => residuals.iter().map(|r| r.norm()).collect(),
            Distance::Mahalanobis => mahalanobis(residuals),
        }
    }

    /// Which residuals lie inside the fence (`true` = keep).
    pub fn keep_mask(&self, residuals: &[Vector3<f64>]) -> Vec<bool> {
        let d = self.distances(residuals);
        let fence = upper_fence(&d, self.fence);
        d.iter().map(|&x| x <= fence).collect()
    }
}

/// Tukey's upper fence `Q3 + k·(Q3 − Q1)` of a series (quartiles by linear
/// interpolation between order statistics, numpy's default). `+∞` when empty.
pub fn upper_fence(values: &[f64], k: f64) -> f64 {
    if values.is_empty() {
        return f64::INFINITY;
    }
    let mut v = values.to_vec();
    v.sort_by(|a, b| a.total_cmp(b));
    let q1 = quantile_sorted(&v, 0.25);
    let q3 = quantile_sorted(&v, 0.75);
    q3 + k * (q3 - q1)
}

/// The `q`-quantile (0..=1) of sorted values, linear interpolation (numpy's
/// `method="linear"`). NaN for an empty slice.
pub fn quantile_sorted(sorted: &[f64], q: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        1 => sorted[0],
        n => {
            let pos = q.clamp(0.0, 1.0) * (n - 1) as f64;
            let lo = pos.floor() as usize;
            let hi = (lo + 1).min(n - 1);
            let frac = pos - lo as f64;
            sorted[lo] + (sorted[hi] - sorted[lo]) * frac
        }
    }
}

/// Mahalanobis distances of vectors w.r.t. their own mean and covariance.
///
/// The covariance is inverted through its eigen-decomposition, dropping
/// directions whose variance is below `1e-12` of the largest (pseudo-inverse):
/// residuals of a noise-free fit, or of a planar track, have a singular
/// covariance and must not produce infinities.
pub fn mahalanobis(v: &[Vector3<f64>]) -> Vec<f64> {
    let n = v.len();
    if n < 2 {
        return vec![0.0; n];
    }
    let mean = v.iter().sum::<Vector3<f64>>() / n as f64;
    let mut cov = Matrix3::zeros();
    for r in v {
        let d = r - mean;
        cov += d * d.transpose();
    }
    cov /= (n - 1) as f64;
    // Fast path: a well-conditioned covariance is inverted through its Cholesky
    // factor, d² = ‖L⁻¹(r − r̄)‖² — the same value as the eigen form below.
    if let Some(chol) = cov.cholesky() {
        let l = chol.l();
        let diag = [l[(0, 0)], l[(1, 1)], l[(2, 2)]];
        let (lo, hi) = diag
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
        if lo > 1e-5 * hi {
            return v
                .iter()
                .map(|r| {
                    let d = r - mean;
                    // Forward substitution L·z = d.
                    let z0 = d.x / l[(0, 0)];
                    let z1 = (d.y - l[(1, 0)] * z0) / l[(1, 1)];
                    let z2 = (d.z - l[(2, 0)] * z0 - l[(2, 1)] * z1) / l[(2, 2)];
                    (z0 * z0 + z1 * z1 + z2 * z2).sqrt()
                })
                .collect();
        }
    }
    let eig = SymmetricEigen::new(cov);
    let lmax = eig.eigenvalues.iter().cloned().fold(0.0_f64, f64::max);
    if lmax <= f64::MIN_POSITIVE {
        return vec![0.0; n];
    }
    let axes: Vec<(Vector3<f64>, f64)> = (0..3)
        .filter(|&k| eig.eigenvalues[k] > 1e-12 * lmax)
        .map(|k| (eig.eigenvectors.column(k).into_owned(), eig.eigenvalues[k]))
        .collect();
    v.iter()
        .map(|r| {
            let d = r - mean;
            axes.iter()
                .map(|(axis, lambda)| axis.dot(&d).powi(2) / lambda)
                .sum::<f64>()
                .sqrt()
        })
        .collect()
}

/// Residual vectors `y_i − T(x_i)` of the pairs at `indices`.
pub fn residual_vectors(
    tf: &Sim3,
    src: &[Vector3<f64>],
    dst: &[Vector3<f64>],
    indices: &[usize],
) -> Vec<Vector3<f64>> {
    indices
        .iter()
        .map(|&i| dst[i] - tf.apply_point(&src[i]))
        .collect()
}

/// Residual norms `‖y_i − T(x_i)‖` of all pairs.
pub fn residual_norms(tf: &Sim3, src: &[Vector3<f64>], dst: &[Vector3<f64>]) -> Vec<f64> {
    let m = tf.rotation_matrix() * tf.scale;
    src.iter()
        .zip(dst)
        .map(|(x, y)| (y - (m * x + tf.translation)).norm())
        .collect()
}

/// The outcome of a (robust) registration.
#[derive(Debug, Clone, PartialEq)]
pub struct Registration {
    /// The transform mapping estimate onto ground truth.
    pub transform: Sim3,
    /// Indices of the pairs the final fit used, ascending.
    pub inliers: Vec<usize>,
    /// Filter rounds (LS*/LS**) or RANSAC iterations run (0 for plain LS).
    pub iterations: usize,
    /// The RANSAC inlier threshold in metres, when there was one.
    pub threshold: Option<f64>,
}

/// Plain least squares on all pairs, as a [`Registration`].
pub fn least_squares(
    src: &[Vector3<f64>],
    dst: &[Vector3<f64>],
    fit: &Fit,
) -> Result<Registration, RegistrationError> {
    check_lengths(src, dst)?;
    let transform = fit.fit(src, dst)?;
    Ok(Registration {
        transform,
        inliers: (0..src.len()).collect(),
        iterations: 0,
        threshold: None,
    })
}

/// LS followed by up to `max_rounds` filter passes (1 = LS*, more = LS**),
/// starting from the pairs at `start` (all pairs when `None`).
pub fn filtered_least_squares(
    src: &[Vector3<f64>],
    dst: &[Vector3<f64>],
    fit: &Fit,
    filter: &OutlierFilter,
    max_rounds: usize,
    start: Option<&[usize]>,
) -> Result<Registration, RegistrationError> {
    check_lengths(src, dst)?;
    let mut set: Vec<usize> = match start {
        Some(s) => s.to_vec(),
        None => (0..src.len()).collect(),
    };
    let mut tf = fit.fit_subset(src, dst, &set)?;
    let mut rounds = 0;
    while rounds < max_rounds {
        let res = residual_vectors(&tf, src, dst, &set);
        let keep = filter.keep_mask(&res);
        let next: Vec<usize> = set
            .iter()
            .zip(&keep)
            .filter(|(_, &k)| k)
            .map(|(&i, _)| i)
            .collect();
        if next.len() == set.len() || next.len() < MIN_KEEP {
            break;
        }
        // A survivor set can be degenerate (e.g. collinear) even when the whole
        // was not: then keep the last good fit rather than fail.
        match fit.fit_subset(src, dst, &next) {
            Ok(t) => {
                tf = t;
                set = next;
                rounds += 1;
            }
            Err(_) => break,
        }
    }
    Ok(Registration {
        transform: tf,
        inliers: set,
        iterations: rounds,
        threshold: None,
    })
}

pub(crate) fn check_lengths(
    src: &[Vector3<f64>],
    dst: &[Vector3<f64>],
) -> Result<(), RegistrationError> {
    if src.len() != dst.len() {
        // Callers pass matched pairs; unequal lengths are a programming error
        // upstream, reported as too few pairs rather than silently truncated.
        return Err(RegistrationError::TooFewPoints {
            needed: src.len().max(dst.len()),
            got: src.len().min(dst.len()),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    #[test]
    fn quantiles_match_numpy_linear() {
        let v = [1.0, 2.0, 3.0, 4.0, 10.0];
        assert_eq!(quantile_sorted(&v, 0.25), 2.0);
        assert_eq!(quantile_sorted(&v, 0.75), 4.0);
        // numpy.percentile([1,2,3,4], 25) == 1.75
        assert!((quantile_sorted(&[1.0, 2.0, 3.0, 4.0], 0.25) - 1.75).abs() < 1e-15);
        // Fence of [1,2,3,4,10] with k=1.5: 4 + 1.5·2 = 7 → 10 is out.
        assert_eq!(upper_fence(&v, 1.5), 7.0);
        assert_eq!(upper_fence(&v, 3.0), 10.0);
    }

    #[test]
    fn mahalanobis_of_an_axis_aligned_cloud() {
        // Four points at ±2 on x and ±1 on y: mean 0, var_x = 8/3, var_y = 2/3.
        let v = [
            Vector3::new(2.0, 0.0, 0.0),
            Vector3::new(-2.0, 0.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
            Vector3::new(0.0, -1.0, 0.0),
        ];
        let d = mahalanobis(&v);
        // d² = 4 / (8/3) = 1.5 for all four (planar: z is dropped, no inf).
        for x in d {
            assert!((x - 1.5f64.sqrt()).abs() < 1e-12, "{x}");
        }
    }

    fn spiral(n: usize) -> Vec<Vector3<f64>> {
        (0..n)
            .map(|i| {
                let f = i as f64 * 0.2;
                Vector3::new(
                    f.cos() * 2.0,
                    f.sin() * 2.0,
                    0.05 * f + (3.0 * f).sin() * 0.3,
                )
            })
            .collect()
    }

    #[test]
    fn ls_star_removes_gross_outliers_that_break_ls() {
        let truth = Sim3::new(
            UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
            Vector3::new(1.0, 2.0, 3.0),
            1.5,
        );
        let x = spiral(60);
        let mut y: Vec<_> = x.iter().map(|p| truth.apply_point(p)).collect();
        for (k, i) in [5usize, 17, 33].iter().enumerate() {
            y[*i] += Vector3::new(4.0, -3.0 + k as f64, 5.0);
        }
        let ls = least_squares(&x, &y, &Fit::SIM3).expect("ls");
        assert!((ls.transform.translation - truth.translation).norm() > 0.05);
        let star = filtered_least_squares(&x, &y, &Fit::SIM3, &OutlierFilter::default(), 1, None)
            .expect("ls*");
        for i in [5usize, 17, 33] {
            assert!(!star.inliers.contains(&i), "outlier {i} kept");
        }
        let iterated =
            filtered_least_squares(&x, &y, &Fit::SIM3, &OutlierFilter::default(), 50, None)
                .expect("ls**");
        assert!((iterated.transform.translation - truth.translation).norm() < 1e-9);
        assert!((iterated.transform.scale - truth.scale).abs() < 1e-9);
        assert!(iterated.inliers.len() >= MIN_KEEP);
    }

    #[test]
    fn mahalanobis_fast_path_agrees_with_the_eigen_form() {
        // An anisotropic, correlated cloud: compare with d² = Σ (vᵀd)²/λ.
        let v: Vec<Vector3<f64>> = (0..40)
            .map(|i| {
                let f = i as f64;
                Vector3::new(
                    (f * 1.3).sin() * 3.0,
                    (f * 0.7).cos() + 0.5 * (f * 1.3).sin(),
                    (f * 2.9).sin() * 0.2,
                )
            })
            .collect();
        let fast = mahalanobis(&v);
        let mean = v.iter().sum::<Vector3<f64>>() / v.len() as f64;
        let mut cov = Matrix3::zeros();
        for r in &v {
            cov += (r - mean) * (r - mean).transpose();
        }
        cov /= (v.len() - 1) as f64;
        let inv = cov.try_inverse().expect("invertible");
        for (r, d) in v.iter().zip(&fast) {
            let e = r - mean;
            let want = (e.transpose() * inv * e)[(0, 0)].sqrt();
            assert!((d - want).abs() < 1e-9 * (1.0 + want), "{d} vs {want}");
        }
    }

    #[test]
    fn euclidean_filter_uses_plain_norms() {
        let f = OutlierFilter {
            distance: Distance::Euclidean,
            fence: OUTER_FENCE,
        };
        let r = [
            Vector3::new(0.1, 0.0, 0.0),
            Vector3::new(0.0, 0.2, 0.0),
            Vector3::new(0.0, 0.0, 0.3),
            Vector3::new(0.4, 0.0, 0.0),
            Vector3::new(0.0, 9.0, 0.0),
        ];
        // Q1 = 0.2, Q3 = 0.4, fence = 0.4 + 3·0.2 = 1.0.
        assert_eq!(f.keep_mask(&r), vec![true, true, true, true, false]);
    }
}

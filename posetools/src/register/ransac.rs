//! RANSAC registration assembled from three functions (the thesis, ch. 7).
//!
//! The thesis builds every RANSAC variant from three interchangeable functions:
//!
//! - **inference** — a model from a minimal sample: here Umeyama's closed form
//!   ([`super::scale::Fit`]) on `m = 4` pairs drawn without replacement.
//!   Degenerate samples (coincident or nearly collinear estimate positions,
//!   where the rotation is not determined) are skipped, not fitted: see
//!   [`sample_is_degenerate`].
//! - **comparison** — the residual of every pair under a model:
//!   `d_i = ‖y_i − (s·R·x_i + t)‖` (metres, ground-truth frame).
//! - **fitness** — a score of the residual series, higher is better:
//!   - (7.13) *inlier count*: `#{ d_i ≤ τ }`, ties broken by the smaller sum of
//!     squared inlier residuals (classic RANSAC);
//!   - (7.14) *truncated error*: `−Σ min(d_i, τ)²` (MSAC's truncated quadratic);
//!   - (7.16) *exponential*: `Σ_{d_i ≤ τ₂} exp(−d_i² / (2τ²))`, a Gaussian
//!     kernel of width τ with its support cut at τ₂ (a soft consensus);
//!   - (7.17) *double threshold*: `−Σ min(d_i, τ₂)²` scored with the wide
//!     threshold τ₂ while the consensus set is `d_i ≤ τ` (the narrow one).
//!
//! The threshold τ is **fixed** (e.g. 5 cm) or **adaptive**: a percentile of the
//! residuals of the plain least-squares fit on all pairs (e.g. the 25th), floored
//! at `1e-9 ×` the ground truth's RMS spread so that a noise-free problem does not
//! get a threshold below rounding error.
//!
//! The number of iterations follows the classic bound
//! `N = log(1 − p) / log(1 − (1 − ν)^m)`, `p` the confidence (0.99), `ν` the
//! outlier fraction, re-estimated from the best consensus set so far (adaptive
//! RANSAC, Hartley & Zisserman alg. 4.5), clamped to `[min, max]` iterations.
//!
//! After the loop the best model's consensus set (`d_i ≤ τ`) is refitted by
//! least squares, re-evaluated and refitted again while the fitness improves
//! (at most [`REFINE_ROUNDS`] times). The **starred** variants (gRANSAC\*,
//! gRANSAC²\*) then pass that consensus set through the LS\* pre-filter
//! ([`super::robust`]) before the final fit: RANSAC finds the bulk of the
//! inliers, the interquartile fence trims the outliers a generous adaptive
//! threshold let in. This is our reading of the thesis's star, which is not
//! available here: the same star as LS*.
//!
//! Every run is deterministic for a given seed (ChaCha8).

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::robust::{
    filtered_least_squares, quantile_sorted, residual_norms, OutlierFilter, Registration,
};
use super::scale::{Fit, ScaleEstimator};
use super::umeyama::{RegistrationError, DEGENERACY_TOL};
use super::Sim3;

/// The thesis's minimal sample size.
pub const SAMPLE_SIZE: usize = 4;
/// Refit rounds after the loop.
pub const REFINE_ROUNDS: usize = 3;

/// A residual threshold: fixed in metres, or a percentile of the LS residuals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Threshold {
    /// A fixed distance in metres.
    Fixed(f64),
    /// The given percentile (0..=100) of the residual norms of the plain LS fit.
    Adaptive { percentile: f64 },
}

impl Threshold {
    /// The threshold in metres, given the sorted LS residual norms and a floor.
    fn resolve(&self, ls_sorted: &[f64], floor: f64) -> f64 {
        match *self {
            Threshold::Fixed(t) => t,
            Threshold::Adaptive { percentile } => {
                quantile_sorted(ls_sorted, percentile / 100.0).max(floor)
            }
        }
    }
}

/// The fitness function (higher is better).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fitness {
    /// Eq. 7.13: number of residuals `≤ τ`.
    InlierCount,
    /// Eq. 7.14: `−Σ min(d, τ)²`.
    TruncatedSquared,
    /// Eq. 7.16: `Σ_{d ≤ cut} exp(−d²/(2τ²))`.
    Exponential { cut: Threshold },
    /// Eq. 7.17: `−Σ min(d, outer)²`, consensus set `d ≤ τ`.
    DoubleThreshold { outer: Threshold },
}

/// Fitness with its thresholds resolved to metres.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ResolvedFitness {
    kind: Fitness,
    tau: f64,
    outer: f64,
}

impl ResolvedFitness {
    /// `(score, tie-breaker)`, both higher-is-better, and the consensus size.
    fn score(&self, d: &[f64]) -> (f64, f64, usize) {
        let tau = self.tau;
        let mut inliers = 0usize;
        let mut sse_in = 0.0;
        let mut score = 0.0;
        match self.kind {
            Fitness::InlierCount => {
                for &x in d {
                    if x <= tau {
                        inliers += 1;
                        sse_in += x * x;
                    }
                }
                score = inliers as f64;
            }
            Fitness::TruncatedSquared => {
                for &x in d {
                    if x <= tau {
                        inliers += 1;
                        sse_in += x * x;
                    }
                    let t = x.min(tau);
                    score -= t * t;
                }
            }
            Fitness::Exponential { .. } => {
                let k = 1.0 / (2.0 * tau * tau);
                for &x in d {
                    if x <= tau {
                        inliers += 1;
                        sse_in += x * x;
                    }
                    if x <= self.outer {
                        score += (-x * x * k).exp();
                    }
                }
            }
            Fitness::DoubleThreshold { .. } => {
                for &x in d {
                    if x <= tau {
                        inliers += 1;
                        sse_in += x * x;
                    }
                    let t = x.min(self.outer);
                    score -= t * t;
                }
            }
        }
        (score, -sse_in, inliers)
    }
}

/// A RANSAC variant: fitness, threshold, refinement, iteration bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RansacConfig {
    pub fitness: Fitness,
    /// The (inner) threshold τ.
    pub threshold: Threshold,
    /// The LS* filter applied to the final consensus set (the starred variants).
    pub star: Option<OutlierFilter>,
    /// Confidence `p` of the iteration bound.
    pub confidence: f64,
    pub min_iterations: usize,
    pub max_iterations: usize,
}

impl RansacConfig {
    /// A config with the defaults used by the presets (p = 0.99, 20…2000 iterations).
    pub fn new(fitness: Fitness, threshold: Threshold) -> Self {
        RansacConfig {
            fitness,
            threshold,
            star: None,
            confidence: 0.99,
            min_iterations: 20,
            max_iterations: 2000,
        }
    }

    /// The same config with the LS* filter on the consensus set.
    pub fn starred(mut self, filter: OutlierFilter) -> Self {
        self.star = Some(filter);
        self
    }

    /// Register `src` (estimate) onto `dst` (ground truth) with this RANSAC.
    pub fn register(
        &self,
        src: &[Vector3<f64>],
        dst: &[Vector3<f64>],
        fit: &Fit,
        seed: u64,
    ) -> Result<Registration, RegistrationError> {
        super::robust::check_lengths(src, dst)?;
        let n = src.len();
        if n < SAMPLE_SIZE {
            return Err(RegistrationError::TooFewPoints {
                needed: SAMPLE_SIZE,
                got: n,
            });
        }
        // Resolve thresholds. The LS residuals are needed only when adaptive,
        // but the LS fit also tells us early whether the whole set is degenerate.
        let ls = fit.fit(src, dst)?;
        let mut ls_res = residual_norms(&ls, src, dst);
        ls_res.sort_by(|a, b| a.total_cmp(b));
        let floor = 1e-9 * rms_spread(dst).max(f64::MIN_POSITIVE);
        let tau = self.threshold.resolve(&ls_res, floor);
        let outer = match self.fitness {
            Fitness::Exponential { cut } => cut.resolve(&ls_res, floor),
            Fitness::DoubleThreshold { outer } => outer.resolve(&ls_res, floor),
            _ => tau,
        };
        let fitness = ResolvedFitness {
            kind: self.fitness,
            tau,
            outer,
        };

        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut residuals = vec![0.0; n];
        let mut best: Option<(Sim3, (f64, f64))> = None;
        let mut needed = self.max_iterations;
        let mut iterations = 0;
        let mut sample_src = [Vector3::zeros(); SAMPLE_SIZE];
        let mut sample_dst = [Vector3::zeros(); SAMPLE_SIZE];
        while iterations < needed.max(self.min_iterations).min(self.max_iterations) {
            iterations += 1;
            // Inference.
            let idx = draw_distinct(&mut rng, n);
            for (k, &i) in idx.iter().enumerate() {
                sample_src[k] = src[i];
                sample_dst[k] = dst[i];
            }
            if sample_is_degenerate(&sample_src) {
                continue;
            }
            let Some(model) = minimal_fit(&sample_src, &sample_dst, fit) else {
                continue;
            };
            if !model.scale.is_finite() || model.scale <= 0.0 {
                continue;
            }
            // Comparison.
            compare(&model, src, dst, &mut residuals);
            // Fitness.
            let (score, tie, inliers) = fitness.score(&residuals);
            let better = match &best {
                None => true,
                Some((_, b)) => (score, tie) > *b,
            };
            if better {
                best = Some((model, (score, tie)));
                needed = iterations_needed(
                    inliers as f64 / n as f64,
                    SAMPLE_SIZE,
                    self.confidence,
                    self.max_iterations,
                );
            }
        }
        let Some((mut model, mut best_score)) = best else {
            return Err(RegistrationError::Degenerate {
                shape: "degenerate in every minimal sample (collinear or coincident)",
                singular_values: [0.0; 3],
            });
        };

        // Refinement: LS on the consensus set while the fitness improves.
        compare(&model, src, dst, &mut residuals);
        let mut consensus = consensus_set(&residuals, tau);
        for _ in 0..REFINE_ROUNDS {
            if consensus.len() < SAMPLE_SIZE {
                break;
            }
            let Ok(refined) = fit.fit_subset(src, dst, &consensus) else {
                break;
            };
            compare(&refined, src, dst, &mut residuals);
            let (score, tie, _) = fitness.score(&residuals);
            if (score, tie) < best_score {
                break;
            }
            let next = consensus_set(&residuals, tau);
            let stable = next == consensus;
            model = refined;
            best_score = (score, tie);
            if next.len() >= SAMPLE_SIZE {
                consensus = next;
            }
            if stable {
                break;
            }
        }
        if consensus.len() < SAMPLE_SIZE {
            // The threshold is so tight that not even the sample agrees with
            // its own model: keep the model, report the (tiny) set it explains.
            compare(&model, src, dst, &mut residuals);
            consensus = consensus_set(&residuals, tau);
        }
        let mut out = Registration {
            transform: model,
            inliers: consensus,
            iterations,
            threshold: Some(tau),
        };
        if let Some(filter) = &self.star {
            if out.inliers.len() >= SAMPLE_SIZE {
                if let Ok(r) = filtered_least_squares(src, dst, fit, filter, 1, Some(&out.inliers))
                {
                    out.transform = r.transform;
                    out.inliers = r.inliers;
                }
            }
        }
        Ok(out)
    }
}

/// `N = log(1 − p) / log(1 − w^m)` for an inlier ratio `w`, clamped to `max`.
pub fn iterations_needed(inlier_ratio: f64, m: usize, confidence: f64, max: usize) -> usize {
    let good = inlier_ratio.clamp(0.0, 1.0).powi(m as i32);
    if good >= 1.0 {
        return 0;
    }
    if good <= 0.0 {
        return max;
    }
    let n = (1.0 - confidence).ln() / (1.0 - good).ln();
    if !n.is_finite() || n >= max as f64 {
        max
    } else {
        n.ceil().max(0.0) as usize
    }
}

/// A minimal sample whose estimate positions are coincident or nearly collinear
/// determines no rotation. With `a, b, c` the offsets of points 1–3 from point
/// 0, the sample is degenerate when the largest of `‖a×b‖, ‖a×c‖, ‖b×c‖` (twice
/// the largest triangle with a corner at point 0) is below `1e-6` of the
/// largest squared offset — the sine of every angle the points span is below
/// 1e-6 — or when all offsets vanish.
pub fn sample_is_degenerate(points: &[Vector3<f64>]) -> bool {
    let Some((p0, rest)) = points.split_first() else {
        return true;
    };
    let offsets: Vec<Vector3<f64>> = rest.iter().map(|p| p - p0).collect();
    let extent = offsets.iter().map(|v| v.norm_squared()).fold(0.0, f64::max);
    if extent <= f64::MIN_POSITIVE {
        return true;
    }
    let mut area: f64 = 0.0;
    for (i, a) in offsets.iter().enumerate() {
        for b in &offsets[i + 1..] {
            area = area.max(a.cross(b).norm());
        }
    }
    area <= 1e-6 * extent
}

/// The inference function: Umeyama's closed form on one minimal sample —
/// the same formula as [`super::umeyama::umeyama`] (and the same degeneracy
/// test), with the rotation converted to a quaternion directly (Shepperd's
/// method on the SVD-built, orthonormal `R`) instead of nalgebra's iterative
/// `from_matrix`, which dominated the registration study's run time.
/// `None` for a degenerate sample.
pub fn minimal_fit(src: &[Vector3<f64>], dst: &[Vector3<f64>], fit: &Fit) -> Option<Sim3> {
    let n = src.len().min(dst.len());
    if n < 3 {
        return None;
    }
    let inv_n = 1.0 / n as f64;
    let mu_x = src[..n].iter().sum::<Vector3<f64>>() * inv_n;
    let mu_y = dst[..n].iter().sum::<Vector3<f64>>() * inv_n;
    let mut cov = Matrix3::zeros();
    let mut sigma_x = 0.0;
    let mut sigma_y = 0.0;
    for (x, y) in src[..n].iter().zip(&dst[..n]) {
        let dx = x - mu_x;
        let dy = y - mu_y;
        cov += dy * dx.transpose();
        sigma_x += dx.norm_squared();
        sigma_y += dy.norm_squared();
    }
    cov *= inv_n;
    sigma_x *= inv_n;
    sigma_y *= inv_n;
    if sigma_x <= f64::MIN_POSITIVE {
        return None;
    }
    let svd = cov.svd(true, true);
    let (u, v_t) = (svd.u?, svd.v_t?);
    let d = svd.singular_values;
    let mut sorted = [d[0], d[1], d[2]];
    sorted.sort_by(|a, b| b.total_cmp(a));
    if sorted[0] <= 0.0 || sorted[1] <= DEGENERACY_TOL * sorted[0] {
        return None;
    }
    let imin = (0..3).min_by(|&a, &b| d[a].total_cmp(&d[b])).unwrap_or(2);
    let mut s_diag = Vector3::new(1.0, 1.0, 1.0);
    if u.determinant() * v_t.determinant() < 0.0 {
        s_diag[imin] = -1.0;
    }
    let r = u * Matrix3::from_diagonal(&s_diag) * v_t;
    let scale = if !fit.with_scale {
        1.0
    } else {
        match fit.scale {
            ScaleEstimator::Projection => d.dot(&s_diag) / sigma_x,
            ScaleEstimator::RadialRatio => (sigma_y / sigma_x).sqrt(),
        }
    };
    let t = mu_y - r * mu_x * scale;
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    Some(Sim3::new(rot, t, scale))
}

/// Draw [`SAMPLE_SIZE`] distinct indices below `n` (`n ≥ SAMPLE_SIZE`), by
/// rejection: cheaper than a general sampler for 4 of ~100, no allocation.
fn draw_distinct(rng: &mut ChaCha8Rng, n: usize) -> [usize; SAMPLE_SIZE] {
    let mut out = [0usize; SAMPLE_SIZE];
    let mut k = 0;
    while k < SAMPLE_SIZE {
        let i = rng.random_range(0..n);
        if !out[..k].contains(&i) {
            out[k] = i;
            k += 1;
        }
    }
    out
}

/// The comparison function: `d_i = ‖y_i − T(x_i)‖` into `out`.
fn compare(model: &Sim3, src: &[Vector3<f64>], dst: &[Vector3<f64>], out: &mut [f64]) {
    let m = model.rotation_matrix() * model.scale;
    let t = model.translation;
    for ((o, x), y) in out.iter_mut().zip(src).zip(dst) {
        *o = (y - (m * x + t)).norm();
    }
}

fn consensus_set(residuals: &[f64], tau: f64) -> Vec<usize> {
    residuals
        .iter()
        .enumerate()
        .filter(|(_, &d)| d <= tau)
        .map(|(i, _)| i)
        .collect()
}

fn rms_spread(points: &[Vector3<f64>]) -> f64 {
    let n = points.len().max(1) as f64;
    let mean = points.iter().sum::<Vector3<f64>>() / n;
    (points
        .iter()
        .map(|p| (p - mean).norm_squared())
        .sum::<f64>()
        / n)
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    #[test]
    fn iteration_bound_matches_the_formula() {
        // w = 0.5, m = 4, p = 0.99: log(0.01)/log(1 − 1/16) = 71.36 → 72.
        assert_eq!(iterations_needed(0.5, 4, 0.99, 10_000), 72);
        assert_eq!(iterations_needed(1.0, 4, 0.99, 10_000), 0);
        assert_eq!(iterations_needed(0.0, 4, 0.99, 500), 500);
        assert_eq!(iterations_needed(0.05, 4, 0.99, 2000), 2000);
    }

    #[test]
    fn minimal_fit_matches_the_shared_closed_form() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..200 {
            let x: Vec<Vector3<f64>> = (0..4)
                .map(|_| Vector3::new(rng.random(), rng.random(), rng.random()))
                .collect();
            let y: Vec<Vector3<f64>> = (0..4)
                .map(|_| Vector3::new(rng.random(), rng.random(), rng.random()) * 3.0)
                .collect();
            for fit in [
                Fit::SIM3,
                Fit::SE3,
                Fit {
                    with_scale: true,
                    scale: ScaleEstimator::RadialRatio,
                },
            ] {
                let a = minimal_fit(&x, &y, &fit).expect("fast");
                let b = fit.fit(&x, &y).expect("shared");
                assert!(a.rotation.angle_to(&b.rotation) < 1e-9);
                assert!((a.scale - b.scale).abs() < 1e-12);
                assert!((a.translation - b.translation).norm() < 1e-9);
            }
        }
        let line: Vec<_> = (0..4).map(|i| Vector3::new(i as f64, 0.0, 0.0)).collect();
        assert!(minimal_fit(&line, &line, &Fit::SIM3).is_none());
    }

    #[test]
    fn collinear_samples_are_degenerate() {
        let line: Vec<_> = (0..4)
            .map(|i| Vector3::new(i as f64, 2.0 * i as f64, 0.0))
            .collect();
        assert!(sample_is_degenerate(&line));
        let same = vec![Vector3::new(1.0, 1.0, 1.0); 4];
        assert!(sample_is_degenerate(&same));
        let mut bent = line.clone();
        bent[3].z = 0.1;
        assert!(!sample_is_degenerate(&bent));
    }

    fn problem(outliers: &[usize]) -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>, Sim3) {
        let truth = Sim3::new(
            UnitQuaternion::from_euler_angles(-0.4, 0.9, 2.0),
            Vector3::new(5.0, -1.0, 0.5),
            0.6,
        );
        let x: Vec<_> = (0..80)
            .map(|i| {
                let f = i as f64 * 0.13;
                Vector3::new(f.cos() * 3.0, (1.7 * f).sin(), 0.2 * f)
            })
            .collect();
        let mut y: Vec<_> = x.iter().map(|p| truth.apply_point(p)).collect();
        for (k, &i) in outliers.iter().enumerate() {
            let a = k as f64 * 2.1;
            y[i] += Vector3::new(a.cos(), a.sin(), 0.5).normalize() * (2.0 + k as f64 % 7.0);
        }
        (x, y, truth)
    }

    #[test]
    fn every_fitness_recovers_the_transform_through_40_percent_outliers() {
        let outl: Vec<usize> = (0..80).filter(|i| i % 5 < 2).collect();
        let (x, y, truth) = problem(&outl);
        let fits = [
            Fitness::InlierCount,
            Fitness::TruncatedSquared,
            Fitness::Exponential {
                cut: Threshold::Fixed(1.0),
            },
            Fitness::DoubleThreshold {
                outer: Threshold::Fixed(1.0),
            },
        ];
        for f in fits {
            let cfg = RansacConfig::new(f, Threshold::Fixed(0.05));
            let r = cfg.register(&x, &y, &Fit::SIM3, 7).expect("ransac");
            assert!(
                (r.transform.translation - truth.translation).norm() < 1e-9,
                "{f:?}: {:?}",
                r.transform
            );
            assert_eq!(r.inliers.len(), 48, "{f:?}");
            assert!(r.inliers.iter().all(|i| !outl.contains(i)));
        }
    }

    #[test]
    fn same_seed_same_result() {
        let outl: Vec<usize> = (0..80).filter(|i| i % 3 == 0).collect();
        let (x, mut y, _) = problem(&outl);
        for (i, p) in y.iter_mut().enumerate() {
            p.x += ((i * 7919) % 13) as f64 * 1e-3;
        }
        let cfg = RansacConfig::new(
            Fitness::InlierCount,
            Threshold::Adaptive { percentile: 25.0 },
        );
        let a = cfg.register(&x, &y, &Fit::SIM3, 42).expect("a");
        let b = cfg.register(&x, &y, &Fit::SIM3, 42).expect("b");
        assert_eq!(a, b);
    }

    #[test]
    fn fitness_values_by_hand() {
        let d = [0.0, 0.03, 0.05, 0.5, 2.0];
        let f = |kind| ResolvedFitness {
            kind,
            tau: 0.05,
            outer: 1.0,
        };
        let (s, tie, k) = f(Fitness::InlierCount).score(&d);
        assert_eq!((s, k), (3.0, 3));
        assert!((tie + (0.0009 + 0.0025)).abs() < 1e-15);
        let (s, _, _) = f(Fitness::TruncatedSquared).score(&d);
        assert!((s + (0.0009 + 3.0 * 0.0025)).abs() < 1e-15);
        let (s, _, _) = f(Fitness::DoubleThreshold {
            outer: Threshold::Fixed(1.0),
        })
        .score(&d);
        assert!((s + (0.0009 + 0.0025 + 0.25 + 1.0)).abs() < 1e-15);
        let (s, _, _) = f(Fitness::Exponential {
            cut: Threshold::Fixed(1.0),
        })
        .score(&d);
        let g = |x: f64| (-x * x / (2.0 * 0.0025)).exp();
        assert!((s - (1.0 + g(0.03) + g(0.05) + g(0.5))).abs() < 1e-15);
    }
}

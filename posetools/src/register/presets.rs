//! Named registration methods: every method of the thesis's appendix A.
//!
//! | CLI name              | thesis name      | what it is |
//! |-----------------------|------------------|------------|
//! | `ls`                  | LS               | closed-form least squares on all pairs (Umeyama) |
//! | `ls-star`             | LS*              | LS, one Mahalanobis/IQR-fence (k = 1.5) filter pass, LS again |
//! | `ls-2star`            | LS**             | the filter pass iterated until nothing is dropped (≤ 50 rounds) |
//! | `gransac-5cm`         | gRANSAC(5cm)     | RANSAC, inlier-count fitness (7.13), τ = 5 cm |
//! | `gransac-25pct`       | gRANSAC(25%)     | the same, τ = 25th percentile of the LS residuals |
//! | `gransac-star-25pct`  | gRANSAC*(25%)    | gRANSAC(25%) + LS* filter on the consensus set |
//! | `gransac2-5cm`        | gRANSAC²(5cm)    | truncated squared error (7.14), τ = 5 cm |
//! | `ncransac-5cm-1m`     | ncRANSAC(5cm/1m) | exponential fitness (7.16), kernel 5 cm, cut at 1 m |
//! | `gransac22-5cm-1m`    | gRANSAC²'²(5cm/1m) | double threshold (7.17): squared error truncated at 1 m, consensus 5 cm |
//! | `gransac2-star-25pct` | gRANSAC²*(25%)   | truncated squared error, τ = 25th percentile, + LS* filter |
//! | `gnc-tls`             | GNC-TLS (ours, not in the thesis) | scale vote + largest cliques, GNC with a truncated LS cost from each, lowest cost wins ([`super::gnc`]), c̄ = 4σ or 0.2 m |
//!
//! The mapping of the names to the fitness equations is our reading of the
//! thesis (its text is not available here): "g" is the generic RANSAC of
//! [`super::ransac`], "²" a squared-error fitness, "*" the LS* star, a
//! percentile an adaptive threshold, two distances a double threshold.
//! The star filter and LS*/LS** use the Mahalanobis distance and Tukey's inner
//! fence (1.5); the outer fence (3) and the Euclidean distance are available
//! through [`Method`] for custom methods.
//!
//! Every preset is deterministic for a given seed (only RANSAC draws numbers).

use std::fmt;
use std::str::FromStr;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::align::AlignMode;
use super::gnc::GncConfig;
use super::ransac::{Fitness, RansacConfig, Threshold};
use super::robust::{filtered_least_squares, least_squares, OutlierFilter, Registration};
use super::scale::{Fit, ScaleEstimator};
use super::umeyama::RegistrationError;
use super::Sim3;

/// Round limit of LS**.
pub const LS2STAR_MAX_ROUNDS: usize = 50;

/// The ten methods of the thesis's appendix A.
/// Serialised by its CLI name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Preset {
    #[serde(rename = "ls")]
    Ls,
    #[serde(rename = "ls-star")]
    LsStar,
    #[serde(rename = "ls-2star")]
    Ls2Star,
    #[serde(rename = "gransac-5cm")]
    GRansac5cm,
    #[serde(rename = "gransac-25pct")]
    GRansac25pct,
    #[serde(rename = "gransac-star-25pct")]
    GRansacStar25pct,
    #[serde(rename = "gransac2-5cm")]
    GRansac2_5cm,
    #[serde(rename = "ncransac-5cm-1m")]
    NcRansac5cm1m,
    #[serde(rename = "gransac22-5cm-1m")]
    GRansac22_5cm1m,
    #[serde(rename = "gransac2-star-25pct")]
    GRansac2Star25pct,
    /// Not in the thesis: GNC-TLS with the TEASER-style initialisation.
    #[serde(rename = "gnc-tls")]
    GncTls,
}

/// The TLS bound of `gnc-tls` per unit of noise σ (per axis): `c̄ = 4σ`. The
/// residual norm of an inlier is σ·χ₃, and P(χ₃ > 4) ≈ 0.1 %.
pub const GNC_BOUND_PER_SIGMA: f64 = 4.0;
/// The TLS bound of `gnc-tls` when the noise is unknown: 0.2 m (4σ at σ = 5 cm).
pub const GNC_DEFAULT_BOUND: f64 = 0.2;
/// The smallest TLS bound derived from a noise level (σ = 0 still gets 1 cm).
pub const GNC_MIN_BOUND: f64 = 0.01;

impl Preset {
    /// All presets: the appendix's ten in its order, then ours.
    pub const ALL: [Preset; 11] = [
        Preset::Ls,
        Preset::LsStar,
        Preset::Ls2Star,
        Preset::GRansac5cm,
        Preset::GRansac25pct,
        Preset::GRansacStar25pct,
        Preset::GRansac2_5cm,
        Preset::NcRansac5cm1m,
        Preset::GRansac22_5cm1m,
        Preset::GRansac2Star25pct,
        Preset::GncTls,
    ];

    /// True for the ten methods of the thesis's appendix (false for ours).
    pub fn in_thesis(&self) -> bool {
        *self != Preset::GncTls
    }

    /// The ASCII name used on the command line.
    pub fn cli_name(&self) -> &'static str {
        match self {
            Preset::Ls => "ls",
            Preset::LsStar => "ls-star",
            Preset::Ls2Star => "ls-2star",
            Preset::GRansac5cm => "gransac-5cm",
            Preset::GRansac25pct => "gransac-25pct",
            Preset::GRansacStar25pct => "gransac-star-25pct",
            Preset::GRansac2_5cm => "gransac2-5cm",
            Preset::NcRansac5cm1m => "ncransac-5cm-1m",
            Preset::GRansac22_5cm1m => "gransac22-5cm-1m",
            Preset::GRansac2Star25pct => "gransac2-star-25pct",
            Preset::GncTls => "gnc-tls",
        }
    }

    /// The name as the thesis writes it.
    pub fn thesis_name(&self) -> &'static str {
        match self {
            Preset::Ls => "LS",
            Preset::LsStar => "LS*",
            Preset::Ls2Star => "LS**",
            Preset::GRansac5cm => "gRANSAC(5cm)",
            Preset::GRansac25pct => "gRANSAC(25%)",
            Preset::GRansacStar25pct => "gRANSAC*(25%)",
            Preset::GRansac2_5cm => "gRANSAC²(5cm)",
            Preset::NcRansac5cm1m => "ncRANSAC(5cm/1m)",
            Preset::GRansac22_5cm1m => "gRANSAC²'²(5cm/1m)",
            Preset::GRansac2Star25pct => "gRANSAC²*(25%)",
            Preset::GncTls => "GNC-TLS",
        }
    }

    /// True for the methods whose threshold is a percentile of the LS residuals.
    pub fn is_adaptive(&self) -> bool {
        matches!(
            self,
            Preset::GRansac25pct | Preset::GRansacStar25pct | Preset::GRansac2Star25pct
        )
    }

    /// The method this preset names, for data of a known noise level σ
    /// (metres per axis): `gnc-tls` then bounds inlier residuals by
    /// `max(4σ, 1 cm)` instead of [`GNC_DEFAULT_BOUND`]. The other presets do
    /// not use σ.
    pub fn method_for_noise(&self, sigma: Option<f64>) -> Method {
        match (self, sigma) {
            (Preset::GncTls, Some(s)) if s.is_finite() && s >= 0.0 => {
                Method::Gnc(GncConfig::new((GNC_BOUND_PER_SIGMA * s).max(GNC_MIN_BOUND)))
            }
            _ => self.method(),
        }
    }

    /// The method this preset names.
    pub fn method(&self) -> Method {
        let star = OutlierFilter::default();
        let adaptive = Threshold::Adaptive { percentile: 25.0 };
        let five_cm = Threshold::Fixed(0.05);
        let one_m = Threshold::Fixed(1.0);
        match self {
            Preset::Ls => Method::LeastSquares,
            Preset::LsStar => Method::Filtered {
                filter: star,
                max_rounds: 1,
            },
            Preset::Ls2Star => Method::Filtered {
                filter: star,
                max_rounds: LS2STAR_MAX_ROUNDS,
            },
            Preset::GRansac5cm => Method::Ransac(RansacConfig::new(Fitness::InlierCount, five_cm)),
            Preset::GRansac25pct => {
                Method::Ransac(RansacConfig::new(Fitness::InlierCount, adaptive))
            }
            Preset::GRansacStar25pct => {
                Method::Ransac(RansacConfig::new(Fitness::InlierCount, adaptive).starred(star))
            }
            Preset::GRansac2_5cm => {
                Method::Ransac(RansacConfig::new(Fitness::TruncatedSquared, five_cm))
            }
            Preset::NcRansac5cm1m => Method::Ransac(RansacConfig::new(
                Fitness::Exponential { cut: one_m },
                five_cm,
            )),
            Preset::GRansac22_5cm1m => Method::Ransac(RansacConfig::new(
                Fitness::DoubleThreshold { outer: one_m },
                five_cm,
            )),
            Preset::GRansac2Star25pct => {
                Method::Ransac(RansacConfig::new(Fitness::TruncatedSquared, adaptive).starred(star))
            }
            Preset::GncTls => Method::Gnc(GncConfig::new(GNC_DEFAULT_BOUND)),
        }
    }

    /// Register `src` (estimate positions) onto `dst` (matched ground truth).
    pub fn register(
        &self,
        src: &[Vector3<f64>],
        dst: &[Vector3<f64>],
        fit: &Fit,
        seed: u64,
    ) -> Result<Registration, RegistrationError> {
        self.method().register(src, dst, fit, seed)
    }
}

impl fmt::Display for Preset {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.cli_name())
    }
}

impl FromStr for Preset {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Preset::ALL
            .iter()
            .find(|p| p.cli_name() == s || p.thesis_name() == s)
            .copied()
            .ok_or_else(|| {
                let names: Vec<&str> = Preset::ALL.iter().map(|p| p.cli_name()).collect();
                format!(
                    "unknown registration method '{s}': use one of {}",
                    names.join(", ")
                )
            })
    }
}

/// A registration method: plain LS, filtered LS, a RANSAC, or GNC-TLS.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    LeastSquares,
    Filtered {
        filter: OutlierFilter,
        max_rounds: usize,
    },
    Ransac(RansacConfig),
    /// GNC-TLS ([`super::gnc`]).
    Gnc(GncConfig),
}

impl Method {
    /// Register `src` onto `dst`; `seed` drives RANSAC's sampling.
    pub fn register(
        &self,
        src: &[Vector3<f64>],
        dst: &[Vector3<f64>],
        fit: &Fit,
        seed: u64,
    ) -> Result<Registration, RegistrationError> {
        match self {
            Method::LeastSquares => least_squares(src, dst, fit),
            Method::Filtered { filter, max_rounds } => {
                filtered_least_squares(src, dst, fit, filter, *max_rounds, None)
            }
            Method::Ransac(cfg) => cfg.register(src, dst, fit, seed),
            Method::Gnc(cfg) => cfg.register(src, dst, fit),
        }
    }
}

/// How an evaluation registers the estimate onto the ground truth: the choice
/// behind `--align` / `--method` / `--use-tf` of evalctl's scoring commands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RegistrationMethod {
    /// No registration (the identity): the estimate is already in the ground
    /// truth's frame (the KITTI devkit's assumption).
    Identity,
    /// Closed-form least squares on all matched pairs (SE3 or Sim3).
    LeastSquares(Fit),
    /// A named robust method.
    Robust { preset: Preset, fit: Fit, seed: u64 },
    /// A transform given by the caller (e.g. stored by an earlier run).
    Fixed(Sim3),
}

/// The least-squares fit a scoring command's alignment names: `Ok(None)` for
/// `none` (no registration), SE(3) or Sim(3) with `scale`; `Err(mode)` for the
/// alignments that are no registration of their own (origin, scale, posyaw).
/// The command line and the Python layer both choose through this.
pub fn fit_of(mode: AlignMode, scale: ScaleEstimator) -> Result<Option<Fit>, AlignMode> {
    match mode {
        AlignMode::None => Ok(None),
        AlignMode::Se3 => Ok(Some(Fit {
            with_scale: false,
            scale,
        })),
        AlignMode::Sim3 => Ok(Some(Fit {
            with_scale: true,
            scale,
        })),
        other => Err(other),
    }
}

impl RegistrationMethod {
    /// The method of a scoring command's choices: `fit` (`None`: no
    /// registration, the identity), a robust `preset` on top of it and the
    /// seed of its sampling. `None` when a robust preset is asked for without
    /// a fit: a robust method refines a fit, it has none of its own.
    pub fn of(fit: Option<Fit>, robust: Option<Preset>, seed: u64) -> Option<Self> {
        match (fit, robust) {
            (None, None) => Some(RegistrationMethod::Identity),
            (None, Some(_)) => None,
            (Some(fit), None) => Some(RegistrationMethod::LeastSquares(fit)),
            (Some(fit), Some(preset)) => Some(RegistrationMethod::Robust { preset, fit, seed }),
        }
    }

    /// Estimate the transform from matched positions (`src` estimate, `dst` ground truth).
    pub fn estimate(
        &self,
        src: &[Vector3<f64>],
        dst: &[Vector3<f64>],
    ) -> Result<Registration, RegistrationError> {
        let all = || (0..src.len().min(dst.len())).collect();
        match self {
            RegistrationMethod::Identity => Ok(Registration {
                transform: Sim3::identity(),
                inliers: all(),
                iterations: 0,
                threshold: None,
            }),
            RegistrationMethod::Fixed(tf) => Ok(Registration {
                transform: *tf,
                inliers: all(),
                iterations: 0,
                threshold: None,
            }),
            RegistrationMethod::LeastSquares(fit) => least_squares(src, dst, fit),
            RegistrationMethod::Robust { preset, fit, seed } => {
                preset.register(src, dst, fit, *seed)
            }
        }
    }

    /// A short description for reports (`"sim3"`, `"se3"`, `"none"`,
    /// `"sim3+gransac2-star-25pct"`, `"given"`).
    pub fn describe(&self) -> String {
        let kind = |f: &Fit| if f.with_scale { "sim3" } else { "se3" };
        match self {
            RegistrationMethod::Identity => "none".into(),
            RegistrationMethod::Fixed(_) => "given".into(),
            RegistrationMethod::LeastSquares(f) => kind(f).into(),
            RegistrationMethod::Robust { preset, fit, .. } => format!("{}+{preset}", kind(fit)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution, Normal, UnitSphere};

    #[test]
    fn a_scoring_command_s_choices_name_one_method() {
        let p = ScaleEstimator::Projection;
        assert_eq!(fit_of(AlignMode::None, p), Ok(None));
        let se3 = fit_of(AlignMode::Se3, p).unwrap().unwrap();
        let sim3 = fit_of(AlignMode::Sim3, p).unwrap().unwrap();
        assert_eq!((se3.with_scale, sim3.with_scale), (false, true));
        assert_eq!((se3.scale, sim3.scale), (p, p));
        for other in [AlignMode::Origin, AlignMode::Scale, AlignMode::PosYaw] {
            assert_eq!(fit_of(other, p), Err(other));
        }
        let preset = Preset::ALL[0];
        assert_eq!(
            RegistrationMethod::of(None, None, 7),
            Some(RegistrationMethod::Identity)
        );
        assert_eq!(RegistrationMethod::of(None, Some(preset), 7), None);
        assert_eq!(
            RegistrationMethod::of(Some(sim3), None, 7),
            Some(RegistrationMethod::LeastSquares(sim3))
        );
        assert_eq!(
            RegistrationMethod::of(Some(se3), Some(preset), 7),
            Some(RegistrationMethod::Robust {
                preset,
                fit: se3,
                seed: 7
            })
        );
    }

    #[test]
    fn names_round_trip() {
        for p in Preset::ALL {
            assert_eq!(p.cli_name().parse::<Preset>(), Ok(p));
            assert_eq!(p.thesis_name().parse::<Preset>(), Ok(p));
            assert!(p.cli_name().is_ascii());
        }
        for p in Preset::ALL {
            let j = serde_json::to_string(&p).expect("json");
            assert_eq!(j, format!("\"{}\"", p.cli_name()));
            assert_eq!(serde_json::from_str::<Preset>(&j).expect("back"), p);
        }
        let err = "nope".parse::<Preset>().unwrap_err();
        assert!(err.contains("gransac2-star-25pct"), "{err}");
    }

    /// A random walk of `n` points with steps uniform in [1, 50] cm.
    fn random_walk(rng: &mut ChaCha8Rng, n: usize) -> Vec<Vector3<f64>> {
        let mut p = Vector3::zeros();
        let mut out = Vec::with_capacity(n);
        for _ in 0..n {
            out.push(p);
            let dir: [f64; 3] = UnitSphere.sample(rng);
            p += Vector3::from(dir) * rng.random_range(0.01..0.5);
        }
        out
    }

    fn random_sim3(rng: &mut ChaCha8Rng) -> Sim3 {
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        ));
        let t = Vector3::new(
            rng.random_range(-10.0..10.0),
            rng.random_range(-10.0..10.0),
            rng.random_range(-10.0..10.0),
        );
        Sim3::new(q, t, 10f64.powf(rng.random_range(-1.0..1.0)))
    }

    #[test]
    fn every_preset_recovers_a_random_sim3_without_noise() {
        let mut rng = ChaCha8Rng::seed_from_u64(2024);
        for case in 0..10 {
            let gt = random_walk(&mut rng, 100);
            let tf = random_sim3(&mut rng);
            // The estimate is the ground truth seen through tf; registration
            // must find tf⁻¹.
            let est: Vec<_> = gt.iter().map(|p| tf.apply_point(p)).collect();
            let want = tf.inverse();
            for p in Preset::ALL {
                let r = p.register(&est, &gt, &Fit::SIM3, case).expect("register");
                let got = r.transform;
                assert!(
                    got.rotation.angle_to(&want.rotation) < 1e-9,
                    "{p} case {case}: rotation"
                );
                assert!(
                    (got.scale / want.scale - 1.0).abs() < 1e-9,
                    "{p} case {case}: scale {} vs {}",
                    got.scale,
                    want.scale
                );
                assert!(
                    (got.translation - want.translation).norm()
                        < 1e-9 * (1.0 + want.translation.norm()),
                    "{p} case {case}: translation"
                );
            }
        }
    }

    /// The thesis's noise model: gaussian noise per axis, and a fraction of
    /// the points (here 10 %) displaced 1–10 m in a uniformly random direction.
    #[test]
    fn robust_presets_beat_ls_under_the_noise_model() {
        let mut rng = ChaCha8Rng::seed_from_u64(77);
        let presets = Preset::ALL;
        let mut err_sum = vec![0.0; presets.len()];
        let cases = 12;
        for case in 0..cases {
            let gt = random_walk(&mut rng, 100);
            let tf = random_sim3(&mut rng);
            let noise = Normal::new(0.0, 0.01).expect("normal");
            let mut perturbed = gt.clone();
            for p in perturbed.iter_mut() {
                *p += Vector3::new(
                    noise.sample(&mut rng),
                    noise.sample(&mut rng),
                    noise.sample(&mut rng),
                );
            }
            for i in rand::seq::index::sample(&mut rng, 100, 10) {
                let dir: [f64; 3] = UnitSphere.sample(&mut rng);
                perturbed[i] += Vector3::from(dir) * rng.random_range(1.0..10.0);
            }
            let est: Vec<_> = perturbed.iter().map(|p| tf.apply_point(p)).collect();
            for (k, p) in presets.iter().enumerate() {
                let r = p.register(&est, &gt, &Fit::SIM3, case).expect("register");
                // Mean error of the registered clean points.
                let e: f64 = gt
                    .iter()
                    .map(|g| (r.transform.apply_point(&tf.apply_point(g)) - g).norm())
                    .sum::<f64>()
                    / gt.len() as f64;
                err_sum[k] += e / cases as f64;
            }
        }
        let ls = err_sum[0];
        for (k, p) in presets.iter().enumerate().skip(1) {
            assert!(
                err_sum[k] < 0.5 * ls,
                "{p}: mean error {:.4} m not below half of LS's {ls:.4} m",
                err_sum[k]
            );
        }
        // LS** and the RANSAC variants pin it down to the noise level
        // (σ = 1 cm per axis); a single LS* pass does not (masking).
        for (k, p) in presets.iter().enumerate().skip(2) {
            assert!(err_sum[k] < 0.02, "{p}: {:.4}", err_sum[k]);
        }
    }
}

//! The registration study: the thesis's appendix A, reproduced (`evalctl bench registration`).
//!
//! The question: how do the registration methods of [`posetools::register::presets`]
//! behave as noise and outliers grow? The experiment, as the appendix describes it:
//!
//! - **tracks**: `N` random tracks of 100 points, a random walk whose steps have
//!   a length uniform in [1, 50] cm and a direction uniform on the sphere;
//! - **transforms**: per track `M` random Sim3 `T = (s, R, t)`: `R` uniform on
//!   SO(3) (a normalised 4-D Gaussian quaternion), `t` uniform in [−10, 10]³ m,
//!   `s` log-uniform in [0.1, 10];
//! - **perturbation** (in the track's own metric frame): gaussian noise of
//!   standard deviation σ on every axis of every point, and a fraction `f` of
//!   the points displaced by a distance uniform in [1, 10] m in a direction
//!   uniform on the sphere (the outliers): `x̃_i = x_i + σ z_i + o_i`;
//! - **grid**: `f` ∈ {0, 2, 4, 6, 8, 10, 15, 20, 25, 30, 40, 50, 65, 80, 95} %,
//!   σ ∈ {0, 0.25, 0.5, 1, 1.5, 2} dm by default;
//! - every method registers a *source* onto a *target* and returns `T̂ ≈ T⁻¹`.
//!   Which of the two carries the perturbation ([`Perturb`]) matters:
//!   - [`Perturb::Target`] (default): source `T(x_i)`, target `x̃_i` — the
//!     clean transformed track is registered onto the corrupted one;
//!   - [`Perturb::Source`]: source `T(x̃_i)`, target `x_i` — the corrupted
//!     copy is registered onto the clean track (the situation of a SLAM
//!     estimate with outliers registered onto a clean ground truth).
//!
//! ## Why the target side is the default (an investigation, not a tuning)
//! With the source corrupted, the LS fit does not merely tilt: Umeyama's scale
//! `tr(DS)/σ²_source` divides by the *source* spread, which the 1–10 m
//! outliers inflate, so the scale collapses towards 0 and every residual of
//! the LS fit becomes roughly `‖x_i − μ‖` — inliers and outliers alike. The
//! adaptive threshold (a percentile of the LS residuals) then carries no
//! information and the 25 % methods break down already at ~50–65 % outliers
//! (gRANSAC(25%)/gRANSAC*(25%) fail in most trials at 65 %), which contradicts
//! the appendix's "adaptive 25 % methods fail above ~75 % outliers". With the
//! target corrupted the source spread is clean, LS is biased but not
//! collapsed, the outliers keep the largest LS residuals, and the 25th
//! percentile stays among the inliers exactly while more than ~25 % of the
//! points are inliers — the appendix's 75 % boundary. The other two findings
//! hold on both sides. `--perturb source` reproduces the other variant.
//!
//! Common random numbers: per (track, transform) one draw of the outlier order,
//! the outlier displacements and the standard-normal noise serves every cell
//! (cell `(σ, f)` scales the noise by σ and displaces the first `round(f·100)`
//! points of the order), so neighbouring cells differ only in σ and `f` and the
//! error surfaces are smooth. Every method sees exactly the same data.
//!
//! ## Metrics (per registration)
//! - **residual** `‖M(T̂)·M(T) − I₄‖_F`: `M(·)` the homogeneous 4×4 matrix
//!   `[sR t; 0 1]`. `T̂·T` maps the ground truth onto itself: the identity when
//!   the registration is perfect. Mixes a dimensionless part (`ŝs·R̂R − I`) and
//!   a translation part in metres (`ŝR̂t + t̂`).
//! - **point error** `(1/n) Σ ‖T̂(T(x_i)) − x_i‖` over the *clean* points (metres):
//!   how far the registration puts the true track, independent of the noise draw.
//!
//! A registration that fails (an error, e.g. degenerate geometry) counts as
//! infinitely wrong. A cell is summarised over its `N × M` trials by the mean,
//! median and 90th percentile of both metrics, and the *failure rate*: the
//! share of trials whose point error exceeds [`FAILURE_POINT_ERROR`].
//!
//! Runs in parallel over the cores (rayon, one task per (track, transform)) and
//! is deterministic for a seed: every random stream is derived from
//! `(seed, track, transform)` and every RANSAC seed from the cell and method.

pub mod session;
pub mod surface;
pub mod tables;

use std::sync::atomic::{AtomicBool, Ordering};

use nalgebra::{Matrix4, Quaternion, UnitQuaternion, Vector3};
use posetools::register::presets::Preset;
use posetools::register::scale::Fit;
use posetools::register::Sim3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal, UnitSphere};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Points per random track.
pub const TRACK_POINTS: usize = 100;
/// The appendix's outlier fractions (percent).
pub const OUTLIER_PERCENTS: [f64; 15] = [
    0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0, 50.0, 65.0, 80.0, 95.0,
];
/// Default noise levels (metres, per axis): 0 … 2 dm.
pub const NOISE_STDS: [f64; 6] = [0.0, 0.025, 0.05, 0.10, 0.15, 0.20];
/// A trial whose mean point error exceeds this (metres) counts as a failure.
/// Outliers are displaced by ≥ 1 m and the noise is ≤ 2 dm per axis, so a
/// registration off by a quarter metre on average has been captured by outliers.
pub const FAILURE_POINT_ERROR: f64 = 0.25;

/// What to run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyConfig {
    pub tracks: usize,
    pub transforms: usize,
    pub seed: u64,
    /// Outlier fractions in percent.
    pub outlier_percents: Vec<f64>,
    /// Noise standard deviations in metres.
    pub noise_stds: Vec<f64>,
    pub presets: Vec<Preset>,
    /// Which side of the registration carries the noise and the outliers.
    pub perturb: Perturb,
}

/// Which point set of the registration is corrupted (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Perturb {
    /// The target (the ground-truth side, the points registered onto) — default.
    #[default]
    Target,
    /// The source (the estimate side, the points that are transformed).
    Source,
}

impl Default for StudyConfig {
    fn default() -> Self {
        StudyConfig {
            tracks: 100,
            transforms: 20,
            seed: 1,
            outlier_percents: OUTLIER_PERCENTS.to_vec(),
            noise_stds: NOISE_STDS.to_vec(),
            presets: Preset::ALL.to_vec(),
            perturb: Perturb::Target,
        }
    }
}

/// Summary of one metric over the trials of a cell.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Mean over the successful trials (`None` when every trial failed to register).
    pub mean: Option<f64>,
    pub median: f64,
    pub p90: f64,
}

/// One cell of the study: a method at one noise level and outlier fraction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    pub preset: String,
    pub method: String,
    pub noise_std: f64,
    pub outlier_percent: f64,
    pub trials: usize,
    /// Registrations that returned an error.
    pub errors: usize,
    /// Share of trials with point error > [`FAILURE_POINT_ERROR`] (errors included).
    pub failure_rate: f64,
    pub point_error: Summary,
    pub residual: Summary,
}

/// The study's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyResult {
    pub config: StudyConfig,
    /// Ordered by preset, then noise level, then outlier fraction.
    pub cells: Vec<Cell>,
    /// True when the run was interrupted (the cells then cover fewer trials).
    pub interrupted: bool,
}

impl StudyResult {
    /// The cell of `preset` at (σ, f), if in the grid.
    pub fn cell(&self, preset: Preset, noise_std: f64, outlier_percent: f64) -> Option<&Cell> {
        self.cells.iter().find(|c| {
            c.preset == preset.cli_name()
                && (c.noise_std - noise_std).abs() < 1e-12
                && (c.outlier_percent - outlier_percent).abs() < 1e-9
        })
    }
}

/// The random draw shared by every cell of one (track, transform) trial.
struct Trial {
    track: Vec<Vector3<f64>>,
    transform: Sim3,
    /// Outlier order: the first k indices are the outliers of a cell with k outliers.
    order: Vec<usize>,
    displacement: Vec<Vector3<f64>>,
    noise: Vec<Vector3<f64>>,
    seed: u64,
}

/// SplitMix64 finaliser: derive independent stream seeds from a few integers.
pub fn mix(parts: &[u64]) -> u64 {
    let mut h: u64 = 0x9E37_79B9_7F4A_7C15;
    for &p in parts {
        let mut z = h ^ p.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        h = z ^ (z >> 31);
    }
    h
}

/// A random walk of `n` points with steps uniform in [1, 50] cm.
pub fn random_track(rng: &mut impl Rng, n: usize) -> Vec<Vector3<f64>> {
    let mut p = Vector3::zeros();
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        out.push(p);
        let dir: [f64; 3] = UnitSphere.sample(rng);
        p += Vector3::from(dir) * rng.random_range(0.01..=0.5);
    }
    out
}

/// A random Sim3: uniform rotation, translation in [−10, 10]³ m, log-uniform scale in [0.1, 10].
pub fn random_sim3(rng: &mut impl Rng) -> Sim3 {
    let q = loop {
        let v = Quaternion::new(
            rng.sample::<f64, _>(StandardNormal),
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
        );
        if v.norm() > 1e-6 {
            break UnitQuaternion::from_quaternion(v);
        }
    };
    let t = Vector3::new(
        rng.random_range(-10.0..=10.0),
        rng.random_range(-10.0..=10.0),
        rng.random_range(-10.0..=10.0),
    );
    Sim3::new(q, t, 10f64.powf(rng.random_range(-1.0..=1.0)))
}

impl Trial {
    fn draw(seed: u64, track: usize, transform: usize) -> Trial {
        // The track depends on (seed, track) only: the M transforms share it.
        let mut rng = ChaCha8Rng::seed_from_u64(mix(&[seed, track as u64]));
        let points = random_track(&mut rng, TRACK_POINTS);
        let trial_seed = mix(&[seed, track as u64, transform as u64]);
        let mut rng = ChaCha8Rng::seed_from_u64(trial_seed);
        let tf = random_sim3(&mut rng);
        let mut order: Vec<usize> = (0..TRACK_POINTS).collect();
        rand::seq::SliceRandom::shuffle(order.as_mut_slice(), &mut rng);
        let displacement = (0..TRACK_POINTS)
            .map(|_| {
                let dir: [f64; 3] = UnitSphere.sample(&mut rng);
                Vector3::from(dir) * rng.random_range(1.0..=10.0)
            })
            .collect();
        let noise = (0..TRACK_POINTS)
            .map(|_| {
                Vector3::new(
                    rng.sample(StandardNormal),
                    rng.sample(StandardNormal),
                    rng.sample(StandardNormal),
                )
            })
            .collect();
        Trial {
            track: points,
            transform: tf,
            order,
            displacement,
            noise,
            seed: trial_seed,
        }
    }

    /// The (source, target) pair of cell (σ, k outliers): the source is
    /// registered onto the target; both ways the answer is `T⁻¹`.
    fn pair(
        &self,
        side: Perturb,
        sigma: f64,
        outliers: usize,
    ) -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>) {
        match side {
            Perturb::Source => (self.estimate(sigma, outliers), self.track.clone()),
            Perturb::Target => (
                self.track
                    .iter()
                    .map(|x| self.transform.apply_point(x))
                    .collect(),
                self.perturbed(sigma, outliers),
            ),
        }
    }

    /// The clean track with the cell's noise and outliers (ground-truth frame).
    fn perturbed(&self, sigma: f64, outliers: usize) -> Vec<Vector3<f64>> {
        let mut p: Vec<Vector3<f64>> = self
            .track
            .iter()
            .zip(&self.noise)
            .map(|(x, z)| x + z * sigma)
            .collect();
        for &i in &self.order[..outliers.min(TRACK_POINTS)] {
            p[i] += self.displacement[i];
        }
        p
    }

    /// The perturbed track seen through `T` (the source-side estimate).
    fn estimate(&self, sigma: f64, outliers: usize) -> Vec<Vector3<f64>> {
        self.perturbed(sigma, outliers)
            .iter()
            .map(|q| self.transform.apply_point(q))
            .collect()
    }
}

/// The residual `‖M(T̂)·M(T) − I₄‖_F` (see the module docs).
pub fn residual(estimated: &Sim3, truth: &Sim3) -> f64 {
    (estimated.to_matrix() * truth.to_matrix() - Matrix4::identity()).norm()
}

/// The point error `(1/n) Σ ‖T̂(T(x_i)) − x_i‖` (see the module docs).
pub fn point_error(estimated: &Sim3, truth: &Sim3, track: &[Vector3<f64>]) -> f64 {
    let both = estimated.compose(truth);
    track
        .iter()
        .map(|x| (both.apply_point(x) - x).norm())
        .sum::<f64>()
        / track.len().max(1) as f64
}

/// Per-trial raw results: `[preset][noise][fraction] → (point error, residual)`.
type TrialOutcome = Vec<(f64, f64)>;

/// Run the study. `progress` is called after every finished trial;
/// `cancel` is polled between trials (set it from a Ctrl-C handler).
pub fn run(cfg: &StudyConfig, progress: &(dyn Fn() + Sync), cancel: &AtomicBool) -> StudyResult {
    let trials: Vec<(usize, usize)> = (0..cfg.tracks)
        .flat_map(|i| (0..cfg.transforms).map(move |j| (i, j)))
        .collect();
    let outcomes: Vec<TrialOutcome> = trials
        .par_iter()
        .filter_map(|&(i, j)| {
            if cancel.load(Ordering::Relaxed) {
                return None;
            }
            let out = run_trial(cfg, i, j);
            progress();
            Some(out)
        })
        .collect();
    let interrupted = outcomes.len() < trials.len();
    StudyResult {
        config: cfg.clone(),
        cells: aggregate(cfg, &outcomes),
        interrupted,
    }
}

fn cell_index(cfg: &StudyConfig, p: usize, s: usize, f: usize) -> usize {
    (p * cfg.noise_stds.len() + s) * cfg.outlier_percents.len() + f
}

fn run_trial(cfg: &StudyConfig, track: usize, transform: usize) -> TrialOutcome {
    let trial = Trial::draw(cfg.seed, track, transform);
    let n_cells = cfg.presets.len() * cfg.noise_stds.len() * cfg.outlier_percents.len();
    let mut out = vec![(f64::INFINITY, f64::INFINITY); n_cells];
    for (s, &sigma) in cfg.noise_stds.iter().enumerate() {
        for (f, &pct) in cfg.outlier_percents.iter().enumerate() {
            let k = (pct / 100.0 * TRACK_POINTS as f64).round() as usize;
            let (src, dst) = trial.pair(cfg.perturb, sigma, k);
            for (p, preset) in cfg.presets.iter().enumerate() {
                // Keyed by the cell's values, not its grid position: a cell gives the
                // same numbers whatever the rest of the grid is.
                let seed = mix(&[trial.seed, sigma.to_bits(), pct.to_bits(), *preset as u64]);
                // The study knows its noise: `gnc-tls` bounds residuals by 4σ.
                let method = preset.method_for_noise(Some(sigma));
                if let Ok(r) = method.register(&src, &dst, &Fit::SIM3, seed) {
                    out[cell_index(cfg, p, s, f)] = (
                        point_error(&r.transform, &trial.transform, &trial.track),
                        residual(&r.transform, &trial.transform),
                    );
                }
            }
        }
    }
    out
}

fn aggregate(cfg: &StudyConfig, outcomes: &[TrialOutcome]) -> Vec<Cell> {
    let mut cells = Vec::new();
    for (p, preset) in cfg.presets.iter().enumerate() {
        for (s, &sigma) in cfg.noise_stds.iter().enumerate() {
            for (f, &pct) in cfg.outlier_percents.iter().enumerate() {
                let idx = cell_index(cfg, p, s, f);
                let pe: Vec<f64> = outcomes.iter().map(|o| o[idx].0).collect();
                let re: Vec<f64> = outcomes.iter().map(|o| o[idx].1).collect();
                let errors = pe.iter().filter(|x| !x.is_finite()).count();
                let failures = pe
                    .iter()
                    .filter(|&&x| x.is_nan() || x > FAILURE_POINT_ERROR)
                    .count();
                cells.push(Cell {
                    preset: preset.cli_name().to_string(),
                    method: preset.thesis_name().to_string(),
                    noise_std: sigma,
                    outlier_percent: pct,
                    trials: pe.len(),
                    errors,
                    failure_rate: if pe.is_empty() {
                        0.0
                    } else {
                        failures as f64 / pe.len() as f64
                    },
                    point_error: summarise(&pe),
                    residual: summarise(&re),
                });
            }
        }
    }
    cells
}

fn summarise(values: &[f64]) -> Summary {
    let finite: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    let mean = (!finite.is_empty()).then(|| finite.iter().sum::<f64>() / finite.len() as f64);
    let mut sorted = values.to_vec();
    sorted.sort_by(|a, b| a.total_cmp(b));
    Summary {
        mean,
        median: posetools::register::robust::quantile_sorted(&sorted, 0.5),
        p90: posetools::register::robust::quantile_sorted(&sorted, 0.9),
    }
}

/// Write the study's outputs into `dir`: `study.json` (configuration, every
/// cell, the findings), `cells.csv`, `summary.md`, the case tables
/// `case_B-I_*.{md,csv}` / `case_B-II_*.{md,csv}` and the error surfaces
/// `surface_point_error.{png,svg}`, `surface_residual.{png,svg}`. Every file is
/// written atomically. Returns the paths written.
pub fn write_outputs(
    r: &StudyResult,
    dir: &std::path::Path,
) -> anyhow::Result<Vec<std::path::PathBuf>> {
    use anyhow::Context;
    use posetools::plot::Figure;
    use tables::{case_table, Quantity, CASE_B2_NOISE};

    let mut written = Vec::new();
    let put =
        |written: &mut Vec<std::path::PathBuf>, name: &str, bytes: &[u8]| -> anyhow::Result<()> {
            let path = dir.join(name);
            crate::fsutil::write_atomic(&path, bytes)
                .with_context(|| format!("cannot write {}", path.display()))?;
            written.push(path);
            Ok(())
        };
    let doc = serde_json::json!({
        "methods": r.config.presets.iter().map(|p| p.cli_name()).collect::<Vec<_>>(),
        "tracks": r.config.tracks,
        "transforms": r.config.transforms,
        "seed": r.config.seed,
        "noise_stds": r.config.noise_stds,
        "outlier_percents": r.config.outlier_percents,
        "perturb": r.config.perturb,
        "failure_point_error": FAILURE_POINT_ERROR,
        "interrupted": r.interrupted,
        "findings": tables::findings(r),
        "gnc_goal": tables::gnc_goal(r),
        "cells": r.cells,
    });
    put(
        &mut written,
        "study.json",
        &serde_json::to_vec_pretty(&doc)?,
    )?;
    put(&mut written, "cells.csv", tables::cells_csv(r).as_bytes())?;
    put(
        &mut written,
        "summary.md",
        tables::summary_markdown(r).as_bytes(),
    )?;
    for (case, noise) in [("B-I", 0.0), ("B-II", CASE_B2_NOISE)] {
        if !r
            .config
            .noise_stds
            .iter()
            .any(|s| (s - noise).abs() < 1e-12)
        {
            continue;
        }
        for (q, stem) in [
            (Quantity::PointErrorMean, "point_error"),
            (Quantity::ResidualMean, "residual"),
            (Quantity::FailureRate, "failure_rate"),
        ] {
            let (md, csv) = case_table(r, noise, q, &format!("Case {case}"));
            put(
                &mut written,
                &format!("case_{case}_{stem}.md"),
                md.as_bytes(),
            )?;
            put(
                &mut written,
                &format!("case_{case}_{stem}.csv"),
                csv.as_bytes(),
            )?;
        }
    }
    for (q, stem) in [
        (Quantity::PointErrorMean, "surface_point_error"),
        (Quantity::ResidualMean, "surface_residual"),
    ] {
        let fig = surface::ErrorSurfaces {
            result: r,
            quantity: q,
        };
        let paths = fig
            .save(dir, stem)
            .with_context(|| format!("cannot draw {stem} in {}", dir.display()))?;
        written.extend(paths);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metrics_vanish_for_the_exact_inverse() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let t = random_sim3(&mut rng);
        let track = random_track(&mut rng, 100);
        assert!(residual(&t.inverse(), &t) < 1e-12);
        assert!(point_error(&t.inverse(), &t, &track) < 1e-12);
        // A 1 cm offset of the estimate gives exactly 1 cm of point error.
        let off = Sim3::new(
            UnitQuaternion::identity(),
            Vector3::new(0.0, 0.01, 0.0),
            1.0,
        );
        let est = off.compose(&t.inverse());
        assert!((point_error(&est, &t, &track) - 0.01).abs() < 1e-12);
        assert!((residual(&est, &t) - 0.01).abs() < 1e-12);
    }

    #[test]
    fn random_track_steps_are_in_range() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let tr = random_track(&mut rng, 100);
        assert_eq!(tr.len(), 100);
        for w in tr.windows(2) {
            let d = (w[1] - w[0]).norm();
            assert!((0.01 - 1e-12..=0.5 + 1e-12).contains(&d), "{d}");
        }
    }

    #[test]
    fn the_cell_perturbation_follows_the_noise_model() {
        let trial = Trial::draw(5, 0, 0);
        let inv = trial.transform.inverse();
        let est = trial.estimate(0.0, 10);
        let moved: Vec<f64> = est
            .iter()
            .zip(&trial.track)
            .map(|(e, x)| (inv.apply_point(e) - x).norm())
            .collect();
        let outliers = moved.iter().filter(|&&d| d > 1e-9).count();
        assert_eq!(outliers, 10);
        assert!(moved
            .iter()
            .all(|&d| d < 1e-9 || (1.0 - 1e-9..=10.0 + 1e-9).contains(&d)));
        // Same trial, same draw: deterministic.
        assert_eq!(
            Trial::draw(5, 0, 0).estimate(0.05, 3),
            trial.estimate(0.05, 3)
        );
    }

    #[test]
    fn a_tiny_study_is_deterministic_and_ls_is_exact_without_perturbation() {
        let cfg = StudyConfig {
            tracks: 2,
            transforms: 2,
            seed: 11,
            outlier_percents: vec![0.0, 20.0],
            noise_stds: vec![0.0],
            presets: vec![Preset::Ls, Preset::GRansac5cm],
            perturb: Perturb::Target,
        };
        let stop = AtomicBool::new(false);
        let a = run(&cfg, &|| {}, &stop);
        let b = run(&cfg, &|| {}, &stop);
        assert_eq!(a, b);
        assert_eq!(a.cells.len(), 4);
        let ls0 = a.cell(Preset::Ls, 0.0, 0.0).expect("cell");
        assert_eq!(ls0.trials, 4);
        assert!(ls0.point_error.median < 1e-9);
        let ls20 = a.cell(Preset::Ls, 0.0, 20.0).expect("cell");
        let r20 = a.cell(Preset::GRansac5cm, 0.0, 20.0).expect("cell");
        assert!(ls20.point_error.median > 0.05, "{ls20:?}");
        assert!(r20.point_error.median < 1e-9, "{r20:?}");
    }
}

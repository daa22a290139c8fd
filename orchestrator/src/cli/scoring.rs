//! Scoring commands: `kitti`, `metrics`, `register`, `bench-registration`.
//!
//! Thin wrappers: reading, association, registration and the metrics are
//! `posetools` ([`posetools::metrics::kitti`], [`posetools::metrics::thesis`],
//! [`posetools::register::presets`]); the registration study is
//! [`crate::study`]. Ground truth comes first, like evo.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{bail, Context};
use clap::{Args, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use posetools::metrics::kitti::{kitti_tracks, KittiConfig, KITTI_LENGTHS, KITTI_STEP};
use posetools::metrics::thesis::{
    register_associated, score_tracks, ReferenceKind, ScoreOptions, Thresholds, DEFAULT_U1,
    DEFAULT_U2,
};
use posetools::offset::{OffsetReport, OffsetSpec};
use posetools::register::presets::{Preset, RegistrationMethod};
use posetools::register::scale::{Fit, ScaleEstimator};
use posetools::register::{Sim3, Sim3Record};
use posetools::sync::{SyncMethod, SyncOptions, DEFAULT_MAX_DIFF};
use posetools::track::Track;
use serde_json::json;

use super::analysis::warn_sparse;
use super::input::{load, BagArgs, FormatArg};
use crate::fsutil::{write_atomic, write_json_atomic};
use crate::study::{self, tables, StudyConfig};

/// Scoring subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// KITTI odometry metric: t_err %, r_err deg/100 m, per segment length
    /// (the devkit's evaluate_odometry: lengths 100…800 m, a start every 10 frames).
    Kitti {
        /// Ground-truth trajectory (a file, or a recording with --gt-topic).
        gt: PathBuf,
        /// Estimated trajectory (may be the same recording, with --est-topic).
        est: PathBuf,
        #[command(flatten)]
        input: InputArgs,
        /// Register before measuring (the devkit does not: `none`).
        #[arg(long, value_enum, default_value_t = AlignArg::None)]
        align: AlignArg,
        /// Segment lengths in metres, comma-separated (default: the devkit's 100,…,800).
        #[arg(long, value_delimiter = ',')]
        lengths: Option<Vec<f64>>,
        /// A segment starts every STEP matched frames (devkit: 10).
        #[arg(long, default_value_t = KITTI_STEP)]
        step: usize,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// The thesis metrics M1–M6, M3* and the ATE of an estimate.
    Metrics {
        /// Ground-truth trajectory (a file, or a recording with --gt-topic).
        gt: PathBuf,
        /// Estimated trajectory (may be the same recording, with --est-topic).
        est: PathBuf,
        #[command(flatten)]
        input: InputArgs,
        /// Quality threshold u1 in metres (default 1 cm).
        #[arg(long, default_value_t = DEFAULT_U1)]
        u1: f64,
        /// Quality threshold u2 in metres (default 10 cm).
        #[arg(long, default_value_t = DEFAULT_U2)]
        u2: f64,
        /// The sequence's frame list (`rgb.txt`: a timestamp first on every
        /// line): m is then the number of frames inside the ground truth's time
        /// span, not the ground truth's sample count (TUM: 100 Hz mocap, 30 Hz camera).
        #[arg(long)]
        frames: Option<PathBuf>,
        /// Registration before measuring d_i (monocular estimates need sim3).
        #[arg(long, value_enum, default_value_t = AlignArg::Sim3)]
        align: AlignArg,
        #[command(flatten)]
        robust: RobustArgs,
        /// Print one JSON object (fields as in analysis/metrics.json).
        #[arg(long)]
        json: bool,
    },
    /// Register an estimate onto a ground truth and write it (TUM format).
    Register {
        /// Ground-truth trajectory (a file, or a recording with --gt-topic).
        gt: PathBuf,
        /// Estimated trajectory (may be the same recording, with --est-topic).
        est: PathBuf,
        /// Output: the whole estimate, transformed (TUM).
        out: PathBuf,
        #[command(flatten)]
        input: InputArgs,
        /// Registration method (a preset of the thesis's appendix A).
        #[arg(long, default_value = "ls", value_parser = parse_preset)]
        method: Preset,
        /// se3 (no scale) or sim3: register always estimates a transform (or takes --use-tf).
        #[arg(long, value_enum, default_value_t = RegisterAlignArg::Sim3)]
        align: RegisterAlignArg,
        /// Sim3 scale estimator: projection (eq. 7.9, Umeyama) or radial-ratio
        /// (eq. 7.8, Horn's symmetric scale).
        #[arg(long, value_enum, default_value_t = ScaleArg::Projection)]
        scale: ScaleArg,
        /// Seed of the robust methods' sampling.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Also write the transform as JSON (rotation 3×3 row-major, translation, scale).
        #[arg(long)]
        store_tf: Option<PathBuf>,
        /// Apply the transform stored in this JSON file instead of estimating one.
        #[arg(long, conflicts_with = "store_tf")]
        use_tf: Option<PathBuf>,
    },
    /// The registration study of the thesis's appendix A (tables B-I/B-II, error surfaces).
    BenchRegistration {
        /// Random tracks.
        #[arg(long, default_value_t = 100)]
        tracks: usize,
        /// Random Sim3 transforms per track.
        #[arg(long, default_value_t = 20)]
        transforms: usize,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output directory.
        #[arg(long, default_value = "results/reports/registration-study")]
        out: PathBuf,
        /// Noise standard deviations in metres per axis, comma-separated
        /// (default 0, 0.025, 0.05, 0.1, 0.15, 0.2).
        #[arg(long, value_delimiter = ',')]
        noise: Option<Vec<f64>>,
        /// Outlier fractions in percent, comma-separated (default: the appendix's grid).
        #[arg(long, value_delimiter = ',')]
        outliers: Option<Vec<f64>>,
        /// Methods, comma-separated (default: all eleven — the thesis's ten and gnc-tls).
        #[arg(long, value_delimiter = ',', value_parser = parse_preset)]
        methods: Option<Vec<Preset>>,
        /// Which side of the registration carries noise and outliers: `target`
        /// (the points registered onto; reproduces the appendix) or `source`.
        #[arg(long, value_enum, default_value_t = PerturbArg::Target)]
        perturb: PerturbArg,
        /// Exit with status 1 when one of the appendix's findings does not hold.
        #[arg(long)]
        check: bool,
    },
}

/// How to read and associate the two tracks.
#[derive(Debug, Clone, Args)]
pub struct InputArgs {
    /// File format of both tracks (auto: detect by magic bytes, layout, content).
    #[arg(long, value_enum, default_value_t = FormatArg::Auto)]
    format: FormatArg,
    #[command(flatten)]
    bag: BagArgs,
    /// Time association.
    #[arg(long, value_enum, default_value_t = SyncArg::Nearest)]
    sync: SyncArg,
    /// Largest time difference of a match (seconds).
    #[arg(long, default_value_t = DEFAULT_MAX_DIFF)]
    max_diff: f64,
    /// Added to the estimate's timestamps (seconds), or `auto` / `auto:MAX_S`:
    /// estimated within ±MAX_S (default 1 s; see `evalctl ape --help`).
    #[arg(
        long,
        default_value = "0",
        value_name = "S|auto[:MAX_S]",
        value_parser = super::analysis::parse_offset,
        allow_hyphen_values = true
    )]
    offset: OffsetSpec,
    /// KITTI ground truth: its times.txt (seconds per pose; else time = frame index).
    #[arg(long, value_name = "FILE")]
    gt_times: Option<PathBuf>,
    /// KITTI estimate: its times.txt (seconds per pose; else time = frame index).
    #[arg(long, value_name = "FILE")]
    est_times: Option<PathBuf>,
}

/// Robust registration options of `metrics`.
#[derive(Debug, Clone, Args)]
pub struct RobustArgs {
    /// Register with a robust method (preset) instead of plain least squares.
    #[arg(long, value_parser = parse_preset)]
    robust: Option<Preset>,
    /// Seed of the robust methods' sampling.
    #[arg(long, default_value_t = 0)]
    seed: u64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SyncArg {
    Nearest,
    OneToOne,
    Interpolate,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PerturbArg {
    Target,
    Source,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AlignArg {
    None,
    Se3,
    Sim3,
}

/// `register --align`: a registration is always estimated (or given by `--use-tf`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RegisterAlignArg {
    Se3,
    Sim3,
}

impl From<RegisterAlignArg> for AlignArg {
    fn from(a: RegisterAlignArg) -> Self {
        match a {
            RegisterAlignArg::Se3 => AlignArg::Se3,
            RegisterAlignArg::Sim3 => AlignArg::Sim3,
        }
    }
}

/// `register --scale` (the names of [`ScaleEstimator::name`]; the aliases are
/// those its `FromStr` accepts).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ScaleArg {
    /// eq. 7.9 a-posteriori, Umeyama's least-squares scale
    #[value(alias = "a-posteriori", alias = "umeyama")]
    Projection,
    /// eq. 7.8 a-priori, Horn's symmetric scale
    #[value(alias = "radial", alias = "a-priori")]
    RadialRatio,
}

impl From<ScaleArg> for ScaleEstimator {
    fn from(s: ScaleArg) -> Self {
        match s {
            ScaleArg::Projection => ScaleEstimator::Projection,
            ScaleArg::RadialRatio => ScaleEstimator::RadialRatio,
        }
    }
}

fn parse_preset(s: &str) -> Result<Preset, String> {
    s.parse()
}

impl InputArgs {
    /// The association options with `--offset` resolved on the two tracks
    /// (`auto`: [`posetools::offset::estimate`], Sim3 unless `align` is SE3).
    fn sync_for(
        &self,
        gt: &Track,
        est: &Track,
        align: AlignArg,
    ) -> anyhow::Result<(SyncOptions, OffsetReport)> {
        match self.offset {
            OffsetSpec::Fixed(v) => Ok((self.sync_with(v)?, OffsetReport::fixed(v))),
            OffsetSpec::Auto { max } => {
                let e = posetools::offset::estimate(gt, est, max, align != AlignArg::Se3)?;
                Ok((self.sync_with(e.value)?, e.report()))
            }
        }
    }

    fn sync_with(&self, offset: f64) -> anyhow::Result<SyncOptions> {
        if !(self.max_diff.is_finite() && self.max_diff >= 0.0) {
            bail!("--max-diff must be a non-negative number of seconds");
        }
        Ok(SyncOptions {
            method: match self.sync {
                SyncArg::Nearest => SyncMethod::Nearest,
                SyncArg::OneToOne => SyncMethod::OneToOne,
                SyncArg::Interpolate => SyncMethod::Interpolate,
            },
            max_diff: self.max_diff,
            offset,
            max_gap: None,
        })
    }

    fn read_gt(&self, path: &Path) -> anyhow::Result<Track> {
        load(path, self.format, self.gt_times.as_deref(), &self.bag.gt())
            .context("cannot read the ground-truth trajectory")
            .map(|l| l.track)
    }

    fn read_est(&self, path: &Path) -> anyhow::Result<Track> {
        load(
            path,
            self.format,
            self.est_times.as_deref(),
            &self.bag.est(),
        )
        .context("cannot read the estimated trajectory")
        .map(|l| l.track)
    }
}

fn fit_of(align: AlignArg, scale: ScaleEstimator) -> Option<Fit> {
    match align {
        AlignArg::None => None,
        AlignArg::Se3 => Some(Fit {
            with_scale: false,
            scale,
        }),
        AlignArg::Sim3 => Some(Fit {
            with_scale: true,
            scale,
        }),
    }
}

/// The registration behind `--align` and `--robust`.
fn method_of(
    align: AlignArg,
    robust: Option<Preset>,
    seed: u64,
) -> anyhow::Result<RegistrationMethod> {
    let fit = fit_of(align, ScaleEstimator::Projection);
    Ok(match (fit, robust) {
        (None, None) => RegistrationMethod::Identity,
        (None, Some(_)) => bail!("--robust needs a registration: use --align se3 or sim3"),
        (Some(fit), None) => RegistrationMethod::LeastSquares(fit),
        (Some(fit), Some(preset)) => RegistrationMethod::Robust { preset, fit, seed },
    })
}

fn opt_json(v: Option<f64>) -> serde_json::Value {
    match v {
        Some(x) if x.is_finite() => json!(x),
        _ => serde_json::Value::Null,
    }
}

fn fmt_opt(v: Option<f64>, digits: usize) -> String {
    match v {
        Some(x) => format!("{x:.digits$}"),
        None => "–".into(),
    }
}

impl Command {
    pub fn run(self) -> anyhow::Result<ExitCode> {
        match self {
            Command::Kitti {
                gt,
                est,
                input,
                align,
                lengths,
                step,
                json,
            } => kitti(&gt, &est, &input, align, lengths, step, json),
            Command::Metrics {
                gt,
                est,
                input,
                u1,
                u2,
                frames,
                align,
                robust,
                json,
            } => metrics(
                &gt,
                &est,
                &input,
                Thresholds { u1, u2 },
                frames.as_deref(),
                align,
                &robust,
                json,
            ),
            Command::Register {
                gt,
                est,
                out,
                input,
                method,
                align,
                scale,
                seed,
                store_tf,
                use_tf,
            } => register(
                &gt,
                &est,
                &out,
                &input,
                method,
                align.into(),
                scale.into(),
                seed,
                store_tf,
                use_tf,
            ),
            Command::BenchRegistration {
                tracks,
                transforms,
                seed,
                out,
                noise,
                outliers,
                methods,
                perturb,
                check,
            } => bench_registration(
                StudyConfig {
                    tracks,
                    transforms,
                    seed,
                    outlier_percents: outliers.unwrap_or_else(|| study::OUTLIER_PERCENTS.to_vec()),
                    noise_stds: noise.unwrap_or_else(|| study::NOISE_STDS.to_vec()),
                    presets: methods.unwrap_or_else(|| Preset::ALL.to_vec()),
                    perturb: match perturb {
                        PerturbArg::Target => study::Perturb::Target,
                        PerturbArg::Source => study::Perturb::Source,
                    },
                },
                &out,
                check,
            ),
        }
    }
}

fn kitti(
    gt_path: &Path,
    est_path: &Path,
    input: &InputArgs,
    align: AlignArg,
    lengths: Option<Vec<f64>>,
    step: usize,
    json: bool,
) -> anyhow::Result<ExitCode> {
    let gt = input.read_gt(gt_path)?;
    let est = input.read_est(est_path)?;
    let method = method_of(align, None, 0)?;
    let (sync, offset) = input.sync_for(&gt, &est, align)?;
    let reg = register_associated(&gt, &est, &sync, &method)
        .with_context(|| format!("{} vs {}", gt_path.display(), est_path.display()))?;
    warn_sparse(reg.association.len(), est.len(), gt.len(), &sync);
    let cfg = KittiConfig {
        lengths: lengths.unwrap_or_else(|| KITTI_LENGTHS.to_vec()),
        step,
    };
    let a = &reg.association;
    let r = kitti_tracks(&a.reference, &a.estimate, &cfg)?;
    let shortest = cfg.lengths.iter().cloned().fold(f64::INFINITY, f64::min);
    let note = (r.segments == 0).then(|| {
        format!(
            "no segment fits: the matched ground truth's path ({:.2} m) is not longer than \
             the shortest segment length ({shortest} m); t_err and r_err are undefined \
             (use --lengths for shorter segments)",
            r.path_length
        )
    });
    if json {
        let per_length: Vec<_> = r
            .per_length
            .iter()
            .map(|l| {
                json!({
                    "length": l.length,
                    "segments": l.segments,
                    "t_err_percent": opt_json(l.t_err_percent),
                    "r_err_deg_per_100m": opt_json(l.r_err_deg_per_100m),
                })
            })
            .collect();
        let v = json!({
            "t_err_percent": opt_json(r.t_err_percent),
            "r_err_deg_per_100m": opt_json(r.r_err_deg_per_100m),
            "segments": r.segments,
            "path_length": r.path_length,
            "n_matched": a.len(),
            "lengths": cfg.lengths,
            "step": cfg.step,
            "per_length": per_length,
            "segment_errors": r.segment_errors,
            "alignment": method.describe(),
            "registration": Sim3Record::from(&reg.transform),
            "offset": offset,
            "note": note,
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!(
            "KITTI odometry metric (devkit evaluate_odometry; start every {} frames)",
            cfg.step
        );
        println!(
            "matched frames {}, ground-truth path {:.3} m, alignment {}",
            a.len(),
            r.path_length,
            method.describe()
        );
        print_offset(&offset);
        println!("segments            {}", r.segments);
        println!("t_err               {} %", fmt_opt(r.t_err_percent, 4));
        println!(
            "r_err               {} deg/100 m",
            fmt_opt(r.r_err_deg_per_100m, 4)
        );
        println!();
        println!(
            "{:>10} {:>9} {:>10} {:>16}",
            "length m", "segments", "t_err %", "r_err deg/100m"
        );
        for l in &r.per_length {
            println!(
                "{:>10} {:>9} {:>10} {:>16}",
                l.length,
                l.segments,
                fmt_opt(l.t_err_percent, 4),
                fmt_opt(l.r_err_deg_per_100m, 4)
            );
        }
    }
    if let Some(n) = note {
        eprintln!("evalctl: note: {n}");
    }
    Ok(ExitCode::SUCCESS)
}

/// The table line of the time offset used (nothing for a given 0).
fn print_offset(o: &OffsetReport) {
    match (o.coarse, o.search) {
        (Some(c), Some(m)) => println!(
            "time offset {} s (auto within ±{m} s; coarse {c:.4} s by angular-speed correlation, \
             refined by the aligned ATE)",
            o.value
        ),
        _ if o.value != 0.0 => println!("time offset {} s (given)", o.value),
        _ => {}
    }
}

/// Frame stamps from an `rgb.txt`-like file: the first number of every
/// non-comment line.
fn read_frame_stamps(path: &Path) -> anyhow::Result<Vec<f64>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read the frame list {}", path.display()))?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let first = line.split_whitespace().next().unwrap_or("");
        let t: f64 = first.parse().map_err(|_| {
            anyhow::anyhow!(
                "{}:{}: {first:?} is not a timestamp (expected \"timestamp path\" lines, as rgb.txt)",
                path.display(),
                i + 1
            )
        })?;
        out.push(t);
    }
    Ok(out)
}

#[allow(clippy::too_many_arguments)]
fn metrics(
    gt_path: &Path,
    est_path: &Path,
    input: &InputArgs,
    thresholds: Thresholds,
    frames: Option<&Path>,
    align: AlignArg,
    robust: &RobustArgs,
    json: bool,
) -> anyhow::Result<ExitCode> {
    let gt = input.read_gt(gt_path)?;
    let est = input.read_est(est_path)?;
    let (sync, offset) = input.sync_for(&gt, &est, align)?;
    let frame_stamps = frames.map(read_frame_stamps).transpose()?;
    let opts = ScoreOptions {
        sync,
        registration: method_of(align, robust.robust, robust.seed)?,
        thresholds,
        frames: frame_stamps.as_deref(),
    };
    let s = score_tracks(&gt, &est, &opts)
        .with_context(|| format!("{} vs {}", gt_path.display(), est_path.display()))?;
    let m = &s.metrics;
    warn_sparse(
        s.ate.as_ref().map_or(0, |a| a.n),
        s.n_estimate,
        gt.len(),
        &opts.sync,
    );
    if json {
        let v = json!({
            "alignment": opts.registration.describe(),
            "u1": m.u1,
            "u2": m.u2,
            "n_groundtruth": m.n_groundtruth,
            "n_estimate": s.n_estimate,
            "n_matched": m.n_matched,
            "counted": m.reference.describe(opts.sync.max_diff),
            "m1": m.m1,
            "m2_u1": m.m2_u1,
            "m2_u2": m.m2_u2,
            "m3": m.m3,
            "m3_star": m.m3_star,
            "m4": opt_json(m.m4),
            "m5": opt_json(m.m5),
            "m6": opt_json(m.m6),
            "ate": s.ate,
            "registration": Sim3Record::from(&s.transform),
            "registration_inliers": s.registration_inliers,
            "offset": offset,
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        let pct = |x: f64| format!("{:.2} %", 100.0 * x);
        println!(
            "thesis metrics (u1 = {} m, u2 = {} m, alignment {})",
            m.u1,
            m.u2,
            opts.registration.describe()
        );
        print_offset(&offset);
        // m (the denominator of M1/M3) is the ground truth's sample count, or
        // with --frames the frames inside its span; n those with an estimate
        // pose (one each): label both as what they are.
        let matched = s.ate.as_ref().map_or(0, |a| a.n);
        match (frames, m.reference) {
            (Some(p), ReferenceKind::Frames) => println!(
                "m = {} frames of {} inside the ground truth's span (ground truth {} poses), \
                 estimate {} poses, matched {matched}, n = {} frames with an estimate",
                m.n_groundtruth,
                p.display(),
                gt.len(),
                s.n_estimate,
                m.n_matched
            ),
            _ => println!(
                "m = ground truth {} poses, estimate {} poses, matched {matched}, \
                 n = {} samples with an estimate",
                m.n_groundtruth, s.n_estimate, m.n_matched
            ),
        }
        println!("M1  tracked time             {}", pct(m.m1));
        println!(
            "M2  d ≤ u1 / d ≤ u2          {} / {}",
            pct(m.m2_u1),
            pct(m.m2_u2)
        );
        println!("M3  quality score (0–5)      {:.4}", m.m3);
        println!("M3* quality while tracking   {:.4}", m.m3_star);
        println!("M4  mean position error      {} m", fmt_opt(m.m4, 6));
        println!("M5  initialisation time      {} s", fmt_opt(m.m5, 3));
        println!("M6  time to convergence      {} s", fmt_opt(m.m6, 3));
        if let Some(a) = &s.ate {
            println!(
                "ATE rmse {:.6} m, mean {:.6}, median {:.6}, std {:.6}, min {:.6}, max {:.6} (n = {})",
                a.rmse, a.mean, a.median, a.std, a.min, a.max, a.n
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// Read a transform stored by `--store-tf`, refusing one that is not a similarity.
fn read_tf(path: &Path) -> anyhow::Result<Sim3> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read the transform file {}", path.display()))?;
    let rec: Sim3Record = serde_json::from_str(&text).with_context(|| {
        format!(
            "{}: not a transform (expected JSON with rotation [[3×3]], translation [3], scale)",
            path.display()
        )
    })?;
    let r = nalgebra::Matrix3::from_fn(|i, j| rec.rotation[i][j]);
    let orth = (r.transpose() * r - nalgebra::Matrix3::identity()).norm();
    let finite = r
        .iter()
        .chain(rec.translation.iter())
        .all(|x| x.is_finite());
    if !finite || orth > 1e-6 || r.determinant() < 0.0 {
        bail!(
            "{}: the rotation is not a proper rotation matrix (‖RᵀR − I‖ = {orth:.2e}, det = {:.6})",
            path.display(),
            r.determinant()
        );
    }
    if !(rec.scale.is_finite() && rec.scale > 0.0) {
        bail!(
            "{}: the scale must be a positive number, got {}",
            path.display(),
            rec.scale
        );
    }
    Ok(Sim3::from(&rec))
}

#[allow(clippy::too_many_arguments)]
fn register(
    gt_path: &Path,
    est_path: &Path,
    out: &Path,
    input: &InputArgs,
    preset: Preset,
    align: AlignArg,
    scale: ScaleEstimator,
    seed: u64,
    store_tf: Option<PathBuf>,
    use_tf: Option<PathBuf>,
) -> anyhow::Result<ExitCode> {
    let est = input.read_est(est_path)?;
    let (tf, matched, inliers, method_name) = if let Some(p) = &use_tf {
        (read_tf(p)?, None, None, format!("given ({})", p.display()))
    } else {
        let gt = input.read_gt(gt_path)?;
        // `RegisterAlignArg` has no `none`, so this cannot fail from the CLI.
        let Some(fit) = fit_of(align, scale) else {
            bail!("register needs a registration: use --align se3 or sim3 (or --use-tf)");
        };
        let method = RegistrationMethod::Robust { preset, fit, seed };
        let (sync, _) = input.sync_for(&gt, &est, align)?;
        let reg = register_associated(&gt, &est, &sync, &method)
            .with_context(|| format!("{} vs {}", gt_path.display(), est_path.display()))?;
        warn_sparse(reg.association.len(), est.len(), gt.len(), &sync);
        (
            reg.transform,
            Some(reg.association.len()),
            Some(reg.inliers),
            method.describe(),
        )
    };
    let registered = est.transformed(&tf);
    write_atomic(
        out,
        posetools::io::to_string(&registered, posetools::io::Format::Tum).as_bytes(),
    )
    .with_context(|| format!("cannot write {}", out.display()))?;
    if let Some(p) = &store_tf {
        let mut v = serde_json::to_value(Sim3Record::from(&tf))?;
        if let Some(obj) = v.as_object_mut() {
            obj.insert("method".into(), json!(method_name));
            obj.insert("n_matched".into(), json!(matched));
            obj.insert("n_inliers".into(), json!(inliers));
        }
        write_json_atomic(p, &v).with_context(|| format!("cannot write {}", p.display()))?;
    }
    eprintln!(
        "evalctl: registered {} poses with {method_name} (scale {:.6}, rotation {:.4}°){} → {}",
        registered.len(),
        tf.scale,
        tf.angle_deg(),
        match (matched, inliers) {
            (Some(m), Some(i)) => format!(", {i} of {m} matched pairs used"),
            _ => String::new(),
        },
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}

static STOP: AtomicBool = AtomicBool::new(false);

extern "C" fn on_sigint(_: libc::c_int) {
    // Only an atomic store: async-signal-safe.
    STOP.store(true, Ordering::SeqCst);
}

/// Ctrl-C stops the study after the trials in flight; the partial result is
/// still written, marked interrupted.
fn install_stop_handler() {
    use nix::sys::signal::{sigaction, SaFlags, SigAction, SigHandler, SigSet, Signal};
    let action = SigAction::new(
        SigHandler::Handler(on_sigint),
        SaFlags::SA_RESTART,
        SigSet::empty(),
    );
    for sig in [Signal::SIGINT, Signal::SIGTERM] {
        // SAFETY: the handler only stores to an atomic.
        let _ = unsafe { sigaction(sig, &action) };
    }
}

fn bench_registration(cfg: StudyConfig, out: &Path, check: bool) -> anyhow::Result<ExitCode> {
    if cfg.tracks == 0 || cfg.transforms == 0 {
        bail!("--tracks and --transforms must be at least 1");
    }
    if cfg.noise_stds.iter().any(|s| !(s.is_finite() && *s >= 0.0)) {
        bail!("--noise values must be non-negative numbers of metres");
    }
    if cfg
        .outlier_percents
        .iter()
        .any(|p| !(p.is_finite() && (0.0..=100.0).contains(p)))
    {
        bail!("--outliers values must be percentages in [0, 100]");
    }
    install_stop_handler();
    let total = (cfg.tracks * cfg.transforms) as u64;
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} trials (eta {eta})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_prefix("bench-registration");
    let started = std::time::Instant::now();
    let result = study::run(&cfg, &|| bar.inc(1), &STOP);
    bar.finish_and_clear();
    let secs = started.elapsed().as_secs_f64();

    let files = study::write_outputs(&result, out)?;
    let summary = tables::summary_markdown(&result);
    println!("{summary}");
    eprintln!(
        "evalctl: {} trials × {} cells in {secs:.1} s on {} threads; wrote {} files to {}",
        result.cells.first().map(|c| c.trials).unwrap_or(0),
        result.cells.len(),
        rayon::current_num_threads(),
        files.len(),
        out.display()
    );
    if result.interrupted {
        eprintln!("evalctl: interrupted — the tables cover the trials finished so far");
        return Ok(ExitCode::from(130));
    }
    if check && tables::findings(&result).iter().any(|f| !f.holds) {
        eprintln!("evalctl: at least one finding of the appendix does not hold (see summary.md)");
        return Ok(ExitCode::FAILURE);
    }
    Ok(ExitCode::SUCCESS)
}

//! Scoring commands: `kitti`, `metrics`, `register` — their argument types
//! and the calls into [`crate::scoring`] (reading, association, registration
//! and the metrics are `posetools` behind it). Ground truth comes first, like evo.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Subcommand, ValueEnum};
use posetools::metrics::kitti::{KittiConfig, KITTI_LENGTHS, KITTI_STEP};
use posetools::metrics::thesis::{Thresholds, DEFAULT_U1, DEFAULT_U2};
use posetools::offset::OffsetSpec;
use posetools::register::presets::Preset;
use posetools::register::scale::ScaleEstimator;
use posetools::sync::DEFAULT_MAX_DIFF;

use super::input::{AlignArg, BagArgs, FormatArg, SyncArg};
use crate::scoring::register::RegisterOptions;
use crate::scoring::thesis_metrics::MetricsOptions;
use crate::scoring::{self, PairInput};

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
        #[arg(long, value_parser = AlignArg::among(AlignArg::REGISTRATIONS), default_value = "none")]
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
        #[arg(long, value_parser = AlignArg::among(AlignArg::REGISTRATIONS), default_value = "sim3")]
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
        #[arg(long, value_parser = AlignArg::among(AlignArg::ESTIMATED), default_value = "sim3")]
        align: AlignArg,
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

pub(crate) fn parse_preset(s: &str) -> Result<Preset, String> {
    s.parse()
}

impl InputArgs {
    /// The library's reading and association of the options.
    fn pair_input(&self) -> PairInput {
        PairInput {
            format: self.format.format(),
            gt_selection: self.bag.gt(),
            est_selection: self.bag.est(),
            sync: self.sync.method(),
            max_diff: self.max_diff,
            offset: self.offset,
            gt_times: self.gt_times.clone(),
            est_times: self.est_times.clone(),
        }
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
            } => {
                let cfg = KittiConfig {
                    lengths: lengths.unwrap_or_else(|| KITTI_LENGTHS.to_vec()),
                    step,
                };
                let fit = align.fit(ScaleEstimator::Projection)?;
                scoring::kitti::kitti(
                    &gt,
                    &est,
                    &input.pair_input(),
                    fit,
                    &cfg,
                    json,
                    &mut super::print::Stdout,
                )?;
            }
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
            } => {
                let options = MetricsOptions {
                    thresholds: Thresholds { u1, u2 },
                    frames: frames.as_deref(),
                    fit: align.fit(ScaleEstimator::Projection)?,
                    robust: robust.robust,
                    seed: robust.seed,
                };
                scoring::thesis_metrics::metrics(
                    &gt,
                    &est,
                    &input.pair_input(),
                    options,
                    json,
                    &mut super::print::Stdout,
                )?;
            }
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
            } => {
                let options = RegisterOptions {
                    preset: method,
                    fit: align.fit(scale.into())?,
                    seed,
                    store_tf,
                    use_tf,
                };
                scoring::register::register(&gt, &est, &out, &input.pair_input(), &options)?;
            }
        }
        Ok(ExitCode::SUCCESS)
    }
}

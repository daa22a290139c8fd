//! Analysis commands: `evalctl ape`, `evalctl rpe` (their argument types;
//! the measurement is [`crate::scoring::pose_error`], ground truth first like
//! evo) and `evalctl convert` (dispatched here, its arguments in
//! [`super::convert`]); how a track is read (format, recording topics) and
//! `--align`/`--sync` are [`super::input`].

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::bail;
use clap::{Args, Subcommand, ValueEnum};
use posetools::io::bag::Selection;
use posetools::io::Loaded;
use posetools::metrics::rpe::DeltaUnit;
use posetools::metrics::{Plane, PoseRelation, PrepareOptions};
use posetools::offset::OffsetSpec;
use posetools::register::align::{AlignMode, AlignWindow};
use posetools::register::presets::Preset;
use posetools::sync::{SyncMethod, SyncOptions};

pub use super::input::FormatArg;
use super::input::{load, AlignArg, BagArgs, SyncArg};
use crate::scoring::pose_error::{self, Request, RpePairs};

/// Analysis subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Absolute pose error of an estimate against a ground truth (evo_ape semantics).
    Ape(ApeArgs),
    /// Relative pose error over pose pairs `delta` apart (evo_rpe semantics).
    Rpe(RpeArgs),
    /// Write any track evalctl reads (text, or a topic of a ROS 1/ROS 2 bag or
    /// MCAP file) as a text track (TUM, KITTI or EuRoC csv).
    Convert(super::convert::ConvertArgs),
}

/// Options shared by ape and rpe.
#[derive(Debug, Args)]
pub struct CommonArgs {
    /// Ground-truth trajectory: a file (TUM, KITTI, EuRoC csv) or a recording
    /// (ROS 1 bag, ROS 2 bag folder, MCAP: with --gt-topic).
    pub gt: PathBuf,
    /// Estimated trajectory (as GT; may be the same recording, with --est-topic).
    pub est: PathBuf,
    /// Alignment applied to the estimate before measuring.
    #[arg(long, value_enum, default_value_t = AlignArg::None)]
    pub align: AlignArg,
    /// Estimate the alignment from the first N matched poses only (evo --n_to_align).
    #[arg(long, value_name = "N", conflicts_with = "align_first_seconds")]
    pub align_first: Option<usize>,
    /// Estimate the alignment from the matched poses of the first T seconds only.
    #[arg(long, value_name = "T")]
    pub align_first_seconds: Option<f64>,
    /// Robust registration preset for --align se3|sim3 (e.g. ls-star, gransac-5cm).
    #[arg(long, value_name = "PRESET")]
    pub robust: Option<String>,
    /// Seed of the robust registration's random sampling.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Time association method.
    #[arg(long, value_enum, default_value_t = SyncArg::Nearest)]
    pub sync: SyncArg,
    /// Largest time difference of an associated pair (seconds; evo --t_max_diff).
    #[arg(long, default_value_t = posetools::sync::DEFAULT_MAX_DIFF, value_name = "S")]
    pub max_diff: f64,
    /// Added to the estimate's timestamps before matching (seconds; evo --t_offset),
    /// or `auto` / `auto:MAX_S`: estimate it within ±MAX_S (default 1 s) by
    /// angular-speed correlation, refined by minimising the aligned ATE.
    #[arg(
        long,
        default_value = "0",
        value_name = "S|auto[:MAX_S]",
        value_parser = parse_offset,
        allow_negative_numbers = true
    )]
    pub offset: OffsetSpec,
    /// Interpolation: largest ground-truth gap to interpolate across (seconds;
    /// default 4× the median ground-truth interval).
    #[arg(long, value_name = "S")]
    pub max_gap: Option<f64>,
    /// Use ground truth from this absolute time on (seconds).
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub t_start: Option<f64>,
    /// Use ground truth up to this absolute time (seconds).
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub t_end: Option<f64>,
    /// Project both tracks onto a plane after alignment.
    #[arg(long, value_enum)]
    pub project_to_plane: Option<PlaneArg>,
    /// Which error is measured.
    #[arg(long, value_enum, default_value_t = RelationArg::Trans)]
    pub relation: RelationArg,
    /// File format of both files (auto: detect by magic bytes, layout, content).
    #[arg(long, value_enum, default_value_t = FormatArg::Auto)]
    pub format: FormatArg,
    #[command(flatten)]
    pub bag: BagArgs,
    /// KITTI ground truth: its times.txt (seconds per pose; else time = frame index).
    #[arg(long, value_name = "FILE")]
    pub gt_times: Option<PathBuf>,
    /// KITTI estimate: its times.txt (seconds per pose; else time = frame index).
    #[arg(long, value_name = "FILE")]
    pub est_times: Option<PathBuf>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Write the whole aligned estimate (TUM format) to this file.
    #[arg(long, value_name = "FILE")]
    pub save_registered: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct ApeArgs {
    #[command(flatten)]
    pub common: CommonArgs,
}

#[derive(Debug, Args)]
pub struct RpeArgs {
    #[command(flatten)]
    pub common: CommonArgs,
    /// Distance between the poses of a pair, in --delta-unit.
    #[arg(long, default_value_t = 1.0)]
    pub delta: f64,
    /// Unit of --delta: frames, metres, seconds, degrees, radians (evo's
    /// spellings `d` and `r` are accepted for deg and rad).
    #[arg(long, value_enum, default_value_t = DeltaUnitArg::F)]
    pub delta_unit: DeltaUnitArg,
    /// Use all pairs `delta` apart instead of consecutive ones.
    #[arg(long)]
    pub all_pairs: bool,
    /// Select the pairs on the ground truth instead of the estimate.
    #[arg(long)]
    pub pairs_from_reference: bool,
    /// Relative tolerance of metre/second/angle deltas (evo --delta_tol).
    #[arg(long, default_value_t = 0.1)]
    pub delta_tol: f64,
    /// Use the TUM benchmark's evaluate_rpe.py --fixed_delta semantics instead of
    /// evo's (raw estimate, no association or alignment; translation and rotation).
    #[arg(long)]
    pub tum_fixed_delta: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PlaneArg {
    Xy,
    Xz,
    Yz,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RelationArg {
    Trans,
    Rot,
    Full,
    AngleDeg,
    AngleRad,
    PointDistance,
    X,
    Y,
    Z,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DeltaUnitArg {
    /// frames
    F,
    /// metres
    M,
    /// seconds
    S,
    /// degrees
    #[value(alias = "d")]
    Deg,
    /// radians
    #[value(alias = "r")]
    Rad,
}

impl Command {
    pub fn run(self) -> anyhow::Result<ExitCode> {
        match self {
            Command::Ape(a) => run_ape(a),
            Command::Rpe(a) => run_rpe(a),
            Command::Convert(a) => super::convert::run(a),
        }
    }
}

fn relation(r: RelationArg) -> PoseRelation {
    match r {
        RelationArg::Trans => PoseRelation::Trans,
        RelationArg::Rot => PoseRelation::Rot,
        RelationArg::Full => PoseRelation::Full,
        RelationArg::AngleDeg => PoseRelation::AngleDeg,
        RelationArg::AngleRad => PoseRelation::AngleRad,
        RelationArg::PointDistance => PoseRelation::PointDistance,
        RelationArg::X => PoseRelation::X,
        RelationArg::Y => PoseRelation::Y,
        RelationArg::Z => PoseRelation::Z,
    }
}

/// Read one trajectory as the analysis commands do (also `evalctl plot`).
pub(crate) fn load_one(
    path: &Path,
    format: FormatArg,
    times: Option<&Path>,
    sel: &Selection,
) -> anyhow::Result<Loaded> {
    load(path, format, times, sel)
}

fn prepare_options(c: &CommonArgs) -> anyhow::Result<PrepareOptions> {
    let robust = match &c.robust {
        Some(name) => Some(name.parse::<Preset>().map_err(anyhow::Error::msg)?),
        None => None,
    };
    let align = c.align.mode();
    if robust.is_some() && !matches!(align, AlignMode::Se3 | AlignMode::Sim3) {
        bail!("--robust needs --align se3 or --align sim3");
    }
    if !(c.max_diff.is_finite() && c.max_diff >= 0.0) {
        bail!("--max-diff must be a non-negative number of seconds");
    }
    Ok(PrepareOptions {
        sync: SyncOptions {
            method: match c.sync {
                SyncArg::Nearest => SyncMethod::Nearest,
                SyncArg::OneToOne => SyncMethod::OneToOne,
                SyncArg::Interpolate => SyncMethod::Interpolate,
            },
            max_diff: c.max_diff,
            offset: match c.offset {
                OffsetSpec::Fixed(v) => v,
                OffsetSpec::Auto { .. } => 0.0, // resolved by resolve_offset()
            },
            max_gap: c.max_gap,
        },
        t_start: c.t_start,
        t_end: c.t_end,
        align,
        align_window: match (c.align_first, c.align_first_seconds) {
            (Some(n), _) => AlignWindow::FirstN(n),
            (None, Some(t)) => AlignWindow::FirstSeconds(t),
            _ => AlignWindow::All,
        },
        robust,
        seed: c.seed,
        project: c.project_to_plane.map(|p| match p {
            PlaneArg::Xy => Plane::Xy,
            PlaneArg::Xz => Plane::Xz,
            PlaneArg::Yz => Plane::Yz,
        }),
    })
}

/// Parse `--offset`: seconds, `auto` or `auto:MAX_S`.
pub(crate) fn parse_offset(s: &str) -> Result<OffsetSpec, String> {
    s.parse()
}

impl CommonArgs {
    /// The library's request of the options (the preparation is
    /// [`prepare_options`]).
    fn request(&self) -> Request {
        Request {
            gt: self.gt.clone(),
            est: self.est.clone(),
            format: self.format.format(),
            gt_selection: self.bag.gt(),
            est_selection: self.bag.est(),
            gt_times: self.gt_times.clone(),
            est_times: self.est_times.clone(),
            offset: self.offset,
            relation: relation(self.relation),
            save_registered: self.save_registered.clone(),
            json: self.json,
        }
    }
}

fn run_ape(a: ApeArgs) -> anyhow::Result<ExitCode> {
    let c = &a.common;
    let opts = prepare_options(c)?;
    pose_error::ape(&c.request(), opts, &mut std::io::stdout().lock())?;
    Ok(ExitCode::SUCCESS)
}

fn run_rpe(a: RpeArgs) -> anyhow::Result<ExitCode> {
    let c = &a.common;
    let opts = prepare_options(c)?;
    let unit = match a.delta_unit {
        DeltaUnitArg::F => DeltaUnit::Frames,
        DeltaUnitArg::M => DeltaUnit::Meters,
        DeltaUnitArg::S => DeltaUnit::Seconds,
        DeltaUnitArg::Deg => DeltaUnit::Degrees,
        DeltaUnitArg::Rad => DeltaUnit::Radians,
    };
    let pairs = RpePairs {
        delta: a.delta,
        unit,
        all_pairs: a.all_pairs,
        pairs_from_reference: a.pairs_from_reference,
        delta_tol: a.delta_tol,
        tum_fixed_delta: a.tum_fixed_delta,
    };
    pose_error::rpe(&c.request(), &pairs, opts, &mut std::io::stdout().lock())?;
    Ok(ExitCode::SUCCESS)
}

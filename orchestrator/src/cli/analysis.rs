//! Analysis commands: `evalctl ape`, `evalctl rpe` (thin wrappers over
//! `posetools`, ground truth first like evo) and `evalctl bench analysis`
//! (whole-process timings beside evo).

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{bail, Context};
use clap::{Args, Subcommand, ValueEnum};
use posetools::io::{self, Format, Loaded};
use posetools::metrics::rpe::{self, DeltaUnit, RpeOptions};
use posetools::metrics::{ape, prepare, Plane, PoseRelation, PrepareOptions, Prepared};
use posetools::register::align::{AlignMode, AlignWindow};
use posetools::register::presets::Preset;
use posetools::register::Sim3Record;
use posetools::stats::Statistics;
use posetools::sync::{SyncMethod, SyncOptions};
use posetools::Track;
use serde::Serialize;

use crate::fsutil::write_atomic;

/// Analysis subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Absolute pose error of an estimate against a ground truth (evo_ape semantics).
    Ape(ApeArgs),
    /// Relative pose error over pose pairs `delta` apart (evo_rpe semantics).
    Rpe(RpeArgs),
    /// Benchmarks (whole processes, release build).
    #[command(subcommand)]
    Bench(BenchCommand),
}

/// Options shared by ape and rpe.
#[derive(Debug, Args)]
pub struct CommonArgs {
    /// Ground-truth trajectory file.
    pub gt: PathBuf,
    /// Estimated trajectory file.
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
    /// Added to the estimate's timestamps before matching (seconds; evo --t_offset).
    #[arg(
        long,
        default_value_t = 0.0,
        value_name = "S",
        allow_negative_numbers = true
    )]
    pub offset: f64,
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
    /// File format of both files (auto: detect by content).
    #[arg(long, value_enum, default_value_t = FormatArg::Auto)]
    pub format: FormatArg,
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
    /// Unit of --delta: frames, metres, seconds, degrees, radians.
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

#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// Time ape/rpe on generated 10k/100k/1M-pose TUM pairs beside evo 1.38.1.
    Analysis(BenchArgs),
}

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Track sizes to generate.
    #[arg(long, value_delimiter = ',', default_value = "10000,100000,1000000")]
    pub sizes: Vec<usize>,
    /// Working directory for the generated files.
    #[arg(long, default_value = "target/bench-analysis")]
    pub dir: PathBuf,
    /// Python virtual environment holding evo (created with evo==1.38.1 if missing).
    #[arg(long, default_value = "/work/venv-evo")]
    pub evo_venv: PathBuf,
    /// Skip evo (only time evalctl).
    #[arg(long)]
    pub no_evo: bool,
    /// Skip evo runs on tracks larger than this (they take minutes).
    #[arg(long, default_value_t = 1_000_000)]
    pub evo_max_size: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AlignArg {
    None,
    Origin,
    Se3,
    Sim3,
    Scale,
    Posyaw,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SyncArg {
    Nearest,
    OneToOne,
    Interpolate,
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
pub enum FormatArg {
    Auto,
    Tum,
    Kitti,
    Euroc,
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
            Command::Bench(BenchCommand::Analysis(b)) => run_bench(b),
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

fn load_one(path: &Path, format: FormatArg) -> anyhow::Result<Loaded> {
    let f = match format {
        FormatArg::Auto => None,
        FormatArg::Tum => Some(Format::Tum),
        FormatArg::Kitti => Some(Format::Kitti),
        FormatArg::Euroc => Some(Format::Euroc),
    };
    let loaded = io::read(path, f)?;
    for w in &loaded.warnings {
        eprintln!("evalctl: warning: {}: {w}", path.display());
    }
    Ok(loaded)
}

/// Read both files (in parallel: parsing dominates on large tracks).
fn load_pair(c: &CommonArgs) -> anyhow::Result<(Track, Track)> {
    let (gt, est) = std::thread::scope(|s| {
        let g = s.spawn(|| load_one(&c.gt, c.format));
        let e = load_one(&c.est, c.format);
        let g = g
            .join()
            .map_err(|_| anyhow::anyhow!("reader thread panicked"));
        (g, e)
    });
    Ok((gt??.track, est?.track))
}

fn prepare_options(c: &CommonArgs) -> anyhow::Result<PrepareOptions> {
    let robust = match &c.robust {
        Some(name) => Some(name.parse::<Preset>().map_err(anyhow::Error::msg)?),
        None => None,
    };
    let align = match c.align {
        AlignArg::None => AlignMode::None,
        AlignArg::Origin => AlignMode::Origin,
        AlignArg::Se3 => AlignMode::Se3,
        AlignArg::Sim3 => AlignMode::Sim3,
        AlignArg::Scale => AlignMode::Scale,
        AlignArg::Posyaw => AlignMode::PosYaw,
    };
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
            offset: c.offset,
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

/// The `--json` object of ape/rpe.
#[derive(Debug, Serialize)]
struct Report<'a> {
    metric: &'static str,
    relation: PoseRelation,
    unit: &'static str,
    #[serde(flatten)]
    stats: Statistics,
    matched: usize,
    n_groundtruth: usize,
    n_estimate: usize,
    alignment_mode: &'static str,
    alignment: Sim3Record,
    #[serde(skip_serializing_if = "Option::is_none")]
    delta: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    delta_unit: Option<DeltaUnit>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pairs: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    rotation: Option<&'a Statistics>,
}

fn print_report(r: &Report, json: bool) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    if json {
        serde_json::to_writer(&mut out, r)?;
        writeln!(out)?;
        return Ok(());
    }
    let unit = if r.unit.is_empty() {
        String::new()
    } else {
        format!(" ({})", r.unit)
    };
    writeln!(
        out,
        "{} w.r.t. {:?}{unit}, alignment {}",
        r.metric, r.relation, r.alignment_mode
    )?;
    writeln!(
        out,
        "matched {} of {} estimate / {} ground-truth poses{}",
        r.matched,
        r.n_estimate,
        r.n_groundtruth,
        r.pairs.map(|p| format!(", {p} pairs")).unwrap_or_default()
    )?;
    if r.alignment_mode != "none" {
        let a = &r.alignment;
        writeln!(
            out,
            "alignment: scale {:.9}, t [{:.6} {:.6} {:.6}]",
            a.scale, a.translation[0], a.translation[1], a.translation[2]
        )?;
        for row in &a.rotation {
            writeln!(
                out,
                "  R  [{:10.6} {:10.6} {:10.6}]",
                row[0], row[1], row[2]
            )?;
        }
    }
    let s = &r.stats;
    for (name, v) in [
        ("rmse", s.rmse),
        ("mean", s.mean),
        ("median", s.median),
        ("std", s.std),
        ("min", s.min),
        ("max", s.max),
        ("sse", s.sse),
    ] {
        writeln!(out, "  {name:>7}  {v:.9}")?;
    }
    if let Some(rot) = r.rotation {
        writeln!(
            out,
            "rotation error (deg): rmse {:.9}, mean {:.9}, median {:.9}",
            rot.rmse.to_degrees(),
            rot.mean.to_degrees(),
            rot.median.to_degrees()
        )?;
    }
    writeln!(out, "  {:>7}  {}", "n", s.n)?;
    Ok(())
}

fn save_registered(c: &CommonArgs, est: &Track, p: &Prepared) -> anyhow::Result<()> {
    if let Some(path) = &c.save_registered {
        let mut whole = est.transformed(&p.alignment);
        if let Some(plane) = prepare_options(c)?.project {
            plane.project(&mut whole);
        }
        write_atomic(path, io::tum::to_string(&whole).as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(())
}

fn run_ape(a: ApeArgs) -> anyhow::Result<ExitCode> {
    let c = &a.common;
    let opts = prepare_options(c)?;
    let (gt, est) = load_pair(c)?;
    let p = prepare(&gt, &est, &opts)
        .with_context(|| format!("{} vs {}", c.gt.display(), c.est.display()))?;
    let rel = relation(c.relation);
    let series = ape::ape(&p.association, rel)?;
    save_registered(c, &est, &p)?;
    print_report(
        &Report {
            metric: "APE",
            relation: rel,
            unit: rel.unit(),
            stats: series.stats,
            matched: p.association.len(),
            n_groundtruth: gt.len(),
            n_estimate: est.len(),
            alignment_mode: opts.align.name(),
            alignment: Sim3Record::from(&p.alignment),
            delta: None,
            delta_unit: None,
            pairs: None,
            rotation: None,
        },
        c.json,
    )?;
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
    let (gt, est) = load_pair(c)?;
    let rel = relation(c.relation);
    if a.tum_fixed_delta {
        let r = rpe::tum_fixed_delta(&gt, &est, a.delta, unit, c.offset, 1.0)?;
        print_report(
            &Report {
                metric: "RPE (TUM evaluate_rpe.py --fixed_delta)",
                relation: PoseRelation::Trans,
                unit: "m",
                stats: r.trans.stats,
                matched: r.pairs.len(),
                n_groundtruth: gt.len(),
                n_estimate: est.len(),
                alignment_mode: "none",
                alignment: Sim3Record::from(&posetools::Sim3::identity()),
                delta: Some(a.delta),
                delta_unit: Some(unit),
                pairs: Some(r.pairs.len()),
                rotation: Some(&r.rot.stats),
            },
            c.json,
        )?;
        return Ok(ExitCode::SUCCESS);
    }
    let p = prepare(&gt, &est, &opts)
        .with_context(|| format!("{} vs {}", c.gt.display(), c.est.display()))?;
    let ro = RpeOptions {
        delta: a.delta,
        unit,
        all_pairs: a.all_pairs,
        pairs_from_reference: a.pairs_from_reference,
        rel_tol: a.delta_tol,
        relation: rel,
    };
    let (series, pairs) = rpe::rpe(&p.association, &ro)?;
    save_registered(c, &est, &p)?;
    print_report(
        &Report {
            metric: "RPE",
            relation: rel,
            unit: rel.unit(),
            stats: series.stats,
            matched: p.association.len(),
            n_groundtruth: gt.len(),
            n_estimate: est.len(),
            alignment_mode: opts.align.name(),
            alignment: Sim3Record::from(&p.alignment),
            delta: Some(a.delta),
            delta_unit: Some(unit),
            pairs: Some(pairs.len()),
            rotation: None,
        },
        c.json,
    )?;
    Ok(ExitCode::SUCCESS)
}

fn run_bench(_b: BenchArgs) -> anyhow::Result<ExitCode> {
    let _ = Instant::now();
    bail!("not implemented yet")
}

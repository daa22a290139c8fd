//! Analysis commands: `evalctl ape`, `evalctl rpe` (thin wrappers over
//! `posetools`, ground truth first like evo); `evalctl bench analysis` and
//! `evalctl convert` are dispatched here and live in [`super::bench`] and
//! [`super::convert`]; how a track is read (format, recording topics) is
//! [`super::input`].

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context};
use clap::{Args, Subcommand, ValueEnum};
use posetools::io::bag::Selection;
use posetools::io::Loaded;
use posetools::metrics::rpe::{self, DeltaUnit, RpeOptions};
use posetools::metrics::{ape, prepare_owned, Plane, PoseRelation, PrepareOptions, Prepared};
use posetools::offset::{OffsetReport, OffsetSpec};
use posetools::register::align::{AlignMode, AlignWindow};
use posetools::register::presets::Preset;
use posetools::register::umeyama::ShapeKind;
use posetools::register::Sim3Record;
use posetools::stats::Statistics;
use posetools::sync::{SyncMethod, SyncOptions};
use posetools::Track;
use serde::Serialize;

pub use super::input::FormatArg;
use super::input::{load, BagArgs};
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

#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// Time ape/rpe on generated 10k/100k/1M-pose TUM pairs beside evo 1.38.1.
    Analysis(super::bench::BenchArgs),
    /// The cost of the resource sampler (run.json `resources`, resources.csv)
    /// to a CPU-bound local runner: runs with and without it, alternating.
    Sampling(super::bench::SamplingArgs),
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

impl AlignArg {
    /// The posetools alignment of the option.
    pub fn mode(self) -> AlignMode {
        match self {
            AlignArg::None => AlignMode::None,
            AlignArg::Origin => AlignMode::Origin,
            AlignArg::Se3 => AlignMode::Se3,
            AlignArg::Sim3 => AlignMode::Sim3,
            AlignArg::Scale => AlignMode::Scale,
            AlignArg::Posyaw => AlignMode::PosYaw,
        }
    }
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
            Command::Bench(BenchCommand::Analysis(b)) => super::bench::run_bench(b),
            Command::Bench(BenchCommand::Sampling(b)) => super::bench::run_sampling(b),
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

/// Read both files (in parallel: parsing dominates on large tracks).
fn load_pair(c: &CommonArgs) -> anyhow::Result<(Track, Track)> {
    let (gt, est) = std::thread::scope(|s| {
        let (gsel, esel) = (c.bag.gt(), c.bag.est());
        let g = s.spawn(move || load_one(&c.gt, c.format, c.gt_times.as_deref(), &gsel));
        let e = load_one(&c.est, c.format, c.est_times.as_deref(), &esel);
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
    /// The time offset used (`value`, `method` fixed|auto, `coarse`, `search`).
    offset: OffsetReport,
    /// Shape of the positions the alignment was fitted on (`kind`, `spreads`).
    #[serde(skip_serializing_if = "Option::is_none")]
    geometry: Option<posetools::register::umeyama::Shape>,
    #[serde(skip_serializing_if = "Option::is_none")]
    delta: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    delta_unit: Option<DeltaUnit>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pairs: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    rotation: Option<RotationStats<'a>>,
}

/// The rotation error of `rpe --tum-fixed-delta`, with its unit: radians in
/// JSON (as computed; the table prints degrees), so the object says so.
#[derive(Debug, Serialize)]
struct RotationStats<'a> {
    unit: &'static str,
    #[serde(flatten)]
    stats: &'a Statistics,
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
    let rel = serde_json::to_value(r.relation)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default();
    writeln!(
        out,
        "{} w.r.t. {rel}{unit}, alignment {}",
        r.metric, r.alignment_mode
    )?;
    writeln!(
        out,
        "matched {} of {} estimate / {} ground-truth poses{}",
        r.matched,
        r.n_estimate,
        r.n_groundtruth,
        r.pairs.map(|p| format!(", {p} pairs")).unwrap_or_default()
    )?;
    let o = &r.offset;
    match (o.coarse, o.search) {
        (Some(coarse), Some(search)) => writeln!(
            out,
            "time offset: {} s (auto within ±{search} s; coarse {coarse:.4} s by angular-speed \
             correlation{}, refined by the aligned ATE)",
            o.value,
            o.correlation
                .map(|r| format!(" {r:.3}"))
                .unwrap_or_default()
        )?,
        _ if o.value != 0.0 => writeln!(out, "time offset: {} s (given)", o.value)?,
        _ => {}
    }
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
        if let Some(g) = r.geometry.filter(|g| g.kind == ShapeKind::Planar) {
            writeln!(
                out,
                "note: the aligned estimate positions are planar (principal spreads {:.3e} {:.3e} \
                 {:.3e} m); the alignment is still unique (Umeyama 1991: rank ≥ 2)",
                g.spreads[0], g.spreads[1], g.spreads[2]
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
    if let Some(RotationStats { stats: rot, .. }) = r.rotation {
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

fn save_registered(c: &CommonArgs, est: Option<&Track>, p: &Prepared) -> anyhow::Result<()> {
    if let (Some(path), Some(est)) = (&c.save_registered, est) {
        let mut whole = est.transformed(&p.alignment);
        if let Some(plane) = prepare_options(c)?.project {
            plane.project(&mut whole);
        }
        write_atomic(path, posetools::io::tum::to_string(&whole).as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(())
}

/// Parse `--offset`: seconds, `auto` or `auto:MAX_S`.
pub(crate) fn parse_offset(s: &str) -> Result<OffsetSpec, String> {
    s.parse()
}

/// Resolve `--offset auto[:MAX_S]` on the loaded tracks (the ground truth
/// cropped to --t-start/--t-end like the evaluation), set it into `opts`, and
/// return what was used. The fine stage aligns SE3 when the evaluation does,
/// else Sim3 (an offset needs an alignment, whatever the evaluation's).
pub(crate) fn resolve_offset(
    spec: OffsetSpec,
    gt: &Track,
    est: &Track,
    opts: &mut PrepareOptions,
) -> anyhow::Result<OffsetReport> {
    Ok(posetools::offset::resolve(spec, gt, est, opts)?)
}

/// Estimate poses that can match at all: all of them, or with `--t-start` /
/// `--t-end` those whose stamp (+ offset) lies in the window (± max-diff), so a
/// deliberate window does not count as a poor match.
fn matchable(est: &Track, opts: &PrepareOptions) -> usize {
    if opts.t_start.is_none() && opts.t_end.is_none() {
        return est.len();
    }
    let lo = opts.t_start.unwrap_or(f64::NEG_INFINITY) - opts.sync.max_diff;
    let hi = opts.t_end.unwrap_or(f64::INFINITY) + opts.sync.max_diff;
    est.stamps
        .iter()
        .filter(|&&t| (lo..=hi).contains(&(t + opts.sync.offset)))
        .count()
}

/// Print the association's warning when fewer than half of the estimate's
/// poses matched (a format or time-unit mix-up; see
/// [`posetools::sync::sparse_match_warning`]). Also used by the scoring commands.
pub(crate) fn warn_sparse(matched: usize, n_matchable: usize, n_gt: usize, sync: &SyncOptions) {
    if let Some(w) = posetools::sync::sparse_match_warning(matched, n_matchable, n_gt, sync) {
        eprintln!("evalctl: warning: {w}");
    }
}

fn run_ape(a: ApeArgs) -> anyhow::Result<ExitCode> {
    let c = &a.common;
    let mut opts = prepare_options(c)?;
    let (gt, est) = load_pair(c)?;
    let offset = resolve_offset(c.offset, &gt, &est, &mut opts)?;
    let (n_gt, n_est, n_matchable) = (gt.len(), est.len(), matchable(&est, &opts));
    let whole_est = c.save_registered.as_ref().map(|_| est.clone());
    let p = prepare_owned(gt, est, &opts)
        .with_context(|| format!("{} vs {}", c.gt.display(), c.est.display()))?;
    warn_sparse(p.association.len(), n_matchable, n_gt, &opts.sync);
    let rel = relation(c.relation);
    let series = ape::ape(&p.association, rel)?;
    save_registered(c, whole_est.as_ref(), &p)?;
    print_report(
        &Report {
            metric: "APE",
            relation: rel,
            unit: rel.unit(),
            stats: series.stats,
            matched: p.association.len(),
            n_groundtruth: n_gt,
            n_estimate: n_est,
            alignment_mode: opts.align.name(),
            alignment: Sim3Record::from(&p.alignment),
            offset,
            geometry: p.geometry,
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
    let mut opts = prepare_options(c)?;
    let unit = match a.delta_unit {
        DeltaUnitArg::F => DeltaUnit::Frames,
        DeltaUnitArg::M => DeltaUnit::Meters,
        DeltaUnitArg::S => DeltaUnit::Seconds,
        DeltaUnitArg::Deg => DeltaUnit::Degrees,
        DeltaUnitArg::Rad => DeltaUnit::Radians,
    };
    let (gt, est) = load_pair(c)?;
    let offset = resolve_offset(c.offset, &gt, &est, &mut opts)?;
    let rel = relation(c.relation);
    if a.tum_fixed_delta {
        let r = rpe::tum_fixed_delta(&gt, &est, a.delta, unit, opts.sync.offset, 1.0)?;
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
                offset,
                geometry: None,
                delta: Some(a.delta),
                delta_unit: Some(unit),
                pairs: Some(r.pairs.len()),
                rotation: Some(RotationStats {
                    unit: "rad",
                    stats: &r.rot.stats,
                }),
            },
            c.json,
        )?;
        return Ok(ExitCode::SUCCESS);
    }
    let (n_gt, n_est, n_matchable) = (gt.len(), est.len(), matchable(&est, &opts));
    let whole_est = c.save_registered.as_ref().map(|_| est.clone());
    let p = prepare_owned(gt, est, &opts)
        .with_context(|| format!("{} vs {}", c.gt.display(), c.est.display()))?;
    warn_sparse(p.association.len(), n_matchable, n_gt, &opts.sync);
    let ro = RpeOptions {
        delta: a.delta,
        unit,
        all_pairs: a.all_pairs,
        pairs_from_reference: a.pairs_from_reference,
        rel_tol: a.delta_tol,
        relation: rel,
    };
    let (series, pairs) = rpe::rpe(&p.association, &ro)?;
    save_registered(c, whole_est.as_ref(), &p)?;
    print_report(
        &Report {
            metric: "RPE",
            relation: rel,
            unit: rel.unit(),
            stats: series.stats,
            matched: p.association.len(),
            n_groundtruth: n_gt,
            n_estimate: n_est,
            alignment_mode: opts.align.name(),
            alignment: Sim3Record::from(&p.alignment),
            offset,
            geometry: p.geometry,
            delta: Some(a.delta),
            delta_unit: Some(unit),
            pairs: Some(pairs.len()),
            rotation: None,
        },
        c.json,
    )?;
    Ok(ExitCode::SUCCESS)
}

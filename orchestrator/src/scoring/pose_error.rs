//! `evalctl ape` and `evalctl rpe`: the absolute and relative pose error of
//! an estimate against its ground truth with evo's semantics
//! ([`posetools::metrics::ape`], [`posetools::metrics::rpe`]), or the TUM
//! benchmark's `evaluate_rpe.py --fixed_delta`; a table or one JSON object.
//! The options of the preparation (association, window, alignment) come as
//! [`PrepareOptions`] from the caller; the time offset is resolved here.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use posetools::io::bag::Selection;
use posetools::io::Format;
use posetools::metrics::rpe::{self, DeltaUnit, RpeOptions};
use posetools::metrics::{ape, prepare_owned, PoseRelation, PrepareOptions, Prepared};
use posetools::offset::{OffsetReport, OffsetSpec};
use posetools::register::umeyama::ShapeKind;
use posetools::register::Sim3Record;
use posetools::stats::Statistics;
use posetools::Track;
use serde::Serialize;

use super::warn_sparse;
use crate::fsutil::write_atomic;

/// The two tracks of `ape`/`rpe`, how they are read, and what is measured.
#[derive(Debug, Clone)]
pub struct Request {
    /// Ground-truth trajectory.
    pub gt: PathBuf,
    /// Estimated trajectory.
    pub est: PathBuf,
    /// File format of both files (`None`: detect).
    pub format: Option<Format>,
    /// The ground truth's topic and transform in a recording.
    pub gt_selection: Selection,
    /// The estimate's topic and transform in a recording.
    pub est_selection: Selection,
    /// KITTI ground truth: its times.txt.
    pub gt_times: Option<PathBuf>,
    /// KITTI estimate: its times.txt.
    pub est_times: Option<PathBuf>,
    /// Added to the estimate's timestamps, or estimated.
    pub offset: OffsetSpec,
    /// Which error is measured.
    pub relation: PoseRelation,
    /// Write the whole aligned estimate (TUM) to this file.
    pub save_registered: Option<PathBuf>,
    /// One JSON object instead of a table.
    pub json: bool,
}

/// The pairs of `rpe`.
#[derive(Debug, Clone, Copy)]
pub struct RpePairs {
    /// Distance between the poses of a pair, in `unit`.
    pub delta: f64,
    pub unit: DeltaUnit,
    /// All pairs `delta` apart instead of consecutive ones.
    pub all_pairs: bool,
    /// Select the pairs on the ground truth instead of the estimate.
    pub pairs_from_reference: bool,
    /// Relative tolerance of metre/second/angle deltas.
    pub delta_tol: f64,
    /// The TUM benchmark's `evaluate_rpe.py --fixed_delta` instead of evo.
    pub tum_fixed_delta: bool,
}

/// Read both files (in parallel: parsing dominates on large tracks).
fn load_pair(c: &Request) -> anyhow::Result<(Track, Track)> {
    let (gt, est) = std::thread::scope(|s| {
        let (gsel, esel) = (&c.gt_selection, &c.est_selection);
        let g =
            s.spawn(move || crate::track_file::load(&c.gt, c.format, c.gt_times.as_deref(), gsel));
        let e = crate::track_file::load(&c.est, c.format, c.est_times.as_deref(), esel);
        let g = g
            .join()
            .map_err(|_| anyhow::anyhow!("reader thread panicked"));
        (g, e)
    });
    Ok((gt??.track, est?.track))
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

fn write_report(r: &Report, json: bool, out: &mut dyn Write) -> anyhow::Result<()> {
    if json {
        serde_json::to_writer(&mut *out, r)?;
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
    for (name, v) in s.named() {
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

fn save_registered(
    c: &Request,
    opts: &PrepareOptions,
    est: Option<&Track>,
    p: &Prepared,
) -> anyhow::Result<()> {
    if let (Some(path), Some(est)) = (&c.save_registered, est) {
        let mut whole = est.transformed(&p.alignment);
        if let Some(plane) = opts.project {
            plane.project(&mut whole);
        }
        write_atomic(path, posetools::io::tum::to_string(&whole).as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(())
}

/// Measure the APE of `c` with the preparation `opts` and write it to `out`.
pub fn ape(c: &Request, mut opts: PrepareOptions, out: &mut dyn Write) -> anyhow::Result<()> {
    let (gt, est) = load_pair(c)?;
    let offset = posetools::offset::resolve(c.offset, &gt, &est, &mut opts)?;
    let (n_gt, n_est, n_matchable) = (gt.len(), est.len(), opts.matchable(&est));
    let whole_est = c.save_registered.as_ref().map(|_| est.clone());
    let p = prepare_owned(gt, est, &opts)
        .with_context(|| format!("{} vs {}", c.gt.display(), c.est.display()))?;
    warn_sparse(p.association.len(), n_matchable, n_gt, &opts.sync);
    let rel = c.relation;
    let series = ape::ape(&p.association, rel)?;
    save_registered(c, &opts, whole_est.as_ref(), &p)?;
    write_report(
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
        out,
    )?;
    Ok(())
}

/// Measure the RPE of `c` over the pairs `a` with the preparation `opts` and
/// write it to `out`.
pub fn rpe(
    c: &Request,
    a: &RpePairs,
    mut opts: PrepareOptions,
    out: &mut dyn Write,
) -> anyhow::Result<()> {
    let unit = a.unit;
    let (gt, est) = load_pair(c)?;
    let offset = posetools::offset::resolve(c.offset, &gt, &est, &mut opts)?;
    let rel = c.relation;
    if a.tum_fixed_delta {
        let r = rpe::tum_fixed_delta(&gt, &est, a.delta, unit, opts.sync.offset, 1.0)?;
        write_report(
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
            out,
        )?;
        return Ok(());
    }
    let (n_gt, n_est, n_matchable) = (gt.len(), est.len(), opts.matchable(&est));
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
    save_registered(c, &opts, whole_est.as_ref(), &p)?;
    write_report(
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
        out,
    )?;
    Ok(())
}

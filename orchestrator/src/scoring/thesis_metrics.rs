//! `evalctl metrics`: the thesis metrics M1–M6, M3* and the ATE of one
//! estimate ([`posetools::metrics::thesis`]), as a table or one JSON object
//! (the fields of analysis/metrics.json).

use std::io::Write;
use std::path::Path;

use anyhow::Context;
use posetools::metrics::thesis::{score_tracks, ReferenceKind, ScoreOptions, Thresholds};
use posetools::register::presets::Preset;
use posetools::register::scale::Fit;
use posetools::register::Sim3Record;
use serde_json::json;

use super::{fmt_opt, opt_json, registration_method, warn_sparse, write_offset, PairInput};

/// What `metrics` measures with, besides the two tracks.
#[derive(Debug, Clone)]
pub struct MetricsOptions<'a> {
    /// The quality thresholds u1, u2 (metres).
    pub thresholds: Thresholds,
    /// The sequence's frame list (`rgb.txt`): m counts its frames inside the
    /// ground truth's span instead of the ground truth's samples.
    pub frames: Option<&'a Path>,
    /// The registration before measuring d_i (`None`: none).
    pub fit: Option<Fit>,
    /// A robust registration method instead of plain least squares.
    pub robust: Option<Preset>,
    /// Seed of the robust methods' sampling.
    pub seed: u64,
}

/// Score `est_path` against `gt_path` with the thesis metrics and write the
/// result to `out` (`json`: one object; else the table).
pub fn metrics(
    gt_path: &Path,
    est_path: &Path,
    input: &PairInput,
    options: MetricsOptions,
    json: bool,
    out: &mut dyn Write,
) -> anyhow::Result<()> {
    let MetricsOptions {
        thresholds,
        frames,
        fit,
        robust,
        seed,
    } = options;
    let gt = input.read_gt(gt_path)?;
    let est = input.read_est(est_path)?;
    let (sync, offset) = input.sync_for(&gt, &est, fit)?;
    let frame_stamps = frames
        .map(posetools::io::frames::read_stamps)
        .transpose()
        .context("cannot read the frame list (--frames)")?;
    let opts = ScoreOptions {
        sync,
        registration: registration_method(fit, robust, seed)?,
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
        writeln!(out, "{}", serde_json::to_string_pretty(&v)?)?;
    } else {
        let pct = |x: f64| format!("{:.2} %", 100.0 * x);
        writeln!(
            out,
            "thesis metrics (u1 = {} m, u2 = {} m, alignment {})",
            m.u1,
            m.u2,
            opts.registration.describe()
        )?;
        write_offset(out, &offset)?;
        // m (the denominator of M1/M3) is the ground truth's sample count, or
        // with --frames the frames inside its span; n those with an estimate
        // pose (one each): label both as what they are.
        let matched = s.ate.as_ref().map_or(0, |a| a.n);
        match (frames, m.reference) {
            (Some(p), ReferenceKind::Frames) => writeln!(
                out,
                "m = {} frames of {} inside the ground truth's span (ground truth {} poses), \
                 estimate {} poses, matched {matched}, n = {} frames with an estimate",
                m.n_groundtruth,
                p.display(),
                gt.len(),
                s.n_estimate,
                m.n_matched
            )?,
            _ => writeln!(
                out,
                "m = ground truth {} poses, estimate {} poses, matched {matched}, \
                 n = {} samples with an estimate",
                m.n_groundtruth, s.n_estimate, m.n_matched
            )?,
        }
        writeln!(out, "M1  tracked time             {}", pct(m.m1))?;
        writeln!(
            out,
            "M2  d ≤ u1 / d ≤ u2          {} / {}",
            pct(m.m2_u1),
            pct(m.m2_u2)
        )?;
        writeln!(out, "M3  quality score (0–5)      {:.4}", m.m3)?;
        writeln!(out, "M3* quality while tracking   {:.4}", m.m3_star)?;
        writeln!(out, "M4  mean position error      {} m", fmt_opt(m.m4, 6))?;
        writeln!(out, "M5  initialisation time      {} s", fmt_opt(m.m5, 3))?;
        writeln!(out, "M6  time to convergence      {} s", fmt_opt(m.m6, 3))?;
        if let Some(a) = &s.ate {
            writeln!(
                out,
                "ATE rmse {:.6} m, mean {:.6}, median {:.6}, std {:.6}, min {:.6}, max {:.6} (n = {})",
                a.rmse, a.mean, a.median, a.std, a.min, a.max, a.n
            )?;
        }
    }
    Ok(())
}

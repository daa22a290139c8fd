//! `evalctl kitti`: the KITTI odometry metric of an estimate (the devkit's
//! evaluate_odometry, [`posetools::metrics::kitti`]), after the registration
//! asked for, as a table or one JSON object.

use std::io::Write;
use std::path::Path;

use anyhow::Context;
use posetools::metrics::kitti::{kitti_tracks, KittiConfig};
use posetools::metrics::thesis::register_associated;
use posetools::register::scale::Fit;
use posetools::register::Sim3Record;
use serde_json::json;

use super::{fmt_opt, opt_json, registration_method, warn_sparse, write_offset, PairInput};

/// Score `est_path` against `gt_path` with the KITTI metric and write the
/// result to `out` (`json`: one object; else the table). A track too short
/// for any segment is a note on stderr, not an error.
pub fn kitti(
    gt_path: &Path,
    est_path: &Path,
    input: &PairInput,
    fit: Option<Fit>,
    cfg: &KittiConfig,
    json: bool,
    out: &mut dyn Write,
) -> anyhow::Result<()> {
    let gt = input.read_gt(gt_path)?;
    let est = input.read_est(est_path)?;
    let method = registration_method(fit, None, 0)?;
    let (sync, offset) = input.sync_for(&gt, &est, fit)?;
    let reg = register_associated(&gt, &est, &sync, &method)
        .with_context(|| format!("{} vs {}", gt_path.display(), est_path.display()))?;
    warn_sparse(reg.association.len(), est.len(), gt.len(), &sync);
    let a = &reg.association;
    let r = kitti_tracks(&a.reference, &a.estimate, cfg)?;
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
        writeln!(out, "{}", serde_json::to_string_pretty(&v)?)?;
    } else {
        writeln!(
            out,
            "KITTI odometry metric (devkit evaluate_odometry; start every {} frames)",
            cfg.step
        )?;
        writeln!(
            out,
            "matched frames {}, ground-truth path {:.3} m, alignment {}",
            a.len(),
            r.path_length,
            method.describe()
        )?;
        write_offset(out, &offset)?;
        writeln!(out, "segments            {}", r.segments)?;
        writeln!(out, "t_err               {} %", fmt_opt(r.t_err_percent, 4))?;
        writeln!(
            out,
            "r_err               {} deg/100 m",
            fmt_opt(r.r_err_deg_per_100m, 4)
        )?;
        writeln!(out)?;
        writeln!(
            out,
            "{:>10} {:>9} {:>10} {:>16}",
            "length m", "segments", "t_err %", "r_err deg/100m"
        )?;
        for l in &r.per_length {
            writeln!(
                out,
                "{:>10} {:>9} {:>10} {:>16}",
                l.length,
                l.segments,
                fmt_opt(l.t_err_percent, 4),
                fmt_opt(l.r_err_deg_per_100m, 4)
            )?;
        }
    }
    out.flush()?;
    if let Some(n) = note {
        eprintln!("evalctl: note: {n}");
    }
    Ok(())
}

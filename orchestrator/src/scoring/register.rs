//! `evalctl register`: an estimate registered onto its ground truth (a robust
//! preset of the thesis's appendix A, or a transform stored earlier) and
//! written whole as a TUM track; the transform optionally stored as JSON.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use posetools::metrics::thesis::register_associated;
use posetools::register::presets::{Preset, RegistrationMethod};
use posetools::register::scale::Fit;
use posetools::register::{Sim3, Sim3Record};
use serde_json::json;

use super::{warn_sparse, PairInput};
use crate::fsutil::{write_atomic, write_json_atomic};

/// How `register` registers.
#[derive(Debug, Clone)]
pub struct RegisterOptions {
    /// The registration method.
    pub preset: Preset,
    /// SE3 or Sim3 and the scale estimator (`None` is refused: register
    /// always estimates a transform, or takes `use_tf`).
    pub fit: Option<Fit>,
    /// Seed of the robust methods' sampling.
    pub seed: u64,
    /// Also write the transform as JSON here.
    pub store_tf: Option<PathBuf>,
    /// Apply the transform stored in this JSON file instead of estimating one.
    pub use_tf: Option<PathBuf>,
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

/// Register `est_path` onto `gt_path` and write the whole transformed
/// estimate to `out` (TUM, atomically); what was done goes to stderr.
pub fn register(
    gt_path: &Path,
    est_path: &Path,
    out: &Path,
    input: &PairInput,
    options: &RegisterOptions,
) -> anyhow::Result<()> {
    let RegisterOptions {
        preset,
        fit,
        seed,
        store_tf,
        use_tf,
    } = options;
    let est = input.read_est(est_path)?;
    let (tf, matched, inliers, method_name) = if let Some(p) = &use_tf {
        (read_tf(p)?, None, None, format!("given ({})", p.display()))
    } else {
        let gt = input.read_gt(gt_path)?;
        // `register --align` has no `none`, so this cannot fail from the CLI.
        let Some(fit) = *fit else {
            bail!("register needs a registration: use --align se3 or sim3 (or --use-tf)");
        };
        let method = RegistrationMethod::Robust {
            preset: *preset,
            fit,
            seed: *seed,
        };
        let (sync, _) = input.sync_for(&gt, &est, Some(fit))?;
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
    Ok(())
}

//! The scoring commands' metrics: the KITTI odometry metric and the thesis
//! metrics M1–M6 with the ATE (evalctl `kitti`, `metrics`).

use std::path::PathBuf;

use numpy::{IntoPyArray, PyArray1};
use posetools::metrics::kitti::{kitti_tracks, KittiConfig, KITTI_LENGTHS, KITTI_STEP};
use posetools::metrics::thesis::{
    register_associated, score_tracks, ScoreOptions, Thresholds, DEFAULT_U1, DEFAULT_U2,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arrays::{matrix4, track_tuple};
use crate::dicts::{common, stats_dict};
use crate::error::{detached, Fail};
use crate::input::{Pair, Source, Tracks};
use crate::options::{method_of, parse_offset, parse_sync, Opts};
use crate::steps::{score_sync, sparse_warning};

/// The KITTI odometry metric (evalctl kitti).
#[pyfunction]
#[pyo3(name = "kitti")]
pub(crate) fn kitti_py<'py>(
    py: Python<'py>,
    gt: Source<'py>,
    est: Source<'py>,
    opts: Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyAny>> {
    let o = Opts(&opts);
    let (method, align) = method_of(&o, "none")?;
    let sync = parse_sync(&o)?;
    let spec = parse_offset(&o)?;
    let cfg = KittiConfig {
        lengths: o
            .f64_list("lengths")?
            .unwrap_or_else(|| KITTI_LENGTHS.to_vec()),
        step: o.usize("step")?.unwrap_or(KITTI_STEP),
    };
    let pair = Pair::new(py, gt, est, &o)?;
    let names = pair.names.clone();
    let label = pair.label();
    let (reg, r, offset, n_gt, n_est, warnings) = detached(py, || {
        let Tracks {
            gt,
            est,
            mut warnings,
        } = pair.load()?;
        let (sync, offset) =
            score_sync(sync, spec, &gt, &est, align).map_err(|e| e.context(&label))?;
        let reg = register_associated(&gt, &est, &sync, &method)
            .map_err(|e| Fail::from(e).context(&label))?;
        sparse_warning(
            &mut warnings,
            reg.association.len(),
            est.len(),
            gt.len(),
            &sync,
        );
        let a = &reg.association;
        let r = kitti_tracks(&a.reference, &a.estimate, &cfg)
            .map_err(|e| Fail::Other(format!("{label}: {e}")))?;
        Ok((reg, r, offset, gt.len(), est.len(), warnings))
    })?;
    let d = common(py, &names, n_gt, n_est, &offset, &warnings)?;
    d.set_item("matched", reg.association.len())?;
    d.set_item("t_err_percent", r.t_err_percent)?;
    d.set_item("r_err_deg_per_100m", r.r_err_deg_per_100m)?;
    d.set_item("segments", r.segments)?;
    d.set_item("path_length", r.path_length)?;
    d.set_item("lengths", cfg.lengths.clone())?;
    d.set_item("step", cfg.step)?;
    let per = PyList::empty(py);
    for l in &r.per_length {
        let x = PyDict::new(py);
        x.set_item("length", l.length)?;
        x.set_item("segments", l.segments)?;
        x.set_item("t_err_percent", l.t_err_percent)?;
        x.set_item("r_err_deg_per_100m", l.r_err_deg_per_100m)?;
        per.append(x)?;
    }
    d.set_item("per_length", per)?;
    let seg = &r.segment_errors;
    let col = |f: &dyn Fn(&posetools::metrics::kitti::KittiSegment) -> f64| {
        seg.iter().map(f).collect::<Vec<f64>>().into_pyarray(py)
    };
    d.set_item("segment_first_frame", col(&|s| s.first_frame as f64))?;
    d.set_item("segment_last_frame", col(&|s| s.last_frame as f64))?;
    d.set_item("segment_length", col(&|s| s.length))?;
    d.set_item("segment_t_err", col(&|s| s.t_err))?;
    d.set_item("segment_r_err", col(&|s| s.r_err))?;
    d.set_item("alignment_mode", method.describe())?;
    d.set_item("alignment", matrix4(py, &reg.transform.to_matrix()))?;
    d.set_item("ref", track_tuple(py, &reg.association.reference)?)?;
    d.set_item("est", track_tuple(py, &reg.association.estimate)?)?;
    Ok(d.into_any())
}

/// The thesis metrics M1–M6, M3* and the ATE (evalctl metrics).
#[pyfunction]
#[pyo3(name = "metrics")]
pub(crate) fn metrics_py<'py>(
    py: Python<'py>,
    gt: Source<'py>,
    est: Source<'py>,
    opts: Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyAny>> {
    let o = Opts(&opts);
    let (method, align) = method_of(&o, "sim3")?;
    let sync = parse_sync(&o)?;
    let spec = parse_offset(&o)?;
    let thresholds = Thresholds {
        u1: o.f64("u1")?.unwrap_or(DEFAULT_U1),
        u2: o.f64("u2")?.unwrap_or(DEFAULT_U2),
    };
    let frames_path = o.string("frames_path")?.map(PathBuf::from);
    let frames = o.f64_list("frames")?;
    let pair = Pair::new(py, gt, est, &o)?;
    let names = pair.names.clone();
    let label = pair.label();
    let (s, sync, offset, n_gt, warnings) = detached(py, || {
        let Tracks {
            gt,
            est,
            mut warnings,
        } = pair.load()?;
        let (sync, offset) =
            score_sync(sync, spec, &gt, &est, align).map_err(|e| e.context(&label))?;
        let frames = match frames_path {
            Some(p) => Some(posetools::io::frames::read_stamps(&p)?),
            None => frames,
        };
        let opts = ScoreOptions {
            sync,
            registration: method,
            thresholds,
            frames: frames.as_deref(),
        };
        let s = score_tracks(&gt, &est, &opts).map_err(|e| Fail::from(e).context(&label))?;
        let matched = s.ate.as_ref().map_or(0, |a| a.n);
        sparse_warning(&mut warnings, matched, s.n_estimate, gt.len(), &sync);
        Ok((s, sync, offset, gt.len(), warnings))
    })?;
    let m = &s.metrics;
    let d = common(py, &names, n_gt, s.n_estimate, &offset, &warnings)?;
    d.set_item("alignment_mode", method.describe())?;
    let md = PyDict::new(py);
    md.set_item("u1", m.u1)?;
    md.set_item("u2", m.u2)?;
    md.set_item("m1", m.m1)?;
    md.set_item("m2_u1", m.m2_u1)?;
    md.set_item("m2_u2", m.m2_u2)?;
    md.set_item("m3", m.m3)?;
    md.set_item("m3_star", m.m3_star)?;
    md.set_item("m4", m.m4)?;
    md.set_item("m5", m.m5)?;
    md.set_item("m6", m.m6)?;
    d.set_item("metrics", md)?;
    d.set_item("n_groundtruth", m.n_groundtruth)?;
    d.set_item("n_matched", m.n_matched)?;
    d.set_item("counted", m.reference.describe(sync.max_diff))?;
    d.set_item(
        "ate",
        match &s.ate {
            Some(a) => {
                let x = stats_dict(py, a)?;
                x.set_item("n", a.n)?;
                x.into_any()
            }
            None => py.None().into_bound(py),
        },
    )?;
    d.set_item("matched", s.ate.as_ref().map_or(0, |a| a.n))?;
    d.set_item("alignment", matrix4(py, &s.transform.to_matrix()))?;
    d.set_item("scale", s.transform.scale)?;
    d.set_item("registration_inliers", s.registration_inliers)?;
    d.set_item("stamps", PyArray1::from_slice(py, &s.stamps))?;
    d.set_item("errors", PyArray1::from_slice(py, &s.errors))?;
    Ok(d.into_any())
}

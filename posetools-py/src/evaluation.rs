//! The evaluations of a pair of tracks as evalctl's `ape` and `rpe` make
//! them, and their steps on their own: alignment, time association, offset.

use numpy::ndarray::Array2;
use numpy::IntoPyArray;
use posetools::metrics::rpe::{self, RpeOptions};
use posetools::metrics::{ape, PrepareOptions};
use posetools::sync;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{index_array, rows, track_tuple};
use crate::dicts::{common, prepared_dict, stats_dict};
use crate::error::{detached, Fail};
use crate::input::{Pair, Source, Tracks};
use crate::options::{
    parse_delta_unit, parse_offset, parse_relation, parse_sync, prepare_options, Opts,
};
use crate::steps::{prepare, resolve_offset, sparse_warning};

/// APE (evalctl ape).
#[pyfunction]
#[pyo3(name = "ape")]
pub(crate) fn ape_py<'py>(
    py: Python<'py>,
    gt: Source<'py>,
    est: Source<'py>,
    opts: Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyAny>> {
    let o = Opts(&opts);
    let popts = prepare_options(&o)?;
    let spec = parse_offset(&o)?;
    let rel = parse_relation(o.string("pose_relation")?.as_deref().unwrap_or("trans"))?;
    let pair = Pair::new(py, gt, est, &o)?;
    let names = pair.names.clone();
    let label = pair.label();
    let (r, series) = detached(py, || {
        let r = prepare(pair, popts, spec, false)?;
        let s = ape::ape(&r.p.association, rel).map_err(|e| Fail::from(e).context(&label))?;
        Ok((r, s))
    })?;
    let d = prepared_dict(py, &names, &r)?;
    d.set_item("errors", series.errors.into_pyarray(py))?;
    d.set_item("stats", stats_dict(py, &series.stats)?)?;
    d.set_item("unit", rel.unit())?;
    Ok(d.into_any())
}

/// RPE (evalctl rpe, with `tum_fixed_delta` the TUM script's semantics).
#[pyfunction]
#[pyo3(name = "rpe")]
pub(crate) fn rpe_py<'py>(
    py: Python<'py>,
    gt: Source<'py>,
    est: Source<'py>,
    opts: Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyAny>> {
    let o = Opts(&opts);
    let popts = prepare_options(&o)?;
    let spec = parse_offset(&o)?;
    let rel = parse_relation(o.string("pose_relation")?.as_deref().unwrap_or("trans"))?;
    let ro = RpeOptions {
        delta: o.f64("delta")?.unwrap_or(1.0),
        unit: parse_delta_unit(o.string("delta_unit")?.as_deref().unwrap_or("f"))?,
        all_pairs: o.bool("all_pairs")?,
        pairs_from_reference: o.bool("pairs_from_reference")?,
        rel_tol: o.f64("delta_tol")?.unwrap_or(0.1),
        relation: rel,
    };
    let pair = Pair::new(py, gt, est, &o)?;
    let names = pair.names.clone();
    let label = pair.label();
    if o.bool("tum_fixed_delta")? {
        let mut popts = popts;
        let (out, offset, n_gt, n_est, warnings) = detached(py, || {
            let Tracks { gt, est, warnings } = pair.load()?;
            let offset = resolve_offset(spec, &gt, &est, &mut popts)?;
            let r = rpe::tum_fixed_delta(&gt, &est, ro.delta, ro.unit, popts.sync.offset, 1.0)
                .map_err(|e| Fail::from(e).context(&label))?;
            Ok((r, offset, gt.len(), est.len(), warnings))
        })?;
        let d = common(py, &names, n_gt, n_est, &offset, &warnings)?;
        let flat: Vec<i64> = out
            .pairs
            .iter()
            .flat_map(|&(a, b, c, e)| [a as i64, b as i64, c as i64, e as i64])
            .collect();
        let k = out.pairs.len();
        d.set_item(
            "tum_pairs",
            Array2::from_shape_vec((k, 4), flat)
                .expect("k rows of 4")
                .into_pyarray(py),
        )?;
        d.set_item("errors", out.trans.errors.into_pyarray(py))?;
        d.set_item("stats", stats_dict(py, &out.trans.stats)?)?;
        d.set_item("rot_errors", out.rot.errors.into_pyarray(py))?;
        d.set_item("rot_stats", stats_dict(py, &out.rot.stats)?)?;
        d.set_item("unit", "m")?;
        d.set_item("alignment_mode", "none")?;
        return Ok(d.into_any());
    }
    let (r, series, pairs) = detached(py, || {
        let r = prepare(pair, popts, spec, false)?;
        let (s, pairs) =
            rpe::rpe(&r.p.association, &ro).map_err(|e| Fail::from(e).context(&label))?;
        Ok((r, s, pairs))
    })?;
    let d = prepared_dict(py, &names, &r)?;
    let k = pairs.len();
    let flat: Vec<i64> = pairs
        .iter()
        .flat_map(|&(i, j)| [i as i64, j as i64])
        .collect();
    d.set_item(
        "pairs",
        Array2::from_shape_vec((k, 2), flat)
            .expect("k rows of 2")
            .into_pyarray(py),
    )?;
    d.set_item("errors", series.errors.into_pyarray(py))?;
    d.set_item("stats", stats_dict(py, &series.stats)?)?;
    d.set_item("unit", rel.unit())?;
    Ok(d.into_any())
}

/// Alignment only (every mode of evalctl's --align, a robust preset, a window):
/// the transform, the matched pairs and the whole estimate transformed.
#[pyfunction]
#[pyo3(name = "align")]
pub(crate) fn align_py<'py>(
    py: Python<'py>,
    gt: Source<'py>,
    est: Source<'py>,
    opts: Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyAny>> {
    let o = Opts(&opts);
    let popts = prepare_options(&o)?;
    let spec = parse_offset(&o)?;
    let pair = Pair::new(py, gt, est, &o)?;
    let names = pair.names.clone();
    let (r, whole) = detached(py, || {
        let mut r = prepare(pair, popts, spec, true)?;
        let mut whole = r
            .whole
            .take()
            .unwrap_or_default()
            .transformed(&r.p.alignment);
        if let Some(plane) = r.opts.project {
            plane.project(&mut whole);
        }
        Ok((r, whole))
    })?;
    let d = prepared_dict(py, &names, &r)?;
    d.set_item("aligned", track_tuple(py, &whole)?)?;
    let tf = &r.p.alignment;
    d.set_item("rotation", {
        let m = tf.rotation_matrix();
        rows(
            py,
            3,
            3,
            (0..3)
                .flat_map(|i| (0..3).map(move |j| m[(i, j)]))
                .collect(),
        )
    })?;
    d.set_item(
        "translation",
        vec![tf.translation.x, tf.translation.y, tf.translation.z].into_pyarray(py),
    )?;
    Ok(d.into_any())
}

/// Time association only.
#[pyfunction]
#[pyo3(name = "sync")]
pub(crate) fn sync_py<'py>(
    py: Python<'py>,
    gt: Source<'py>,
    est: Source<'py>,
    opts: Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyAny>> {
    let o = Opts(&opts);
    let mut popts = PrepareOptions {
        sync: parse_sync(&o)?,
        ..Default::default()
    };
    let spec = parse_offset(&o)?;
    let pair = Pair::new(py, gt, est, &o)?;
    let names = pair.names.clone();
    let label = pair.label();
    let (a, offset, n_gt, n_est, warnings) = detached(py, || {
        let Tracks {
            gt,
            est,
            mut warnings,
        } = pair.load()?;
        let offset = resolve_offset(spec, &gt, &est, &mut popts).map_err(|e| e.context(&label))?;
        let (n_gt, n_est) = (gt.len(), est.len());
        let a = sync::associate_owned(gt, est, &popts.sync)
            .map_err(|e| Fail::from(e).context(&label))?;
        sparse_warning(&mut warnings, a.len(), n_est, n_gt, &popts.sync);
        Ok((a, offset, n_gt, n_est, warnings))
    })?;
    let d = common(py, &names, n_gt, n_est, &offset, &warnings)?;
    d.set_item("matched", a.len())?;
    d.set_item("ref", track_tuple(py, &a.reference)?)?;
    d.set_item("est", track_tuple(py, &a.estimate)?)?;
    d.set_item("ref_indices", index_array(py, &a.reference_indices))?;
    d.set_item("est_indices", index_array(py, &a.estimate_indices))?;
    Ok(d.into_any())
}

/// The automatic time offset (evalctl's `--offset auto`).
#[pyfunction]
#[pyo3(name = "offset")]
pub(crate) fn offset_py<'py>(
    py: Python<'py>,
    gt: Source<'py>,
    est: Source<'py>,
    opts: Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyAny>> {
    let o = Opts(&opts);
    let max = o.f64("max")?.unwrap_or(posetools::offset::DEFAULT_MAX);
    let with_scale = o.bool("with_scale")?;
    let pair = Pair::new(py, gt, est, &o)?;
    let label = pair.label();
    let e = detached(py, || {
        let Tracks { gt, est, .. } = pair.load()?;
        posetools::offset::estimate(&gt, &est, max, with_scale)
            .map_err(|e| Fail::Other(format!("{label}: {e}")))
    })?;
    let d = PyDict::new(py);
    d.set_item("value", e.value)?;
    d.set_item("coarse", e.coarse)?;
    d.set_item("correlation", e.correlation)?;
    d.set_item("search", e.search)?;
    d.set_item("fine_rmse", e.fine_rmse)?;
    Ok(d.into_any())
}

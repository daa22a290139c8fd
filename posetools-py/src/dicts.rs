//! The dicts a call returns: statistics, the offset used, the geometry of
//! the aligned positions, and the keys every evaluation shares.

use posetools::offset::OffsetReport;
use posetools::register::umeyama::{Shape, ShapeKind};
use posetools::stats::Statistics;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arrays::{index_array, matrix4, track_tuple};
use crate::steps::Prepared;

pub(crate) type Dict<'py> = Bound<'py, PyDict>;

pub(crate) fn stats_dict<'py>(py: Python<'py>, s: &Statistics) -> PyResult<Dict<'py>> {
    let d = PyDict::new(py);
    for (k, v) in s.named() {
        d.set_item(k, v)?;
    }
    Ok(d)
}

pub(crate) fn offset_dict<'py>(py: Python<'py>, o: &OffsetReport) -> PyResult<Dict<'py>> {
    let d = PyDict::new(py);
    d.set_item("value", o.value)?;
    d.set_item("method", &o.method)?;
    d.set_item("coarse", o.coarse)?;
    d.set_item("search", o.search)?;
    d.set_item("correlation", o.correlation)?;
    Ok(d)
}

pub(crate) fn shape_dict<'py>(py: Python<'py>, s: &Option<Shape>) -> PyResult<Bound<'py, PyAny>> {
    let Some(s) = s else {
        return Ok(py.None().into_bound(py));
    };
    let d = PyDict::new(py);
    let kind = match s.kind {
        ShapeKind::Coincident => "coincident",
        ShapeKind::Collinear => "collinear",
        ShapeKind::Planar => "planar",
        ShapeKind::Volumetric => "volumetric",
    };
    d.set_item("kind", kind)?;
    d.set_item("spreads", s.spreads.to_vec())?;
    Ok(d.into_any())
}

/// Keys every evaluation returns: both names, the counts, the offset, warnings.
pub(crate) fn common<'py>(
    py: Python<'py>,
    names: &(String, String),
    n_gt: usize,
    n_est: usize,
    offset: &OffsetReport,
    warnings: &[String],
) -> PyResult<Dict<'py>> {
    let d = PyDict::new(py);
    d.set_item("ref_name", &names.0)?;
    d.set_item("est_name", &names.1)?;
    d.set_item("n_ref", n_gt)?;
    d.set_item("n_est", n_est)?;
    d.set_item("offset", offset_dict(py, offset)?)?;
    d.set_item("warnings", PyList::new(py, warnings)?)?;
    Ok(d)
}

pub(crate) fn prepared_dict<'py>(
    py: Python<'py>,
    names: &(String, String),
    r: &Prepared,
) -> PyResult<Dict<'py>> {
    let d = common(py, names, r.n_gt, r.n_est, &r.offset, &r.warnings)?;
    let a = &r.p.association;
    d.set_item("matched", a.len())?;
    d.set_item("ref", track_tuple(py, &a.reference)?)?;
    d.set_item("est", track_tuple(py, &a.estimate)?)?;
    d.set_item("ref_indices", index_array(py, &a.reference_indices))?;
    d.set_item("est_indices", index_array(py, &a.estimate_indices))?;
    d.set_item("alignment_mode", r.opts.align.name())?;
    d.set_item("alignment", matrix4(py, &r.p.alignment.to_matrix()))?;
    d.set_item("scale", r.p.alignment.scale)?;
    d.set_item("geometry", shape_dict(py, &r.p.geometry)?)?;
    Ok(d)
}

//! Tracks to and from numpy arrays: `(stamps (n,), xyz (n, 3), quat_wxyz
//! (n, 4))` in, checked by the readers' rules; the same tuple, 4×4 matrices
//! and index arrays out.

use nalgebra::{Matrix4, Quaternion, UnitQuaternion, Vector3};
use numpy::ndarray::{Array2, ArrayView1, ArrayView2};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use posetools::io;
use posetools::Track;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::error::{Fail, Res};

/// A track from numpy arrays, with the readers' rules: finite numbers, time
/// never going backwards, no zero quaternion; non-unit quaternions normalised
/// and duplicate stamps kept, each reported once.
pub(crate) fn track_from_arrays(
    name: &str,
    t: ArrayView1<'_, f64>,
    xyz: ArrayView2<'_, f64>,
    q: ArrayView2<'_, f64>,
) -> Res<(Track, Vec<String>)> {
    let n = t.len();
    if xyz.dim() != (n, 3) || q.dim() != (n, 4) {
        return Err(Fail::Value(format!(
            "{name}: expected timestamps (n,), positions (n, 3) and quaternions (n, 4, w x y z); \
             got {:?}, {:?} and {:?}",
            t.dim(),
            xyz.dim(),
            q.dim()
        )));
    }
    let mut track = Track::with_capacity(n);
    let (mut non_unit, mut max_dev, mut first_non_unit) = (0usize, 0.0f64, 0usize);
    let (mut dups, mut first_dup) = (0usize, 0usize);
    let mut prev = f64::NEG_INFINITY;
    for i in 0..n {
        let stamp = t[i];
        let p = Vector3::new(xyz[(i, 0)], xyz[(i, 1)], xyz[(i, 2)]);
        let w = Quaternion::new(q[(i, 0)], q[(i, 1)], q[(i, 2)], q[(i, 3)]);
        if !stamp.is_finite() || p.iter().chain(w.coords.iter()).any(|v| !v.is_finite()) {
            return Err(Fail::Other(format!(
                "{name}: pose {i}: not finite (NaN or infinity are not allowed)"
            )));
        }
        if stamp < prev {
            return Err(Fail::Other(format!(
                "{name}: pose {i}: timestamp {stamp} is earlier than {prev} of pose {}: \
                 timestamps must not go backwards (sort by time)",
                i - 1
            )));
        }
        if stamp == prev {
            if dups == 0 {
                first_dup = i;
            }
            dups += 1;
        }
        let norm = w.norm();
        if norm <= 1e-12 {
            return Err(Fail::Other(format!(
                "{name}: pose {i}: zero-norm quaternion: the orientation is undefined"
            )));
        }
        let dev = (norm - 1.0).abs();
        if dev > io::QUAT_NORM_TOL {
            if non_unit == 0 {
                first_non_unit = i;
            }
            non_unit += 1;
            max_dev = max_dev.max(dev);
        }
        prev = stamp;
        track.push(stamp, p, UnitQuaternion::new_unchecked(w / norm));
    }
    let mut warnings = Vec::new();
    if non_unit > 0 {
        warnings.push(format!(
            "{name}: {non_unit} non-unit quaternion(s) normalised (first at pose \
             {first_non_unit}, largest | |q| - 1 | = {max_dev:.3e})"
        ));
    }
    if dups > 0 {
        warnings.push(format!(
            "{name}: {dups} duplicate timestamp(s) kept (first at pose {first_dup})"
        ));
    }
    Ok((track, warnings))
}

pub(crate) fn rows<'py>(
    py: Python<'py>,
    n: usize,
    m: usize,
    flat: Vec<f64>,
) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_vec((n, m), flat)
        .expect("n rows of m values")
        .into_pyarray(py)
}

pub(crate) fn track_tuple<'py>(py: Python<'py>, t: &Track) -> PyResult<Bound<'py, PyAny>> {
    let n = t.len();
    let xyz: Vec<f64> = t.positions.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
    let wxyz: Vec<f64> = t
        .orientations
        .iter()
        .flat_map(|q| [q.w, q.i, q.j, q.k])
        .collect();
    let parts = [
        PyArray1::from_slice(py, &t.stamps).into_any(),
        rows(py, n, 3, xyz).into_any(),
        rows(py, n, 4, wxyz).into_any(),
    ];
    Ok(PyTuple::new(py, parts)?.into_any())
}

pub(crate) fn matrix4<'py>(py: Python<'py>, m: &Matrix4<f64>) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = (0..4)
        .flat_map(|i| (0..4).map(move |j| m[(i, j)]))
        .collect();
    rows(py, 4, 4, flat)
}

pub(crate) fn index_array<'py>(py: Python<'py>, v: &[usize]) -> Bound<'py, PyArray1<i64>> {
    v.iter()
        .map(|&i| i as i64)
        .collect::<Vec<_>>()
        .into_pyarray(py)
}

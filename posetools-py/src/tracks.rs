//! The functions on one track: read a file, list a recording's topics,
//! write text, apply a similarity.

use std::path::{Path, PathBuf};

use nalgebra::{UnitQuaternion, Vector3};
use numpy::{PyReadonlyArray1, PyReadonlyArray2};
use posetools::io::{self, Format};
use posetools::register::Sim3;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arrays::{track_from_arrays, track_tuple};
use crate::error::{detached, Fail};
use crate::input::{read_path, ReadSpec};
use crate::options::{parse_format, value_err};

/// Read one track: `(stamps, xyz, quat_wxyz, format, warnings)`.
#[pyfunction]
#[pyo3(signature = (path, read=None))]
pub(crate) fn read<'py>(
    py: Python<'py>,
    path: PathBuf,
    read: Option<Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let spec = ReadSpec::from_opts(read)?;
    let (track, warnings, format) = detached(py, || {
        let (t, w) = read_path(&path, &spec)?;
        let format = match (spec.format, &spec.times) {
            (Some(f), _) => f,
            (None, Some(_)) => Format::Kitti,
            (None, None) => detect_format(&path),
        };
        Ok((t, w, format))
    })?;
    let d = PyDict::new(py);
    d.set_item("track", track_tuple(py, &track)?)?;
    d.set_item("format", format.name())?;
    d.set_item("warnings", PyList::new(py, &warnings)?)?;
    Ok(d.into_any())
}

/// The format a successful read detected (a recording by layout, else by content).
pub(crate) fn detect_format(path: &Path) -> Format {
    if let Some(f) = io::bag::detect(path) {
        return f;
    }
    let mut buf = vec![0u8; 64 << 10];
    let n = std::fs::File::open(path)
        .and_then(|mut f| std::io::Read::read(&mut f, &mut buf))
        .unwrap_or(0);
    let text = String::from_utf8_lossy(&buf[..n]);
    let text = match text.rfind('\n') {
        Some(i) if n == buf.len() => &text[..=i],
        _ => &text[..],
    };
    io::detect(text).unwrap_or(Format::Tum)
}

/// The topics of a recording: `[(name, type, count)]`.
#[pyfunction]
pub(crate) fn topics(py: Python<'_>, path: PathBuf) -> PyResult<Vec<(String, String, u64)>> {
    detached(py, || {
        let format = io::bag::detect(&path).ok_or_else(|| Fail::Read {
            msg: format!(
                "{}: not a recording (ROS 1 bag, ROS 2 bag folder or .db3, MCAP)",
                path.display()
            ),
            file: path.display().to_string(),
            line: None,
            offset: None,
        })?;
        Ok(io::bag::topics(&path, format)?
            .into_iter()
            .map(|t| (t.name, t.msg_type, t.count))
            .collect())
    })
}

/// A track as text in a format (`tum`, `kitti`, `euroc`).
#[pyfunction]
pub(crate) fn to_text<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    xyz: PyReadonlyArray2<'py, f64>,
    q: PyReadonlyArray2<'py, f64>,
    format: &str,
) -> PyResult<String> {
    let format = parse_format(format)?.unwrap_or(Format::Tum);
    let (track, _) = track_from_arrays("trajectory", t.as_array(), xyz.as_array(), q.as_array())
        .map_err(|e| e.into_py(py))?;
    Ok(io::to_string(&track, format))
}

/// A 4×4 similarity `[sR t; 0 1]` applied to a track (positions `s·R·p + t`,
/// orientations `R·q`), as evo's `transform` of an aligned estimate.
#[pyfunction]
pub(crate) fn transform<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    xyz: PyReadonlyArray2<'py, f64>,
    q: PyReadonlyArray2<'py, f64>,
    matrix: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let m = matrix.as_array();
    if m.dim() != (4, 4) {
        return Err(value_err("the transform must be a 4x4 matrix"));
    }
    let a = nalgebra::Matrix3::from_fn(|i, j| m[(i, j)]);
    let s = a.determinant().cbrt();
    if !(s.is_finite() && s > 0.0) {
        return Err(value_err(
            "the transform's 3x3 block must be s·R with s > 0 and R a rotation",
        ));
    }
    let r = a / s;
    let orth = (r.transpose() * r - nalgebra::Matrix3::identity()).norm();
    if orth > 1e-6 {
        return Err(value_err(format!(
            "the transform's 3x3 block is not s·R with R a rotation (‖RᵀR − I‖ = {orth:.2e})"
        )));
    }
    let rot = UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(r));
    let tf = Sim3::new(rot, Vector3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]), s);
    let (track, _) = track_from_arrays("trajectory", t.as_array(), xyz.as_array(), q.as_array())
        .map_err(|e| e.into_py(py))?;
    let out = py.detach(|| track.transformed(&tf));
    track_tuple(py, &out)
}

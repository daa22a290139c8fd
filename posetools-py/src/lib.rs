//! posetools for Python: the extension module `posetools._posetools`.
//!
//! Thin bindings. Every function turns its inputs into [`posetools::Track`]s
//! (a file read by `posetools::io`, or numpy arrays checked by the readers'
//! rules), calls posetools the way evalctl's commands do (`ape`, `rpe`,
//! `kitti`, `metrics`, `register`; the sync, offset and alignment steps they
//! share), and returns a dict of numbers and numpy arrays. The Python package
//! (`python/posetools/`) shapes those dicts into evo-style results and is the
//! documented API; this module is private to it.
//!
//! The GIL is released while files are read and posetools computes. Errors
//! become the package's exceptions (`PosetoolsError` and its subclasses
//! `ReadError` with `file`/`line`, `SyncError`, `AlignmentError`); a bad
//! option is a `ValueError`.
//!
//! Modules, each using only those before it: `error` (the exceptions),
//! `options` (the options dicts), `arrays` (numpy ↔ tracks), `input` (the
//! tracks of a call), `steps` (offset, preparation), `dicts` (the results),
//! and the functions: `tracks` (one track), `evaluation` (ape, rpe and their
//! steps), `scoring` (kitti, metrics).

mod arrays;
mod dicts;
mod error;
mod evaluation;
mod input;
mod options;
mod scoring;
mod steps;
mod tracks;

use pyo3::prelude::*;

use error::{AlignmentError, PosetoolsError, ReadError, SyncError};

/// The extension module: private to the `posetools` package, which re-exports
/// what users call.
#[pymodule]
fn _posetools(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("PosetoolsError", py.get_type::<PosetoolsError>())?;
    m.add("ReadError", py.get_type::<ReadError>())?;
    m.add("SyncError", py.get_type::<SyncError>())?;
    m.add("AlignmentError", py.get_type::<AlignmentError>())?;
    m.add_function(wrap_pyfunction!(tracks::read, m)?)?;
    m.add_function(wrap_pyfunction!(tracks::topics, m)?)?;
    m.add_function(wrap_pyfunction!(tracks::to_text, m)?)?;
    m.add_function(wrap_pyfunction!(evaluation::ape_py, m)?)?;
    m.add_function(wrap_pyfunction!(evaluation::rpe_py, m)?)?;
    m.add_function(wrap_pyfunction!(evaluation::align_py, m)?)?;
    m.add_function(wrap_pyfunction!(evaluation::sync_py, m)?)?;
    m.add_function(wrap_pyfunction!(evaluation::offset_py, m)?)?;
    m.add_function(wrap_pyfunction!(scoring::kitti_py, m)?)?;
    m.add_function(wrap_pyfunction!(scoring::metrics_py, m)?)?;
    m.add_function(wrap_pyfunction!(tracks::transform, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

//! Errors: the package's exception types, and [`Fail`], what a call that
//! failed carries until the GIL is held again to raise it.

use posetools::io::ReadError as IoError;
use posetools::metrics::thesis::ScoreError;
use posetools::metrics::MetricError;
use posetools::sync;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

pyo3::create_exception!(
    posetools,
    PosetoolsError,
    PyValueError,
    "An evaluation or a file posetools cannot use: the message says what and where."
);
pyo3::create_exception!(
    posetools,
    ReadError,
    PosetoolsError,
    "A trajectory file or recording that cannot be read. Attributes: `file` (the path), \
     `line` (1-based line of a text file, or None), `offset` (byte offset in a damaged \
     recording, or None)."
);
pyo3::create_exception!(
    posetools,
    SyncError,
    PosetoolsError,
    "No pose of the estimate matches the ground truth in time (the message gives both \
     time ranges and a likely cause)."
);
pyo3::create_exception!(
    posetools,
    AlignmentError,
    PosetoolsError,
    "The alignment cannot be estimated (too few or degenerate matched positions)."
);

/// Why a call failed, before it becomes a Python exception (built where the
/// GIL is held again).
#[derive(Debug)]
pub(crate) enum Fail {
    /// A bad argument: `ValueError`.
    Value(String),
    Read {
        msg: String,
        file: String,
        line: Option<usize>,
        offset: Option<u64>,
    },
    Sync(String),
    Align(String),
    Other(String),
}

impl Fail {
    /// The same failure with `prefix: ` before its message (which files it concerns).
    pub(crate) fn context(self, prefix: &str) -> Fail {
        let p = |m: String| format!("{prefix}: {m}");
        match self {
            Fail::Value(m) => Fail::Value(p(m)),
            Fail::Read {
                msg,
                file,
                line,
                offset,
            } => Fail::Read {
                msg: p(msg),
                file,
                line,
                offset,
            },
            Fail::Sync(m) => Fail::Sync(p(m)),
            Fail::Align(m) => Fail::Align(p(m)),
            Fail::Other(m) => Fail::Other(p(m)),
        }
    }

    pub(crate) fn into_py(self, py: Python<'_>) -> PyErr {
        match self {
            Fail::Value(m) => PyValueError::new_err(m),
            Fail::Sync(m) => SyncError::new_err(m),
            Fail::Align(m) => AlignmentError::new_err(m),
            Fail::Other(m) => PosetoolsError::new_err(m),
            Fail::Read {
                msg,
                file,
                line,
                offset,
            } => {
                let e = ReadError::new_err(msg);
                let v = e.value(py);
                // Setting attributes on a fresh exception instance cannot fail
                // short of memory exhaustion; the message carries them anyway.
                let _ = v.setattr("file", file);
                let _ = v.setattr("line", line);
                let _ = v.setattr("offset", offset);
                e
            }
        }
    }
}

impl From<IoError> for Fail {
    fn from(e: IoError) -> Self {
        let msg = e.to_string();
        match e {
            IoError::Io { path, .. } => Fail::Read {
                msg,
                file: path.display().to_string(),
                line: None,
                offset: None,
            },
            IoError::Row { file, line, .. } => Fail::Read {
                msg,
                file,
                line: Some(line),
                offset: None,
            },
            IoError::Format { file, .. } => Fail::Read {
                msg,
                file,
                line: None,
                offset: None,
            },
            IoError::Corrupt { file, offset, .. } => Fail::Read {
                msg,
                file,
                line: None,
                offset: Some(offset),
            },
        }
    }
}

impl From<MetricError> for Fail {
    fn from(e: MetricError) -> Self {
        match e {
            MetricError::Sync(s) => Fail::Sync(s.to_string()),
            MetricError::Registration(r) => Fail::Align(format!("alignment failed: {r}")),
            other => Fail::Other(other.to_string()),
        }
    }
}

impl From<ScoreError> for Fail {
    fn from(e: ScoreError) -> Self {
        match e {
            ScoreError::Sync(s) => Fail::Sync(s.to_string()),
            ScoreError::Registration(r) => Fail::Align(format!("registration failed: {r}")),
            other => Fail::Other(other.to_string()),
        }
    }
}

impl From<sync::SyncError> for Fail {
    fn from(e: sync::SyncError) -> Self {
        Fail::Sync(e.to_string())
    }
}

pub(crate) type Res<T> = Result<T, Fail>;

/// Run `f` without the GIL, turning its failure into the package's exception.
pub(crate) fn detached<T: Send>(py: Python<'_>, f: impl FnOnce() -> Res<T> + Send) -> PyResult<T> {
    py.detach(f).map_err(|e| e.into_py(py))
}

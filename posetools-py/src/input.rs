//! The tracks of a call: a path (read as evalctl's commands read it, without
//! the GIL) or numpy arrays, and the pair an evaluation compares.

use std::path::{Path, PathBuf};

use numpy::{PyReadonlyArray1, PyReadonlyArray2};
use posetools::io::bag::Selection;
use posetools::io::{self, Format};
use posetools::Track;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::track_from_arrays;
use crate::error::{Fail, Res};
use crate::options::{parse_format, Opts};

/// A track as the Python layer passes it: a path, or `(stamps, xyz, quat_wxyz)`.
#[derive(FromPyObject)]
pub(crate) enum Source<'py> {
    Path(PathBuf),
    Arrays(
        (
            PyReadonlyArray1<'py, f64>,
            PyReadonlyArray2<'py, f64>,
            PyReadonlyArray2<'py, f64>,
        ),
    ),
}

/// How to read a path (`format`, a recording's `topic`/`tf`/`bag_time`, KITTI `times`).
pub(crate) struct ReadSpec {
    pub(crate) format: Option<Format>,
    pub(crate) sel: Selection,
    pub(crate) times: Option<PathBuf>,
}

impl ReadSpec {
    pub(crate) fn from_opts(d: Option<Bound<'_, PyDict>>) -> PyResult<ReadSpec> {
        let Some(d) = d else {
            return Ok(ReadSpec {
                format: None,
                sel: Selection::default(),
                times: None,
            });
        };
        let o = Opts(&d);
        let format = match o.string("format")? {
            Some(f) => parse_format(&f)?,
            None => None,
        };
        let tf = o.pair("tf")?;
        let topic = o.string("topic")?;
        Ok(ReadSpec {
            format,
            sel: Selection {
                // A tf transform without a topic reads /tf, as the CLI's --tf.
                topic: topic.or_else(|| tf.as_ref().map(|_| "/tf".to_string())),
                tf,
                record_time: o.bool("bag_time")?,
            },
            times: o.string("times")?.map(PathBuf::from),
        })
    }
}

/// A track to load: a file (read without the GIL) or arrays already copied.
pub(crate) enum Input {
    File(PathBuf, ReadSpec),
    Ready(Track, Vec<String>),
}

impl Input {
    pub(crate) fn new(src: Source<'_>, spec: ReadSpec, name: &str) -> Res<Input> {
        Ok(match src {
            Source::Path(p) => Input::File(p, spec),
            Source::Arrays((t, xyz, q)) => {
                let (track, warnings) =
                    track_from_arrays(name, t.as_array(), xyz.as_array(), q.as_array())?;
                Input::Ready(track, warnings)
            }
        })
    }

    /// The name in messages: the path, or `reference`/`estimate`.
    pub(crate) fn name(&self, default: &str) -> String {
        match self {
            Input::File(p, _) => p.display().to_string(),
            Input::Ready(..) => default.to_string(),
        }
    }

    pub(crate) fn load(self) -> Res<Loaded> {
        match self {
            Input::Ready(t, w) => Ok((t, w)),
            Input::File(path, spec) => read_path(&path, &spec),
        }
    }
}

/// Read one file as evalctl's commands do (cli::input::load), warnings as text.
pub(crate) fn read_path(path: &Path, spec: &ReadSpec) -> Res<Loaded> {
    let loaded = match &spec.times {
        Some(times) => {
            if matches!(spec.format, Some(f) if f != Format::Kitti) {
                return Err(Fail::Value(
                    "a times file only applies to KITTI poses (format=\"kitti\")".into(),
                ));
            }
            io::kitti::read_with_times(path, times)?
        }
        None => io::read_with(path, spec.format, &spec.sel)?,
    };
    let warnings = loaded
        .warnings
        .iter()
        .map(|w| format!("{}: {w}", path.display()))
        .collect();
    Ok((loaded.track, warnings))
}

/// A loaded track and its reader's warnings.
pub(crate) type Loaded = (Track, Vec<String>);

/// The two inputs of an evaluation, from the Python call.
pub(crate) struct Pair {
    pub(crate) gt: Input,
    pub(crate) est: Input,
    pub(crate) names: (String, String),
}

/// Both tracks of a pair, loaded, and their readers' warnings (the ground
/// truth's first).
pub(crate) struct Tracks {
    pub(crate) gt: Track,
    pub(crate) est: Track,
    pub(crate) warnings: Vec<String>,
}

impl Pair {
    /// The pair of a call; arrays are checked and copied here, with the GIL.
    pub(crate) fn new(py: Python<'_>, gt: Source<'_>, est: Source<'_>, o: &Opts) -> PyResult<Pair> {
        let gspec = ReadSpec::from_opts(o.dict("ref_read")?)?;
        let espec = ReadSpec::from_opts(o.dict("est_read")?)?;
        let build = || -> Res<Pair> {
            let gt = Input::new(gt, gspec, "reference")?;
            let est = Input::new(est, espec, "estimate")?;
            let names = (gt.name("reference"), est.name("estimate"));
            Ok(Pair { gt, est, names })
        };
        build().map_err(|e| e.into_py(py))
    }

    pub(crate) fn label(&self) -> String {
        format!("{} vs {}", self.names.0, self.names.1)
    }

    /// Both tracks, read side by side (parsing dominates on large files).
    pub(crate) fn load(self) -> Res<Tracks> {
        let (gt, est) = (self.gt, self.est);
        std::thread::scope(|s| {
            let g = s.spawn(move || gt.load());
            let e = est.load();
            let (gt, mut warnings) = g
                .join()
                .unwrap_or_else(|_| Err(Fail::Other("the reader thread panicked".into())))?;
            let (est, we) = e?;
            warnings.extend(we);
            Ok(Tracks { gt, est, warnings })
        })
    }
}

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

use std::path::{Path, PathBuf};

use nalgebra::{Matrix4, Quaternion, UnitQuaternion, Vector3};
use numpy::ndarray::{Array2, ArrayView1, ArrayView2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use posetools::io::bag::Selection;
use posetools::io::{self, Format, ReadError as IoError};
use posetools::metrics::kitti::{kitti_tracks, KittiConfig, KITTI_LENGTHS, KITTI_STEP};
use posetools::metrics::rpe::{self, DeltaUnit, RpeOptions};
use posetools::metrics::thesis::{
    register_associated, score_tracks, ScoreError, ScoreOptions, Thresholds, DEFAULT_U1, DEFAULT_U2,
};
use posetools::metrics::{ape, prepare_owned, MetricError, Plane, PoseRelation, PrepareOptions};
use posetools::offset::{OffsetReport, OffsetSpec};
use posetools::register::align::{AlignMode, AlignWindow};
use posetools::register::presets::{Preset, RegistrationMethod};
use posetools::register::scale::{Fit, ScaleEstimator};
use posetools::register::umeyama::{Shape, ShapeKind};
use posetools::register::Sim3;
use posetools::stats::Statistics;
use posetools::sync::{self, SyncMethod, SyncOptions, DEFAULT_MAX_DIFF};
use posetools::Track;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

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
enum Fail {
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
    fn context(self, prefix: &str) -> Fail {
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

    fn into_py(self, py: Python<'_>) -> PyErr {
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

type Res<T> = Result<T, Fail>;

// --- options -------------------------------------------------------------

/// The options dict the Python layer passes: typed getters with the key in
/// the error message. `None` values count as absent.
struct Opts<'a, 'py>(&'a Bound<'py, PyDict>);

impl<'py> Opts<'_, 'py> {
    fn item(&self, k: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        Ok(self.0.get_item(k)?.filter(|v| !v.is_none()))
    }

    fn bad(k: &str, e: PyErr) -> PyErr {
        PyValueError::new_err(format!("{k}: {e}"))
    }

    fn f64(&self, k: &str) -> PyResult<Option<f64>> {
        self.item(k)?
            .map(|v| v.extract::<f64>().map_err(|e| Self::bad(k, e)))
            .transpose()
    }

    fn usize(&self, k: &str) -> PyResult<Option<usize>> {
        self.item(k)?
            .map(|v| v.extract::<usize>().map_err(|e| Self::bad(k, e)))
            .transpose()
    }

    fn u64(&self, k: &str) -> PyResult<Option<u64>> {
        self.item(k)?
            .map(|v| v.extract::<u64>().map_err(|e| Self::bad(k, e)))
            .transpose()
    }

    fn bool(&self, k: &str) -> PyResult<bool> {
        Ok(self
            .item(k)?
            .map(|v| v.extract::<bool>().map_err(|e| Self::bad(k, e)))
            .transpose()?
            .unwrap_or(false))
    }

    fn string(&self, k: &str) -> PyResult<Option<String>> {
        self.item(k)?
            .map(|v| v.extract::<String>().map_err(|e| Self::bad(k, e)))
            .transpose()
    }

    fn f64_list(&self, k: &str) -> PyResult<Option<Vec<f64>>> {
        self.item(k)?
            .map(|v| v.extract::<Vec<f64>>().map_err(|e| Self::bad(k, e)))
            .transpose()
    }

    fn pair(&self, k: &str) -> PyResult<Option<(String, String)>> {
        self.item(k)?
            .map(|v| v.extract::<(String, String)>().map_err(|e| Self::bad(k, e)))
            .transpose()
    }

    fn dict(&self, k: &str) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.item(k)?
            .map(|v| v.cast_into::<PyDict>().map_err(|e| Self::bad(k, e.into())))
            .transpose()
    }
}

fn value_err(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

/// Lower case with `_` as `-`: evo's spellings (`trans_part`) and ours (`angle-deg`) alike.
fn norm_name(s: &str) -> String {
    s.trim().to_ascii_lowercase().replace('_', "-")
}

fn parse_format(s: &str) -> PyResult<Option<Format>> {
    Ok(match norm_name(s).as_str() {
        "auto" => None,
        "tum" => Some(Format::Tum),
        "kitti" => Some(Format::Kitti),
        "euroc" => Some(Format::Euroc),
        "bag" | "ros1" => Some(Format::Bag),
        "bag2" | "ros2" => Some(Format::Bag2),
        "mcap" => Some(Format::Mcap),
        other => {
            return Err(value_err(format!(
                "format {other:?}: use auto, tum, kitti, euroc, bag, bag2 or mcap"
            )))
        }
    })
}

fn parse_align(s: &str) -> PyResult<AlignMode> {
    Ok(match norm_name(s).as_str() {
        "none" => AlignMode::None,
        "origin" => AlignMode::Origin,
        "se3" => AlignMode::Se3,
        "sim3" => AlignMode::Sim3,
        "scale" => AlignMode::Scale,
        "posyaw" | "pos-yaw" => AlignMode::PosYaw,
        other => {
            return Err(value_err(format!(
                "align {other:?}: use none, origin, se3, sim3, scale or posyaw"
            )))
        }
    })
}

fn parse_relation(s: &str) -> PyResult<PoseRelation> {
    Ok(match norm_name(s).as_str() {
        "trans" | "trans-part" | "translation-part" => PoseRelation::Trans,
        "rot" | "rot-part" | "rotation-part" => PoseRelation::Rot,
        "full" | "full-transformation" => PoseRelation::Full,
        "angle-deg" | "rotation-angle-deg" => PoseRelation::AngleDeg,
        "angle-rad" | "rotation-angle-rad" => PoseRelation::AngleRad,
        "point-distance" => PoseRelation::PointDistance,
        "x" => PoseRelation::X,
        "y" => PoseRelation::Y,
        "z" => PoseRelation::Z,
        other => {
            return Err(value_err(format!(
                "pose_relation {other:?}: use trans_part, rot_part, full, angle_deg, angle_rad, \
                 point_distance, x, y or z"
            )))
        }
    })
}

fn parse_delta_unit(s: &str) -> PyResult<DeltaUnit> {
    Ok(match norm_name(s).as_str() {
        "f" | "frames" => DeltaUnit::Frames,
        "m" | "meters" | "metres" => DeltaUnit::Meters,
        "s" | "seconds" => DeltaUnit::Seconds,
        "d" | "deg" | "degrees" => DeltaUnit::Degrees,
        "r" | "rad" | "radians" => DeltaUnit::Radians,
        other => {
            return Err(value_err(format!(
                "delta_unit {other:?}: use f (frames), m (metres), s (seconds), d (degrees) \
                 or r (radians)"
            )))
        }
    })
}

fn parse_sync(o: &Opts) -> PyResult<SyncOptions> {
    let method = match o.string("sync")?.as_deref().map(norm_name).as_deref() {
        None | Some("nearest") => SyncMethod::Nearest,
        Some("one-to-one") => SyncMethod::OneToOne,
        Some("interpolate") | Some("interpolation") => SyncMethod::Interpolate,
        Some(other) => {
            return Err(value_err(format!(
                "sync {other:?}: use nearest, one_to_one or interpolate"
            )))
        }
    };
    let max_diff = o.f64("max_diff")?.unwrap_or(DEFAULT_MAX_DIFF);
    if !(max_diff.is_finite() && max_diff >= 0.0) {
        return Err(value_err(
            "max_diff must be a non-negative number of seconds",
        ));
    }
    let max_gap = o.f64("max_gap")?;
    if matches!(max_gap, Some(g) if g.is_nan() || g <= 0.0) {
        return Err(value_err("max_gap must be a positive number of seconds"));
    }
    Ok(SyncOptions {
        method,
        max_diff,
        offset: 0.0,
        max_gap,
    })
}

/// `offset`: seconds, or `"auto"` / `"auto:MAX_S"`.
fn parse_offset(o: &Opts) -> PyResult<OffsetSpec> {
    let Some(v) = o.item("offset")? else {
        return Ok(OffsetSpec::Fixed(0.0));
    };
    if let Ok(x) = v.extract::<f64>() {
        if !x.is_finite() {
            return Err(value_err("offset must be a finite number of seconds"));
        }
        return Ok(OffsetSpec::Fixed(x));
    }
    let s: String = v
        .extract()
        .map_err(|_| value_err("offset: a number of seconds, \"auto\" or \"auto:MAX_S\""))?;
    s.parse().map_err(value_err)
}

/// The prepare options of ape/rpe/align (the CLI's `prepare_options`).
fn prepare_options(o: &Opts) -> PyResult<PrepareOptions> {
    let align = parse_align(o.string("align")?.as_deref().unwrap_or("none"))?;
    let robust = o
        .string("robust")?
        .map(|n| n.parse::<Preset>().map_err(value_err))
        .transpose()?;
    if robust.is_some() && !matches!(align, AlignMode::Se3 | AlignMode::Sim3) {
        return Err(value_err("robust needs align=\"se3\" or align=\"sim3\""));
    }
    let align_window = match (o.usize("align_first")?, o.f64("align_first_seconds")?) {
        (Some(_), Some(_)) => {
            return Err(value_err(
                "give align_first (poses) or align_first_seconds, not both",
            ))
        }
        (Some(n), None) => AlignWindow::FirstN(n),
        (None, Some(t)) => AlignWindow::FirstSeconds(t),
        (None, None) => AlignWindow::All,
    };
    let project = match o
        .string("project_to_plane")?
        .as_deref()
        .map(norm_name)
        .as_deref()
    {
        None => None,
        Some("xy") => Some(Plane::Xy),
        Some("xz") => Some(Plane::Xz),
        Some("yz") => Some(Plane::Yz),
        Some(other) => {
            return Err(value_err(format!(
                "project_to_plane {other:?}: use xy, xz or yz"
            )))
        }
    };
    Ok(PrepareOptions {
        sync: parse_sync(o)?,
        t_start: o.f64("t_start")?,
        t_end: o.f64("t_end")?,
        align,
        align_window,
        robust,
        seed: o.u64("seed")?.unwrap_or(0),
        project,
    })
}

// --- inputs --------------------------------------------------------------

/// A track as the Python layer passes it: a path, or `(stamps, xyz, quat_wxyz)`.
#[derive(FromPyObject)]
enum Source<'py> {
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
struct ReadSpec {
    format: Option<Format>,
    sel: Selection,
    times: Option<PathBuf>,
}

impl ReadSpec {
    fn from_opts(d: Option<Bound<'_, PyDict>>) -> PyResult<ReadSpec> {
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
enum Input {
    File(PathBuf, ReadSpec),
    Ready(Track, Vec<String>),
}

impl Input {
    fn new(src: Source<'_>, spec: ReadSpec, name: &str) -> Res<Input> {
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
    fn name(&self, default: &str) -> String {
        match self {
            Input::File(p, _) => p.display().to_string(),
            Input::Ready(..) => default.to_string(),
        }
    }

    fn load(self) -> Res<Loaded> {
        match self {
            Input::Ready(t, w) => Ok((t, w)),
            Input::File(path, spec) => read_path(&path, &spec),
        }
    }
}

/// Read one file as evalctl's commands do (cli::input::load), warnings as text.
fn read_path(path: &Path, spec: &ReadSpec) -> Res<Loaded> {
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
type Loaded = (Track, Vec<String>);

/// Both tracks, read side by side (parsing dominates on large files).
fn load_pair(gt: Input, est: Input) -> Res<(Loaded, Loaded)> {
    std::thread::scope(|s| {
        let g = s.spawn(move || gt.load());
        let e = est.load();
        let g = g
            .join()
            .unwrap_or_else(|_| Err(Fail::Other("the reader thread panicked".into())));
        Ok((g?, e?))
    })
}

/// A track from numpy arrays, with the readers' rules: finite numbers, time
/// never going backwards, no zero quaternion; non-unit quaternions normalised
/// and duplicate stamps kept, each reported once.
fn track_from_arrays(
    name: &str,
    t: ArrayView1<'_, f64>,
    xyz: ArrayView2<'_, f64>,
    q: ArrayView2<'_, f64>,
) -> Res<Loaded> {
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

/// The two inputs of an evaluation, from the Python call.
struct Pair {
    gt: Input,
    est: Input,
    names: (String, String),
}

impl Pair {
    fn new(gt: Source<'_>, est: Source<'_>, o: &Opts) -> PyResult<Res<Pair>> {
        let gspec = ReadSpec::from_opts(o.dict("ref_read")?)?;
        let espec = ReadSpec::from_opts(o.dict("est_read")?)?;
        let build = || -> Res<Pair> {
            let gt = Input::new(gt, gspec, "reference")?;
            let est = Input::new(est, espec, "estimate")?;
            let names = (gt.name("reference"), est.name("estimate"));
            Ok(Pair { gt, est, names })
        };
        Ok(build())
    }

    fn label(&self) -> String {
        format!("{} vs {}", self.names.0, self.names.1)
    }
}

// --- shared steps ----------------------------------------------------------

/// `offset="auto"` resolved on the loaded tracks (the ground truth cropped to
/// t_start/t_end as the evaluation is), as evalctl's `resolve_offset`.
fn resolve_offset(
    spec: OffsetSpec,
    gt: &Track,
    est: &Track,
    opts: &mut PrepareOptions,
) -> Res<OffsetReport> {
    match spec {
        OffsetSpec::Fixed(v) => {
            opts.sync.offset = v;
            Ok(OffsetReport::fixed(v))
        }
        OffsetSpec::Auto { max } => {
            let cropped;
            let g = if opts.t_start.is_some() || opts.t_end.is_some() {
                cropped = gt.crop(opts.t_start, opts.t_end);
                &cropped
            } else {
                gt
            };
            let e = posetools::offset::estimate(g, est, max, opts.align != AlignMode::Se3)
                .map_err(|e| Fail::Other(e.to_string()))?;
            opts.sync.offset = e.value;
            Ok(e.report())
        }
    }
}

/// Estimate poses that can match at all (inside t_start/t_end ± max_diff).
fn matchable(est: &Track, opts: &PrepareOptions) -> usize {
    if opts.t_start.is_none() && opts.t_end.is_none() {
        return est.len();
    }
    let lo = opts.t_start.unwrap_or(f64::NEG_INFINITY) - opts.sync.max_diff;
    let hi = opts.t_end.unwrap_or(f64::INFINITY) + opts.sync.max_diff;
    est.stamps
        .iter()
        .filter(|&&t| (lo..=hi).contains(&(t + opts.sync.offset)))
        .count()
}

fn sparse_warning(
    warnings: &mut Vec<String>,
    matched: usize,
    n: usize,
    n_gt: usize,
    s: &SyncOptions,
) {
    if let Some(w) = sync::sparse_match_warning(matched, n, n_gt, s) {
        warnings.push(w);
    }
}

/// What ape, rpe and align share: loaded, offset resolved, prepared.
struct Prepared {
    p: posetools::metrics::Prepared,
    opts: PrepareOptions,
    offset: OffsetReport,
    n_gt: usize,
    n_est: usize,
    warnings: Vec<String>,
    /// The whole estimate before alignment (align only).
    whole: Option<Track>,
}

fn prepare(pair: Pair, mut opts: PrepareOptions, spec: OffsetSpec, keep: bool) -> Res<Prepared> {
    let label = pair.label();
    let ((gt, mut warnings), (est, we)) = load_pair(pair.gt, pair.est)?;
    warnings.extend(we);
    let offset = resolve_offset(spec, &gt, &est, &mut opts).map_err(|e| e.context(&label))?;
    let (n_gt, n_est, n_matchable) = (gt.len(), est.len(), matchable(&est, &opts));
    let whole = keep.then(|| est.clone());
    let p = prepare_owned(gt, est, &opts).map_err(|e| Fail::from(e).context(&label))?;
    sparse_warning(
        &mut warnings,
        p.association.len(),
        n_matchable,
        n_gt,
        &opts.sync,
    );
    Ok(Prepared {
        p,
        opts,
        offset,
        n_gt,
        n_est,
        warnings,
        whole,
    })
}

// --- outputs ---------------------------------------------------------------

type Dict<'py> = Bound<'py, PyDict>;

fn rows<'py>(py: Python<'py>, n: usize, m: usize, flat: Vec<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_vec((n, m), flat)
        .expect("n rows of m values")
        .into_pyarray(py)
}

fn track_tuple<'py>(py: Python<'py>, t: &Track) -> PyResult<Bound<'py, PyAny>> {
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

fn matrix4<'py>(py: Python<'py>, m: &Matrix4<f64>) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = (0..4)
        .flat_map(|i| (0..4).map(move |j| m[(i, j)]))
        .collect();
    rows(py, 4, 4, flat)
}

fn stats_dict<'py>(py: Python<'py>, s: &Statistics) -> PyResult<Dict<'py>> {
    let d = PyDict::new(py);
    for (k, v) in [
        ("rmse", s.rmse),
        ("mean", s.mean),
        ("median", s.median),
        ("std", s.std),
        ("min", s.min),
        ("max", s.max),
        ("sse", s.sse),
    ] {
        d.set_item(k, v)?;
    }
    Ok(d)
}

fn offset_dict<'py>(py: Python<'py>, o: &OffsetReport) -> PyResult<Dict<'py>> {
    let d = PyDict::new(py);
    d.set_item("value", o.value)?;
    d.set_item("method", &o.method)?;
    d.set_item("coarse", o.coarse)?;
    d.set_item("search", o.search)?;
    d.set_item("correlation", o.correlation)?;
    Ok(d)
}

fn shape_dict<'py>(py: Python<'py>, s: &Option<Shape>) -> PyResult<Bound<'py, PyAny>> {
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

fn index_array<'py>(py: Python<'py>, v: &[usize]) -> Bound<'py, PyArray1<i64>> {
    v.iter()
        .map(|&i| i as i64)
        .collect::<Vec<_>>()
        .into_pyarray(py)
}

/// Keys every evaluation returns: both names, the counts, the offset, warnings.
fn common<'py>(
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

fn prepared_dict<'py>(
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

/// Run `f` without the GIL, turning its failure into the package's exception.
fn detached<T: Send>(py: Python<'_>, f: impl FnOnce() -> Res<T> + Send) -> PyResult<T> {
    py.detach(f).map_err(|e| e.into_py(py))
}

// --- the functions -----------------------------------------------------------

/// Read one track: `(stamps, xyz, quat_wxyz, format, warnings)`.
#[pyfunction]
#[pyo3(signature = (path, read=None))]
fn read<'py>(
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
fn detect_format(path: &Path) -> Format {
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
fn topics(py: Python<'_>, path: PathBuf) -> PyResult<Vec<(String, String, u64)>> {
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
fn to_text<'py>(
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

/// APE (evalctl ape).
#[pyfunction]
#[pyo3(name = "ape")]
fn ape_py<'py>(
    py: Python<'py>,
    gt: Source<'py>,
    est: Source<'py>,
    opts: Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyAny>> {
    let o = Opts(&opts);
    let popts = prepare_options(&o)?;
    let spec = parse_offset(&o)?;
    let rel = parse_relation(o.string("pose_relation")?.as_deref().unwrap_or("trans"))?;
    let pair = Pair::new(gt, est, &o)?.map_err(|e| e.into_py(py))?;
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
fn rpe_py<'py>(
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
    let pair = Pair::new(gt, est, &o)?.map_err(|e| e.into_py(py))?;
    let names = pair.names.clone();
    let label = pair.label();
    if o.bool("tum_fixed_delta")? {
        let mut popts = popts;
        let (out, offset, n_gt, n_est, warnings) = detached(py, || {
            let ((gt, mut warnings), (est, we)) = load_pair(pair.gt, pair.est)?;
            warnings.extend(we);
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
fn align_py<'py>(
    py: Python<'py>,
    gt: Source<'py>,
    est: Source<'py>,
    opts: Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyAny>> {
    let o = Opts(&opts);
    let popts = prepare_options(&o)?;
    let spec = parse_offset(&o)?;
    let pair = Pair::new(gt, est, &o)?.map_err(|e| e.into_py(py))?;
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
fn sync_py<'py>(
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
    let pair = Pair::new(gt, est, &o)?.map_err(|e| e.into_py(py))?;
    let names = pair.names.clone();
    let label = pair.label();
    let (a, offset, n_gt, n_est, warnings) = detached(py, || {
        let ((gt, mut warnings), (est, we)) = load_pair(pair.gt, pair.est)?;
        warnings.extend(we);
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
fn offset_py<'py>(
    py: Python<'py>,
    gt: Source<'py>,
    est: Source<'py>,
    opts: Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyAny>> {
    let o = Opts(&opts);
    let max = o.f64("max")?.unwrap_or(posetools::offset::DEFAULT_MAX);
    let with_scale = o.bool("with_scale")?;
    let pair = Pair::new(gt, est, &o)?.map_err(|e| e.into_py(py))?;
    let label = pair.label();
    let e = detached(py, || {
        let ((gt, _), (est, _)) = load_pair(pair.gt, pair.est)?;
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

/// The registration of the scoring commands: none, se3 or sim3, optionally robust.
fn method_of(o: &Opts, default: &str) -> PyResult<(RegistrationMethod, AlignMode)> {
    let align = parse_align(o.string("align")?.as_deref().unwrap_or(default))?;
    let robust = o
        .string("robust")?
        .map(|n| n.parse::<Preset>().map_err(value_err))
        .transpose()?;
    let seed = o.u64("seed")?.unwrap_or(0);
    let fit = match align {
        AlignMode::None => None,
        AlignMode::Se3 => Some(Fit {
            with_scale: false,
            scale: ScaleEstimator::Projection,
        }),
        AlignMode::Sim3 => Some(Fit {
            with_scale: true,
            scale: ScaleEstimator::Projection,
        }),
        other => {
            return Err(value_err(format!(
                "align {:?}: this metric registers with none, se3 or sim3",
                other.name()
            )))
        }
    };
    let m = match (fit, robust) {
        (None, None) => RegistrationMethod::Identity,
        (None, Some(_)) => return Err(value_err("robust needs align=\"se3\" or \"sim3\"")),
        (Some(fit), None) => RegistrationMethod::LeastSquares(fit),
        (Some(fit), Some(preset)) => RegistrationMethod::Robust { preset, fit, seed },
    };
    Ok((m, align))
}

/// The scoring commands' sync with the offset resolved (SE3 fine stage for se3, else Sim3).
fn score_sync(
    sync: SyncOptions,
    spec: OffsetSpec,
    gt: &Track,
    est: &Track,
    align: AlignMode,
) -> Res<(SyncOptions, OffsetReport)> {
    match spec {
        OffsetSpec::Fixed(v) => Ok((SyncOptions { offset: v, ..sync }, OffsetReport::fixed(v))),
        OffsetSpec::Auto { max } => {
            let e = posetools::offset::estimate(gt, est, max, align != AlignMode::Se3)
                .map_err(|e| Fail::Other(e.to_string()))?;
            Ok((
                SyncOptions {
                    offset: e.value,
                    ..sync
                },
                e.report(),
            ))
        }
    }
}

/// The KITTI odometry metric (evalctl kitti).
#[pyfunction]
#[pyo3(name = "kitti")]
fn kitti_py<'py>(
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
    let pair = Pair::new(gt, est, &o)?.map_err(|e| e.into_py(py))?;
    let names = pair.names.clone();
    let label = pair.label();
    let (reg, r, offset, n_gt, n_est, warnings) = detached(py, || {
        let ((gt, mut warnings), (est, we)) = load_pair(pair.gt, pair.est)?;
        warnings.extend(we);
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

/// Frame stamps of an `rgb.txt`-like file: the first number of every data line.
fn read_frame_stamps(path: &Path) -> Res<Vec<f64>> {
    const MAX: u64 = 256 << 20;
    let name = path.display().to_string();
    let read_err = |e: std::io::Error| Fail::Read {
        msg: format!("cannot read the frame list {name}: {e}"),
        file: name.clone(),
        line: None,
        offset: None,
    };
    let len = std::fs::metadata(path).map_err(read_err)?.len();
    if len > MAX {
        return Err(Fail::Read {
            msg: format!("{name}: {len} bytes is more than a frame list can be ({MAX} bytes)"),
            file: name.clone(),
            line: None,
            offset: None,
        });
    }
    let text = std::fs::read_to_string(path).map_err(read_err)?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let first = line.split_whitespace().next().unwrap_or("");
        match first.parse::<f64>() {
            Ok(t) if t.is_finite() => out.push(t),
            _ => {
                return Err(Fail::Read {
                    msg: format!(
                        "{name}:{}: {first:?} is not a timestamp (expected \"timestamp path\" \
                         lines, as rgb.txt)",
                        i + 1
                    ),
                    file: name.clone(),
                    line: Some(i + 1),
                    offset: None,
                })
            }
        }
    }
    Ok(out)
}

/// The thesis metrics M1–M6, M3* and the ATE (evalctl metrics).
#[pyfunction]
#[pyo3(name = "metrics")]
fn metrics_py<'py>(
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
    let pair = Pair::new(gt, est, &o)?.map_err(|e| e.into_py(py))?;
    let names = pair.names.clone();
    let label = pair.label();
    let (s, sync, offset, n_gt, warnings) = detached(py, || {
        let ((gt, mut warnings), (est, we)) = load_pair(pair.gt, pair.est)?;
        warnings.extend(we);
        let (sync, offset) =
            score_sync(sync, spec, &gt, &est, align).map_err(|e| e.context(&label))?;
        let frames = match frames_path {
            Some(p) => Some(read_frame_stamps(&p)?),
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

/// A 4×4 similarity `[sR t; 0 1]` applied to a track (positions `s·R·p + t`,
/// orientations `R·q`), as evo's `transform` of an aligned estimate.
#[pyfunction]
fn transform<'py>(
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

/// The extension module: private to the `posetools` package, which re-exports
/// what users call.
#[pymodule]
fn _posetools(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("PosetoolsError", py.get_type::<PosetoolsError>())?;
    m.add("ReadError", py.get_type::<ReadError>())?;
    m.add("SyncError", py.get_type::<SyncError>())?;
    m.add("AlignmentError", py.get_type::<AlignmentError>())?;
    m.add_function(wrap_pyfunction!(read, m)?)?;
    m.add_function(wrap_pyfunction!(topics, m)?)?;
    m.add_function(wrap_pyfunction!(to_text, m)?)?;
    m.add_function(wrap_pyfunction!(ape_py, m)?)?;
    m.add_function(wrap_pyfunction!(rpe_py, m)?)?;
    m.add_function(wrap_pyfunction!(align_py, m)?)?;
    m.add_function(wrap_pyfunction!(sync_py, m)?)?;
    m.add_function(wrap_pyfunction!(offset_py, m)?)?;
    m.add_function(wrap_pyfunction!(kitti_py, m)?)?;
    m.add_function(wrap_pyfunction!(metrics_py, m)?)?;
    m.add_function(wrap_pyfunction!(transform, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

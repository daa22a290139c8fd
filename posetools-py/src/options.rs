//! The options the Python layer passes (a dict per call), turned into
//! posetools' typed options: formats, alignment, pose relations, RPE deltas,
//! time association, offsets, and the registration of the scoring commands.
//! A bad value is a `ValueError` naming the key and what it accepts.

use posetools::io::Format;
use posetools::metrics::rpe::DeltaUnit;
use posetools::metrics::{Plane, PoseRelation, PrepareOptions};
use posetools::offset::OffsetSpec;
use posetools::register::align::{AlignMode, AlignWindow};
use posetools::register::presets::{fit_of, Preset, RegistrationMethod};
use posetools::register::scale::ScaleEstimator;
use posetools::sync::{SyncMethod, SyncOptions, DEFAULT_MAX_DIFF};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The options dict the Python layer passes: typed getters with the key in
/// the error message. `None` values count as absent.
pub(crate) struct Opts<'a, 'py>(pub(crate) &'a Bound<'py, PyDict>);

impl<'py> Opts<'_, 'py> {
    pub(crate) fn item(&self, k: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        Ok(self.0.get_item(k)?.filter(|v| !v.is_none()))
    }

    pub(crate) fn bad(k: &str, e: PyErr) -> PyErr {
        PyValueError::new_err(format!("{k}: {e}"))
    }

    pub(crate) fn f64(&self, k: &str) -> PyResult<Option<f64>> {
        self.item(k)?
            .map(|v| v.extract::<f64>().map_err(|e| Self::bad(k, e)))
            .transpose()
    }

    pub(crate) fn usize(&self, k: &str) -> PyResult<Option<usize>> {
        self.item(k)?
            .map(|v| v.extract::<usize>().map_err(|e| Self::bad(k, e)))
            .transpose()
    }

    pub(crate) fn u64(&self, k: &str) -> PyResult<Option<u64>> {
        self.item(k)?
            .map(|v| v.extract::<u64>().map_err(|e| Self::bad(k, e)))
            .transpose()
    }

    pub(crate) fn bool(&self, k: &str) -> PyResult<bool> {
        Ok(self
            .item(k)?
            .map(|v| v.extract::<bool>().map_err(|e| Self::bad(k, e)))
            .transpose()?
            .unwrap_or(false))
    }

    pub(crate) fn string(&self, k: &str) -> PyResult<Option<String>> {
        self.item(k)?
            .map(|v| v.extract::<String>().map_err(|e| Self::bad(k, e)))
            .transpose()
    }

    pub(crate) fn f64_list(&self, k: &str) -> PyResult<Option<Vec<f64>>> {
        self.item(k)?
            .map(|v| v.extract::<Vec<f64>>().map_err(|e| Self::bad(k, e)))
            .transpose()
    }

    pub(crate) fn pair(&self, k: &str) -> PyResult<Option<(String, String)>> {
        self.item(k)?
            .map(|v| v.extract::<(String, String)>().map_err(|e| Self::bad(k, e)))
            .transpose()
    }

    pub(crate) fn dict(&self, k: &str) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.item(k)?
            .map(|v| v.cast_into::<PyDict>().map_err(|e| Self::bad(k, e.into())))
            .transpose()
    }
}

pub(crate) fn value_err(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

/// Lower case with `_` as `-`: evo's spellings (`trans_part`) and ours (`angle-deg`) alike.
pub(crate) fn norm_name(s: &str) -> String {
    s.trim().to_ascii_lowercase().replace('_', "-")
}

pub(crate) fn parse_format(s: &str) -> PyResult<Option<Format>> {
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

pub(crate) fn parse_align(s: &str) -> PyResult<AlignMode> {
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

pub(crate) fn parse_relation(s: &str) -> PyResult<PoseRelation> {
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

pub(crate) fn parse_delta_unit(s: &str) -> PyResult<DeltaUnit> {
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

pub(crate) fn parse_sync(o: &Opts) -> PyResult<SyncOptions> {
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
pub(crate) fn parse_offset(o: &Opts) -> PyResult<OffsetSpec> {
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
pub(crate) fn prepare_options(o: &Opts) -> PyResult<PrepareOptions> {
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

/// The registration of the scoring commands: none, se3 or sim3, optionally robust.
pub(crate) fn method_of(o: &Opts, default: &str) -> PyResult<(RegistrationMethod, AlignMode)> {
    let align = parse_align(o.string("align")?.as_deref().unwrap_or(default))?;
    let robust = o
        .string("robust")?
        .map(|n| n.parse::<Preset>().map_err(value_err))
        .transpose()?;
    let seed = o.u64("seed")?.unwrap_or(0);
    let fit = fit_of(align, ScaleEstimator::Projection).map_err(|mode| {
        value_err(format!(
            "align {:?}: this metric registers with none, se3 or sim3",
            mode.name()
        ))
    })?;
    let m = RegistrationMethod::of(fit, robust, seed)
        .ok_or_else(|| value_err("robust needs align=\"se3\" or \"sim3\""))?;
    Ok((m, align))
}

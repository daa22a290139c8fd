"""posetools — trajectory analysis for visual SLAM, in Rust, with evo's results.

Read TUM, KITTI and EuRoC files and topics of ROS 1 bags, ROS 2 bags and MCAP
files into numpy arrays; associate in time, align (origin, SE3, Sim3,
scale-only, position+yaw, robust presets), and measure: APE, RPE (evo's and
the TUM script's), the KITTI odometry metric and the thesis metrics M1–M6.

Evaluations return a :class:`Result` shaped like evo's
(``result.stats["rmse"]``, ``result.np_arrays["error_array"]``,
``result.info["title"]``, ``result.trajectories``), with the numbers evo 1.38.1
gives on the same inputs::

    import posetools
    r = posetools.ape("groundtruth.txt", "estimate.txt", align="se3")   # paths or arrays
    print(r.stats["rmse"], r.np_arrays["error_array"].shape)

A track argument is a path (``str`` or ``os.PathLike``), a :class:`Trajectory`,
an evo ``PoseTrajectory3D``/``PosePath3D``, a tuple ``(timestamps, xyz,
quat_wxyz)`` or an ``(n, 8)`` array of TUM rows ``t x y z qx qy qz qw``.

Errors are exceptions: :class:`ReadError` (``file``, ``line`` and ``offset``
attributes and a message naming them), :class:`SyncError`,
:class:`AlignmentError`, all :class:`PosetoolsError` (a ``ValueError``); a bad
option is a ``ValueError``. Warnings (non-unit quaternions, few matched poses)
are :class:`PosetoolsWarning`.
"""

from __future__ import annotations

import os
import warnings as _warnings
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _posetools as _pt
from ._posetools import AlignmentError, PosetoolsError, ReadError, SyncError

__version__: str = _pt.__version__

__all__ = [
    "Trajectory",
    "Result",
    "Alignment",
    "OffsetEstimate",
    "read",
    "topics",
    "write",
    "ape",
    "rpe",
    "kitti",
    "metrics",
    "align",
    "sync",
    "offset",
    "PosetoolsError",
    "ReadError",
    "SyncError",
    "AlignmentError",
    "PosetoolsWarning",
]


class PosetoolsWarning(UserWarning):
    """Something posetools accepted but you should hear about (normalised
    quaternions, duplicate stamps, few matched poses)."""


def _warn(messages: Sequence[str]) -> None:
    for m in messages:
        _warnings.warn(m, PosetoolsWarning, stacklevel=3)


class Trajectory:
    """Timestamped camera-to-world poses, as evo's ``PoseTrajectory3D``.

    ``timestamps`` (n,) seconds, ``positions_xyz`` (n, 3) metres,
    ``orientations_quat_wxyz`` (n, 4) unit Hamilton quaternions ``w x y z``
    (files store ``x y z w``: :meth:`to_tum_array` gives that order).
    """

    __slots__ = ("timestamps", "positions_xyz", "orientations_quat_wxyz", "name", "format")

    def __init__(
        self,
        timestamps: Any,
        positions_xyz: Any,
        orientations_quat_wxyz: Any,
        name: Optional[str] = None,
        format: Optional[str] = None,
    ) -> None:
        self.timestamps = np.ascontiguousarray(timestamps, dtype=np.float64).reshape(-1)
        self.positions_xyz = np.ascontiguousarray(positions_xyz, dtype=np.float64).reshape(-1, 3)
        self.orientations_quat_wxyz = np.ascontiguousarray(
            orientations_quat_wxyz, dtype=np.float64
        ).reshape(-1, 4)
        n = len(self.timestamps)
        if len(self.positions_xyz) != n or len(self.orientations_quat_wxyz) != n:
            raise ValueError(
                f"{n} timestamps, {len(self.positions_xyz)} positions and "
                f"{len(self.orientations_quat_wxyz)} quaternions: one of each per pose"
            )
        self.name = name
        self.format = format

    @classmethod
    def _from(cls, arrays: Tuple[np.ndarray, np.ndarray, np.ndarray], name=None, format=None):
        t = cls.__new__(cls)
        t.timestamps, t.positions_xyz, t.orientations_quat_wxyz = arrays
        t.name = name
        t.format = format
        return t

    @property
    def num_poses(self) -> int:
        """Number of poses."""
        return len(self.timestamps)

    def __len__(self) -> int:
        return len(self.timestamps)

    @property
    def poses_se3(self) -> np.ndarray:
        """The poses as an (n, 4, 4) array of homogeneous camera-to-world matrices."""
        w, x, y, z = self.orientations_quat_wxyz.T
        n = len(w)
        m = np.zeros((n, 4, 4))
        m[:, 0, 0] = 1 - 2 * (y * y + z * z)
        m[:, 0, 1] = 2 * (x * y - z * w)
        m[:, 0, 2] = 2 * (x * z + y * w)
        m[:, 1, 0] = 2 * (x * y + z * w)
        m[:, 1, 1] = 1 - 2 * (x * x + z * z)
        m[:, 1, 2] = 2 * (y * z - x * w)
        m[:, 2, 0] = 2 * (x * z - y * w)
        m[:, 2, 1] = 2 * (y * z + x * w)
        m[:, 2, 2] = 1 - 2 * (x * x + y * y)
        m[:, :3, 3] = self.positions_xyz
        m[:, 3, 3] = 1
        return m

    @property
    def distances(self) -> np.ndarray:
        """Distance travelled at every pose (starts at 0), as evo's ``distances``."""
        return _distances(self.positions_xyz)

    @property
    def path_length(self) -> float:
        """Total path length in metres."""
        d = self.distances
        return float(d[-1]) if len(d) else 0.0

    def to_tum_array(self) -> np.ndarray:
        """(n, 8) rows ``t x y z qx qy qz qw`` (the TUM file layout)."""
        q = self.orientations_quat_wxyz
        return np.column_stack([self.timestamps, self.positions_xyz, q[:, 1:], q[:, :1]])

    def transform(self, matrix: Any) -> "Trajectory":
        """A copy moved by a 4x4 similarity ``[sR t; 0 1]`` (positions ``s·R·p + t``,
        orientations ``R·q``), e.g. ``result.np_arrays["alignment_transformation_sim3"]``."""
        arrays = _pt.transform(
            self.timestamps,
            self.positions_xyz,
            self.orientations_quat_wxyz,
            np.ascontiguousarray(matrix, dtype=np.float64),
        )
        return Trajectory._from(arrays, self.name, self.format)

    def to_evo(self):
        """This trajectory as an evo ``PoseTrajectory3D`` (needs evo installed)."""
        from evo.core.trajectory import PoseTrajectory3D

        return PoseTrajectory3D(
            positions_xyz=self.positions_xyz.copy(),
            orientations_quat_wxyz=self.orientations_quat_wxyz.copy(),
            timestamps=self.timestamps.copy(),
        )

    def write(self, path: Union[str, "os.PathLike[str]"], format: str = "tum") -> None:
        """Write the trajectory as a text file: ``tum``, ``kitti`` (3x4 rows; the
        stamps are not kept) or ``euroc`` (csv, nanosecond stamps)."""
        write(self, path, format)

    def __repr__(self) -> str:
        span = (
            f", {self.timestamps[0]:.3f} … {self.timestamps[-1]:.3f} s"
            if len(self.timestamps)
            else ""
        )
        name = f" {self.name!r}" if self.name else ""
        return f"<posetools.Trajectory{name}: {len(self)} poses{span}>"


def _distances(xyz: np.ndarray) -> np.ndarray:
    # evo's PosePath3D.distances, operation for operation.
    if len(xyz) == 0:
        return np.zeros(0)
    return np.concatenate(([0], np.cumsum(np.linalg.norm(np.diff(xyz, axis=0), axis=1))))


class Result:
    """An evaluation's result, laid out as evo's ``evo.core.result.Result``.

    ``info`` (title, ref_name, est_name, label and posetools' extras: matched,
    n_ref, n_est, alignment_mode, offset, …), ``stats`` (rmse, mean, median,
    std, min, max, sse for APE/RPE), ``np_arrays`` (``error_array``,
    ``timestamps``, ``seconds_from_start``, ``distances``,
    ``distances_from_start``, ``alignment_transformation_sim3`` when aligned, …)
    and ``trajectories`` (the matched reference and the matched, aligned
    estimate, keyed by their names).
    """

    def __init__(self) -> None:
        self.info: Dict[str, Any] = {}
        self.stats: Dict[str, float] = {}
        self.np_arrays: Dict[str, np.ndarray] = {}
        self.trajectories: Dict[str, Trajectory] = {}

    def pretty_str(self, title: bool = True, stats: bool = True, info: bool = False) -> str:
        """The text evo prints for a result (same layout)."""
        s = ""
        if title and "title" in self.info:
            s += f"{self.info['title']}\n\n"
        if stats:
            for name, val in sorted(self.stats.items()):
                s += f"{name:>10}\t{val:.6f}\n"
        if info:
            for name, val in sorted(self.info.items()):
                s += f"{name:>10}\t{val}\n"
        return s

    def __str__(self) -> str:
        return self.pretty_str(stats=True)

    def __repr__(self) -> str:
        rmse = self.stats.get("rmse")
        head = self.info.get("title", "result").split("\n")[0]
        return f"<posetools.Result {head!r}" + (f" rmse={rmse:.6g}>" if rmse is not None else ">")


@dataclass(frozen=True)
class Alignment:
    """What :func:`align` estimated: the 4x4 ``transform`` ``[sR t; 0 1]`` (also as
    ``rotation`` (3, 3), ``translation`` (3,), ``scale``), the whole estimate
    transformed (``aligned``), the matched pairs it was fitted on (``reference``,
    ``estimate``, the latter aligned), their count and the fitted positions' shape."""

    mode: str
    transform: np.ndarray
    rotation: np.ndarray
    translation: np.ndarray
    scale: float
    aligned: Trajectory
    reference: Trajectory
    estimate: Trajectory
    matched: int
    geometry: Optional[Dict[str, Any]]
    offset: Dict[str, Any]


@dataclass(frozen=True)
class OffsetEstimate:
    """The automatic time offset: ``value`` seconds to add to the estimate's
    stamps, the ``coarse`` angular-speed estimate and its ``correlation``, the
    ``search`` half-width and the aligned ATE rmse at ``value`` (``fine_rmse``)."""

    value: float
    coarse: float
    correlation: float
    search: float
    fine_rmse: float


# --- inputs -------------------------------------------------------------------

TrackLike = Union[str, "os.PathLike[str]", Trajectory, np.ndarray, Tuple[Any, Any, Any], Any]


def _source(x: Any):
    """A path string or ``(t, xyz, wxyz)`` float64 arrays, from any accepted track form."""
    if isinstance(x, (str, os.PathLike)):
        return os.fspath(x)
    if isinstance(x, Trajectory):
        return (x.timestamps, x.positions_xyz, x.orientations_quat_wxyz)
    if hasattr(x, "positions_xyz") and hasattr(x, "orientations_quat_wxyz"):
        # evo's PoseTrajectory3D; a PosePath3D (no stamps) gets the frame index, as KITTI files.
        xyz = np.asarray(x.positions_xyz, dtype=np.float64)
        t = getattr(x, "timestamps", None)
        t = np.arange(len(xyz), dtype=np.float64) if t is None else t
        return _arrays(t, xyz, x.orientations_quat_wxyz)
    if isinstance(x, (tuple, list)) and len(x) == 3:
        return _arrays(*x)
    a = np.asarray(x, dtype=np.float64)
    if a.ndim == 2 and a.shape[1] == 8:
        return _arrays(a[:, 0], a[:, 1:4], a[:, [7, 4, 5, 6]])
    raise TypeError(
        "a track is a path, a posetools.Trajectory, an evo trajectory, a tuple "
        "(timestamps, xyz, quat_wxyz) or an (n, 8) array of TUM rows t x y z qx qy qz qw; "
        f"got {type(x).__name__}"
        + (f" of shape {a.shape}" if isinstance(x, np.ndarray) else "")
    )


def _arrays(t, xyz, q):
    return (
        np.ascontiguousarray(t, dtype=np.float64).reshape(-1),
        np.ascontiguousarray(xyz, dtype=np.float64).reshape(-1, 3),
        np.ascontiguousarray(q, dtype=np.float64).reshape(-1, 4),
    )


def _name(x: Any) -> Optional[str]:
    if isinstance(x, (tuple, list, np.ndarray)):
        return None
    return getattr(x, "name", None) if not isinstance(x, (str, os.PathLike)) else None


def _enum_name(v: Any) -> Any:
    # evo's enums (PoseRelation.translation_part, Unit.meters, Plane.XY) by name.
    if v is None or isinstance(v, (str, int, float)):
        return v
    return getattr(v, "name", v)


def _read_spec(format, topic, tf, bag_time, times) -> Dict[str, Any]:
    return {
        "format": format,
        "topic": topic,
        "tf": _tf(tf),
        "bag_time": bool(bag_time),
        "times": None if times is None else os.fspath(times),
    }


def _tf(tf):
    if tf is None:
        return None
    if isinstance(tf, str):
        parts = tf.split(":")
        if len(parts) != 2 or not all(p.strip() for p in parts):
            raise ValueError(f"tf {tf!r}: expected 'PARENT:CHILD' or a (parent, child) pair")
        return (parts[0].strip(), parts[1].strip())
    parent, child = tf
    return (str(parent), str(child))


def _common(
    format,
    ref_topic,
    est_topic,
    tf,
    ref_tf,
    est_tf,
    bag_time,
    ref_times,
    est_times,
    **rest,
) -> Dict[str, Any]:
    o = {
        "ref_read": _read_spec(format, ref_topic, ref_tf if ref_tf is not None else tf, bag_time, ref_times),
        "est_read": _read_spec(format, est_topic, est_tf if est_tf is not None else tf, bag_time, est_times),
    }
    o.update({k: _enum_name(v) for k, v in rest.items()})
    return o


def _evo_align(align: Any, correct_scale: bool, align_origin: bool, n_to_align: int,
               align_first: Optional[int]) -> Tuple[str, Optional[int]]:
    """evo's ``align=True, correct_scale=…, align_origin=…, n_to_align=…`` as a mode name."""
    if isinstance(align, bool) or correct_scale or align_origin:
        if align_origin and align is True:
            raise ValueError("align and align_origin can't be used simultaneously")
        mode = (
            "origin" if align_origin
            else "sim3" if align is True and correct_scale
            else "se3" if align is True
            else "scale" if correct_scale
            else (align if isinstance(align, str) else "none")
        )
    else:
        mode = align
    if n_to_align is not None and n_to_align != -1:
        if align_first is not None:
            raise ValueError("give align_first or n_to_align, not both")
        align_first = n_to_align
    return mode, align_first


def _names(d: Dict[str, Any], ref: Any, est: Any) -> Tuple[str, str]:
    return (_name(ref) or d["ref_name"], _name(est) or d["est_name"])


def _traj(arrays, name) -> Trajectory:
    return Trajectory._from(arrays, name)


_RELATION_TITLE = {
    "trans": "translation part",
    "rot": "rotation part",
    "full": "full transformation",
    "angle-deg": "rotation angle in degrees",
    "angle-rad": "rotation angle in radians",
    "point-distance": "point distance",
    "x": "x axis",
    "y": "y axis",
    "z": "z axis",
}


def _relation_key(r: Any) -> str:
    s = str(_enum_name(r)).strip().lower().replace("_", "-")
    return {
        "trans-part": "trans",
        "translation-part": "trans",
        "rot-part": "rot",
        "rotation-part": "rot",
        "full-transformation": "full",
        "rotation-angle-deg": "angle-deg",
        "rotation-angle-rad": "angle-rad",
    }.get(s, s)


def _title(metric: str, relation: str, unit: str, mode: str, align_first, extra: str = "") -> str:
    # evo's titles: "APE w.r.t. translation part (m)\n(with SE(3) Umeyama alignment)".
    t = f"{metric} w.r.t. {_RELATION_TITLE.get(relation, relation)}"
    t += f" ({unit})" if unit else ""
    t += extra
    t += {
        "se3": "\n(with SE(3) Umeyama alignment)",
        "sim3": "\n(with Sim(3) Umeyama alignment)",
        "scale": "\n(scale corrected)",
        "origin": "\n(with origin alignment)",
        "posyaw": "\n(with position + yaw alignment)",
    }.get(mode.split("+")[0], "\n(not aligned)")
    if align_first is not None and mode not in ("none", "origin"):
        t += f" (aligned poses: {align_first})"
    return t


def _info(d: Dict[str, Any], names: Tuple[str, str], **extra) -> Dict[str, Any]:
    info = {
        "ref_name": names[0],
        "est_name": names[1],
        "matched": d.get("matched"),
        "n_ref": d["n_ref"],
        "n_est": d["n_est"],
        "alignment_mode": d.get("alignment_mode", "none"),
        "offset": d["offset"],
    }
    if "geometry" in d:
        info["geometry"] = d["geometry"]
    info.update(extra)
    return info


def _pair_result(d: Dict[str, Any], ref: Any, est: Any) -> Tuple[Result, Tuple[str, str]]:
    r = Result()
    names = _names(d, ref, est)
    r.trajectories[names[0]] = _traj(d["ref"], names[0])
    r.trajectories[names[1]] = _traj(d["est"], names[1])
    r.stats.update(d["stats"])
    r.np_arrays["error_array"] = d["errors"]
    if d.get("alignment_mode", "none") != "none":
        r.np_arrays["alignment_transformation_sim3"] = d["alignment"]
    r.np_arrays["ref_indices"] = d["ref_indices"]
    r.np_arrays["est_indices"] = d["est_indices"]
    r.info.update(_info(d, names))
    return r, names


# --- reading and writing ---------------------------------------------------------


def read(
    path: Union[str, "os.PathLike[str]"],
    format: Optional[str] = None,
    *,
    topic: Optional[str] = None,
    tf: Optional[Union[str, Tuple[str, str]]] = None,
    bag_time: bool = False,
    times: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> Trajectory:
    """Read a trajectory file or a topic of a recording into a :class:`Trajectory`.

    ``format``: ``None``/``"auto"`` (detect by magic bytes, layout, content),
    ``"tum"``, ``"kitti"``, ``"euroc"``, ``"bag"`` (ROS 1), ``"bag2"`` (ROS 2 folder or
    ``.db3``), ``"mcap"``. Recordings: ``topic`` (e.g. ``"/groundtruth"``), ``tf``
    (``"PARENT:CHILD"`` on a TFMessage topic, ``/tf`` by default), ``bag_time``
    (recorder time instead of the header stamp). KITTI: ``times`` (its times.txt;
    else time = frame index). Raises :class:`ReadError` naming the file and line.
    """
    d = _pt.read(os.fspath(path), _read_spec(format, topic, tf, bag_time, times))
    _warn(d["warnings"])
    return Trajectory._from(d["track"], os.fspath(path), d["format"])


def topics(path: Union[str, "os.PathLike[str]"]) -> List[Tuple[str, str, int]]:
    """The topics of a ROS 1 bag, ROS 2 bag or MCAP file: ``[(name, type, count)]``."""
    return _pt.topics(os.fspath(path))


def write(traj: TrackLike, path: Union[str, "os.PathLike[str]"], format: str = "tum") -> None:
    """Write a track as ``tum``, ``kitti`` or ``euroc`` text (to a temporary file
    beside ``path``, then renamed: a reader never sees half a file)."""
    t, xyz, q = _as_arrays(traj)
    text = _pt.to_text(t, xyz, q, format)
    path = os.fspath(path)
    tmp = f"{path}.tmp{os.getpid()}"
    try:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def _as_arrays(x: Any):
    s = _source(x)
    if isinstance(s, str):
        tr = read(s)
        return tr.timestamps, tr.positions_xyz, tr.orientations_quat_wxyz
    return s


# --- evaluations -------------------------------------------------------------------


def ape(
    ref: TrackLike,
    est: TrackLike,
    pose_relation: Any = "trans_part",
    *,
    align: Union[str, bool] = "none",
    correct_scale: bool = False,
    align_origin: bool = False,
    n_to_align: int = -1,
    align_first: Optional[int] = None,
    align_first_seconds: Optional[float] = None,
    robust: Optional[str] = None,
    seed: int = 0,
    sync: str = "nearest",
    max_diff: float = 0.01,
    offset: Union[float, str] = 0.0,
    max_gap: Optional[float] = None,
    t_start: Optional[float] = None,
    t_end: Optional[float] = None,
    project_to_plane: Optional[str] = None,
    format: Optional[str] = None,
    ref_topic: Optional[str] = None,
    est_topic: Optional[str] = None,
    tf: Optional[Union[str, Tuple[str, str]]] = None,
    ref_tf: Optional[Union[str, Tuple[str, str]]] = None,
    est_tf: Optional[Union[str, Tuple[str, str]]] = None,
    bag_time: bool = False,
    ref_times: Optional[Union[str, "os.PathLike[str]"]] = None,
    est_times: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> Result:
    """Absolute pose error of ``est`` against ``ref`` (evo_ape; ground truth first).

    Crop the reference to ``[t_start, t_end]`` → associate in time (``sync``:
    ``"nearest"`` as evo, ``"one_to_one"`` as TUM's associate.py, ``"interpolate"``;
    ``max_diff`` s, ``offset`` s added to the estimate's stamps or ``"auto"`` /
    ``"auto:MAX_S"``) → align (``align``: ``none``, ``origin``, ``se3`` (evo ``-a``),
    ``sim3`` (``-as``), ``scale`` (``-s``), ``posyaw``; from the first
    ``align_first`` pairs (evo ``--n_to_align``) or ``align_first_seconds``;
    ``robust``: a preset such as ``"ls-star"``, ``"gransac-5cm"``) → optionally
    project onto a plane (``"xy"``, ``"xz"``, ``"yz"``) → the error per pair.

    ``pose_relation``: evo's names (``"trans_part"``, ``"rot_part"``, ``"full"``,
    ``"angle_deg"``, ``"angle_rad"``, ``"point_distance"``, or an evo
    ``PoseRelation``) or ``"x"``/``"y"``/``"z"`` (one world axis).

    evo's own spelling works too: ``ape(ref, est, PoseRelation.translation_part,
    align=True, correct_scale=True, n_to_align=100)`` (``align_origin=True``), with
    evo trajectories as inputs (synchronised or not: posetools associates them).

    Returns a :class:`Result`: ``stats`` (rmse, mean, median, std, min, max, sse),
    ``np_arrays`` (``error_array``, ``timestamps``, ``seconds_from_start``,
    ``distances``, ``distances_from_start``, ``alignment_transformation_sim3``
    when aligned, ``ref_indices``/``est_indices`` of the pairs), ``trajectories``.
    """
    align, align_first = _evo_align(align, correct_scale, align_origin, n_to_align, align_first)
    rel = _relation_key(pose_relation)
    o = _common(
        format, ref_topic, est_topic, tf, ref_tf, est_tf, bag_time, ref_times, est_times,
        align=align, pose_relation=rel, align_first=align_first,
        align_first_seconds=align_first_seconds, robust=robust, seed=seed, sync=sync,
        max_diff=max_diff, offset=offset, max_gap=max_gap, t_start=t_start, t_end=t_end,
        project_to_plane=project_to_plane,
    )
    d = _pt.ape(_source(ref), _source(est), o)
    _warn(d["warnings"])
    r, names = _pair_result(d, ref, est)
    proj = f"\n(projected to {project_to_plane} plane)" if project_to_plane else ""
    r.info["title"] = _title("APE", rel, d["unit"], d["alignment_mode"], align_first) + proj
    r.info["label"] = f"APE ({d['unit'] or 'unit-less'})"
    t = d["est"][0]
    r.np_arrays["seconds_from_start"] = t - t[0]
    r.np_arrays["timestamps"] = t
    r.np_arrays["distances_from_start"] = _distances(d["ref"][1])
    r.np_arrays["distances"] = _distances(d["est"][1])
    return r


def rpe(
    ref: TrackLike,
    est: TrackLike,
    pose_relation: Any = "trans_part",
    *,
    delta: float = 1.0,
    delta_unit: Any = "f",
    all_pairs: bool = False,
    pairs_from_reference: bool = False,
    delta_tol: Optional[float] = None,
    rel_delta_tol: float = 0.1,
    tum_fixed_delta: bool = False,
    align: Union[str, bool] = "none",
    correct_scale: bool = False,
    align_origin: bool = False,
    n_to_align: int = -1,
    align_first: Optional[int] = None,
    align_first_seconds: Optional[float] = None,
    robust: Optional[str] = None,
    seed: int = 0,
    sync: str = "nearest",
    max_diff: float = 0.01,
    offset: Union[float, str] = 0.0,
    max_gap: Optional[float] = None,
    t_start: Optional[float] = None,
    t_end: Optional[float] = None,
    project_to_plane: Optional[str] = None,
    format: Optional[str] = None,
    ref_topic: Optional[str] = None,
    est_topic: Optional[str] = None,
    tf: Optional[Union[str, Tuple[str, str]]] = None,
    ref_tf: Optional[Union[str, Tuple[str, str]]] = None,
    est_tf: Optional[Union[str, Tuple[str, str]]] = None,
    bag_time: bool = False,
    ref_times: Optional[Union[str, "os.PathLike[str]"]] = None,
    est_times: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> Result:
    """Relative pose error over pose pairs ``delta`` apart (evo_rpe).

    ``delta_unit``: ``"f"`` frames, ``"m"`` metres, ``"s"`` seconds (not in evo),
    ``"d"`` degrees, ``"r"`` radians (or an evo ``Unit``); ``all_pairs`` (every pair
    ``delta`` apart instead of consecutive ones), ``pairs_from_reference``,
    ``delta_tol`` (relative, evo ``--delta_tol``). The other options are
    :func:`ape`'s. ``np_arrays`` holds evo's arrays (``error_array``, and the
    ``timestamps``, ``seconds_from_start``, ``distances``, ``distances_from_start``
    of each pair's second pose) and ``pairs`` (k, 2): indices into the matched poses.

    ``tum_fixed_delta=True``: the TUM benchmark's ``evaluate_rpe.py --fixed_delta``
    instead (raw estimate, no association or alignment): ``error_array`` the
    translation errors (m), ``rot_error_array`` the rotation errors (rad),
    ``info["rot_stats"]`` their statistics, ``np_arrays["tum_pairs"]`` (k, 4).

    evo's spelling works too (``align=True, correct_scale=…, n_to_align=…,
    rel_delta_tol=…``, the relation third).
    """
    align, align_first = _evo_align(align, correct_scale, align_origin, n_to_align, align_first)
    delta_tol = rel_delta_tol if delta_tol is None else delta_tol
    rel = _relation_key(pose_relation)
    o = _common(
        format, ref_topic, est_topic, tf, ref_tf, est_tf, bag_time, ref_times, est_times,
        delta=delta, delta_unit=delta_unit, all_pairs=all_pairs,
        pairs_from_reference=pairs_from_reference, delta_tol=delta_tol,
        tum_fixed_delta=tum_fixed_delta, align=align, pose_relation=rel,
        align_first=align_first, align_first_seconds=align_first_seconds, robust=robust,
        seed=seed, sync=sync, max_diff=max_diff, offset=offset, max_gap=max_gap,
        t_start=t_start, t_end=t_end, project_to_plane=project_to_plane,
    )
    d = _pt.rpe(_source(ref), _source(est), o)
    _warn(d["warnings"])
    unit_name = str(_enum_name(delta_unit))
    if tum_fixed_delta:
        r = Result()
        names = _names(d, ref, est)
        r.stats.update(d["stats"])
        r.np_arrays["error_array"] = d["errors"]
        r.np_arrays["rot_error_array"] = d["rot_errors"]
        r.np_arrays["tum_pairs"] = d["tum_pairs"]
        r.info.update(_info(d, names, rot_stats=d["rot_stats"], matched=len(d["errors"])))
        r.info["title"] = (
            f"RPE (TUM evaluate_rpe.py --fixed_delta, delta {delta} {unit_name}) w.r.t. "
            "translation part (m)\n(not aligned)"
        )
        r.info["label"] = "RPE (m)"
        return r
    r, names = _pair_result(d, ref, est)
    r.info["title"] = _title(
        "RPE", rel, d["unit"], d["alignment_mode"], align_first,
        f" for delta = {delta} ({unit_name})" + (" using all pairs" if all_pairs else " using consecutive pairs"),
    )
    r.info["label"] = f"RPE ({d['unit'] or 'unit-less'})"
    pairs = d["pairs"]
    r.np_arrays["pairs"] = pairs
    # evo: the trajectories reduced to pose 0 and each pair's second pose; the
    # arrays describe the second poses.
    keep = np.concatenate(([0], pairs[:, 1])).astype(np.intp)
    t_est, xyz_est, q_est = d["est"]
    t_ref, xyz_ref, q_ref = d["ref"]
    t = t_est[keep]
    r.np_arrays["seconds_from_start"] = (t - t[0])[1:]
    r.np_arrays["timestamps"] = t[1:]
    r.np_arrays["distances_from_start"] = _distances(xyz_ref[keep])[1:]
    r.np_arrays["distances"] = _distances(xyz_est[keep])[1:]
    r.trajectories[names[0]] = Trajectory._from((t_ref[keep], xyz_ref[keep], q_ref[keep]), names[0])
    r.trajectories[names[1]] = Trajectory._from((t, xyz_est[keep], q_est[keep]), names[1])
    r.info["delta"] = delta
    r.info["delta_unit"] = unit_name
    r.info["pairs"] = len(pairs)
    return r


def kitti(
    ref: TrackLike,
    est: TrackLike,
    *,
    align: str = "none",
    lengths: Optional[Sequence[float]] = None,
    step: int = 10,
    sync: str = "nearest",
    max_diff: float = 0.01,
    offset: Union[float, str] = 0.0,
    format: Optional[str] = None,
    ref_topic: Optional[str] = None,
    est_topic: Optional[str] = None,
    tf: Optional[Union[str, Tuple[str, str]]] = None,
    ref_tf: Optional[Union[str, Tuple[str, str]]] = None,
    est_tf: Optional[Union[str, Tuple[str, str]]] = None,
    bag_time: bool = False,
    ref_times: Optional[Union[str, "os.PathLike[str]"]] = None,
    est_times: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> Result:
    """The KITTI odometry metric (the devkit's evaluate_odometry): translation error
    in percent and rotation error in degrees per 100 m, averaged over segments of
    ``lengths`` metres (default 100, 200, … 800) starting every ``step`` matched frames.

    ``align``: ``none`` (the devkit's assumption), ``se3`` or ``sim3``. ``stats``:
    ``t_err_percent``, ``r_err_deg_per_100m`` (NaN when no segment fits) and
    ``path_length``; ``info``: ``segments``, ``per_length`` (a dict per length);
    ``np_arrays``: ``segment_t_err`` (m/m), ``segment_r_err`` (rad/m),
    ``segment_length``, ``segment_first_frame``, ``segment_last_frame``,
    ``alignment_transformation_sim3``.
    """
    o = _common(
        format, ref_topic, est_topic, tf, ref_tf, est_tf, bag_time, ref_times, est_times,
        align=align, lengths=None if lengths is None else [float(x) for x in lengths],
        step=step, sync=sync, max_diff=max_diff, offset=offset,
    )
    d = _pt.kitti(_source(ref), _source(est), o)
    _warn(d["warnings"])
    nan = float("nan")
    r = Result()
    names = _names(d, ref, est)
    r.trajectories[names[0]] = _traj(d["ref"], names[0])
    r.trajectories[names[1]] = _traj(d["est"], names[1])
    r.stats["t_err_percent"] = nan if d["t_err_percent"] is None else d["t_err_percent"]
    r.stats["r_err_deg_per_100m"] = nan if d["r_err_deg_per_100m"] is None else d["r_err_deg_per_100m"]
    r.stats["path_length"] = d["path_length"]
    for k in ("t_err", "r_err", "length", "first_frame", "last_frame"):
        a = d[f"segment_{k}"]
        r.np_arrays[f"segment_{k}"] = a.astype(np.int64) if k.endswith("frame") else a
    r.np_arrays["alignment_transformation_sim3"] = d["alignment"]
    r.info.update(
        _info(
            d, names, segments=d["segments"], per_length=d["per_length"],
            lengths=d["lengths"], step=d["step"],
        )
    )
    r.info["title"] = (
        f"KITTI odometry metric (segments of {', '.join(f'{x:g}' for x in d['lengths'])} m, "
        f"a start every {d['step']} frames; alignment {d['alignment_mode']})"
    )
    r.info["label"] = "t_err (%)"
    return r


def metrics(
    ref: TrackLike,
    est: TrackLike,
    *,
    u1: float = 0.01,
    u2: float = 0.10,
    frames: Optional[Union[str, "os.PathLike[str]", Sequence[float], np.ndarray]] = None,
    align: str = "sim3",
    robust: Optional[str] = None,
    seed: int = 0,
    sync: str = "nearest",
    max_diff: float = 0.01,
    offset: Union[float, str] = 0.0,
    format: Optional[str] = None,
    ref_topic: Optional[str] = None,
    est_topic: Optional[str] = None,
    tf: Optional[Union[str, Tuple[str, str]]] = None,
    ref_tf: Optional[Union[str, Tuple[str, str]]] = None,
    est_tf: Optional[Union[str, Tuple[str, str]]] = None,
    bag_time: bool = False,
    ref_times: Optional[Union[str, "os.PathLike[str]"]] = None,
    est_times: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> Result:
    """The thesis metrics M1–M6 and M3* (as ``evalctl metrics``), and the ATE.

    ``u1``/``u2``: quality thresholds (m); ``frames``: the sequence's frame list
    (an ``rgb.txt`` path or the frame stamps): m counts the frames inside the
    ground truth's span instead of its samples. ``align``: ``sim3`` (default,
    monocular), ``se3`` or ``none``; ``robust``: a registration preset.

    ``stats``: ``m1``, ``m2_u1``, ``m2_u2``, ``m3``, ``m3_star``, ``m4``, ``m5``,
    ``m6`` (NaN when undefined) and the ATE's ``rmse``, ``mean``, ``median``, ``std``,
    ``min``, ``max``, ``sse``; ``np_arrays``: ``error_array`` (the position error
    d_i of each counted pose) and its ``timestamps``; ``info``: ``n_groundtruth``
    (m), ``n_matched`` (n), ``counted`` (what m and n count), ``u1``, ``u2``, …
    """
    fr_path = fr = None
    if isinstance(frames, (str, os.PathLike)):
        fr_path = os.fspath(frames)
    elif frames is not None:
        fr = [float(x) for x in np.asarray(frames, dtype=np.float64).reshape(-1)]
    o = _common(
        format, ref_topic, est_topic, tf, ref_tf, est_tf, bag_time, ref_times, est_times,
        u1=u1, u2=u2, frames_path=fr_path, frames=fr, align=align, robust=robust,
        seed=seed, sync=sync, max_diff=max_diff, offset=offset,
    )
    d = _pt.metrics(_source(ref), _source(est), o)
    _warn(d["warnings"])
    nan = float("nan")
    r = Result()
    names = _names(d, ref, est)
    m = d["metrics"]
    for k in ("m1", "m2_u1", "m2_u2", "m3", "m3_star", "m4", "m5", "m6"):
        r.stats[k] = nan if m[k] is None else m[k]
    if d["ate"] is not None:
        for k in ("rmse", "mean", "median", "std", "min", "max", "sse"):
            r.stats[k] = d["ate"][k]
    r.np_arrays["error_array"] = d["errors"]
    r.np_arrays["timestamps"] = d["stamps"]
    r.np_arrays["alignment_transformation_sim3"] = d["alignment"]
    r.info.update(
        _info(
            d, names, u1=m["u1"], u2=m["u2"], n_groundtruth=d["n_groundtruth"],
            n_matched=d["n_matched"], counted=d["counted"],
            registration_inliers=d["registration_inliers"], scale=d["scale"],
        )
    )
    r.info["title"] = (
        f"thesis metrics (u1 = {m['u1']} m, u2 = {m['u2']} m, alignment {d['alignment_mode']})"
    )
    r.info["label"] = "d (m)"
    return r


def align(
    ref: TrackLike,
    est: TrackLike,
    mode: str = "sim3",
    *,
    align_first: Optional[int] = None,
    align_first_seconds: Optional[float] = None,
    robust: Optional[str] = None,
    seed: int = 0,
    sync: str = "nearest",
    max_diff: float = 0.01,
    offset: Union[float, str] = 0.0,
    max_gap: Optional[float] = None,
    t_start: Optional[float] = None,
    t_end: Optional[float] = None,
    project_to_plane: Optional[str] = None,
    format: Optional[str] = None,
    ref_topic: Optional[str] = None,
    est_topic: Optional[str] = None,
    tf: Optional[Union[str, Tuple[str, str]]] = None,
    ref_tf: Optional[Union[str, Tuple[str, str]]] = None,
    est_tf: Optional[Union[str, Tuple[str, str]]] = None,
    bag_time: bool = False,
    ref_times: Optional[Union[str, "os.PathLike[str]"]] = None,
    est_times: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> Alignment:
    """Estimate the alignment of ``est`` onto ``ref`` from their time-matched pairs
    and apply it to the whole estimate: ``mode`` ``none``, ``origin``, ``se3``,
    ``sim3``, ``scale`` (only the Umeyama scale: the transform reported is the one
    applied), ``posyaw``; the window and ``robust`` presets as in :func:`ape`."""
    o = _common(
        format, ref_topic, est_topic, tf, ref_tf, est_tf, bag_time, ref_times, est_times,
        align=mode, align_first=align_first, align_first_seconds=align_first_seconds,
        robust=robust, seed=seed, sync=sync, max_diff=max_diff, offset=offset,
        max_gap=max_gap, t_start=t_start, t_end=t_end, project_to_plane=project_to_plane,
    )
    d = _pt.align(_source(ref), _source(est), o)
    _warn(d["warnings"])
    names = _names(d, ref, est)
    return Alignment(
        mode=d["alignment_mode"],
        transform=d["alignment"],
        rotation=d["rotation"],
        translation=d["translation"],
        scale=d["scale"],
        aligned=_traj(d["aligned"], names[1]),
        reference=_traj(d["ref"], names[0]),
        estimate=_traj(d["est"], names[1]),
        matched=d["matched"],
        geometry=d["geometry"],
        offset=d["offset"],
    )


def sync(
    ref: TrackLike,
    est: TrackLike,
    *,
    method: str = "nearest",
    max_diff: float = 0.01,
    offset: Union[float, str] = 0.0,
    max_gap: Optional[float] = None,
    return_indices: bool = False,
    format: Optional[str] = None,
    ref_topic: Optional[str] = None,
    est_topic: Optional[str] = None,
    tf: Optional[Union[str, Tuple[str, str]]] = None,
    ref_tf: Optional[Union[str, Tuple[str, str]]] = None,
    est_tf: Optional[Union[str, Tuple[str, str]]] = None,
    bag_time: bool = False,
    ref_times: Optional[Union[str, "os.PathLike[str]"]] = None,
    est_times: Optional[Union[str, "os.PathLike[str]"]] = None,
):
    """Associate the two tracks in time, as evo's ``sync.associate_trajectories``:
    ``(ref_matched, est_matched)`` (pair k = pose k of each; the estimate keeps its
    own stamps), with ``return_indices=True`` also the index arrays of the pairs
    into ``ref`` and ``est``. ``method``: ``nearest`` (evo), ``one_to_one`` (TUM
    associate.py), ``interpolate`` (the reference interpolated at the estimate's
    stamps, never across a gap longer than ``max_gap``)."""
    o = _common(
        format, ref_topic, est_topic, tf, ref_tf, est_tf, bag_time, ref_times, est_times,
        sync=method, max_diff=max_diff, offset=offset, max_gap=max_gap,
    )
    d = _pt.sync(_source(ref), _source(est), o)
    _warn(d["warnings"])
    names = _names(d, ref, est)
    a, b = _traj(d["ref"], names[0]), _traj(d["est"], names[1])
    if return_indices:
        return a, b, d["ref_indices"], d["est_indices"]
    return a, b


def offset(
    ref: TrackLike,
    est: TrackLike,
    *,
    max: float = 1.0,
    with_scale: bool = True,
    format: Optional[str] = None,
    ref_topic: Optional[str] = None,
    est_topic: Optional[str] = None,
    tf: Optional[Union[str, Tuple[str, str]]] = None,
    ref_tf: Optional[Union[str, Tuple[str, str]]] = None,
    est_tf: Optional[Union[str, Tuple[str, str]]] = None,
    bag_time: bool = False,
    ref_times: Optional[Union[str, "os.PathLike[str]"]] = None,
    est_times: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> OffsetEstimate:
    """Estimate the time offset to add to the estimate's stamps, within ±``max``
    seconds: angular-speed correlation, refined by minimising the aligned ATE
    (Sim3 with ``with_scale``, else SE3) — what ``offset="auto"`` uses."""
    o = _common(
        format, ref_topic, est_topic, tf, ref_tf, est_tf, bag_time, ref_times, est_times,
        max=max, with_scale=with_scale,
    )
    d = _pt.offset(_source(ref), _source(est), o)
    return OffsetEstimate(**d)

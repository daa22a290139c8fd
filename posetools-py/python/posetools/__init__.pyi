"""Type hints of posetools (the docstrings are in __init__.py)."""

import os
from dataclasses import dataclass
from typing import Any, Dict, List, Literal, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

PathLike = Union[str, "os.PathLike[str]"]
Frame = Union[str, Tuple[str, str]]
Floats = npt.NDArray[np.float64]
TrackLike = Union[PathLike, "Trajectory", npt.ArrayLike, Tuple[npt.ArrayLike, npt.ArrayLike, npt.ArrayLike], Any]
Format = Literal["auto", "tum", "kitti", "euroc", "bag", "bag2", "mcap"]
AlignModeName = Literal["none", "origin", "se3", "sim3", "scale", "posyaw"]
SyncName = Literal["nearest", "one_to_one", "interpolate"]
Plane = Literal["xy", "xz", "yz"]

class PosetoolsError(ValueError): ...

class ReadError(PosetoolsError):
    file: str
    line: Optional[int]
    offset: Optional[int]

class SyncError(PosetoolsError): ...
class AlignmentError(PosetoolsError): ...
class PosetoolsWarning(UserWarning): ...

class Trajectory:
    timestamps: Floats
    positions_xyz: Floats
    orientations_quat_wxyz: Floats
    name: Optional[str]
    format: Optional[str]
    def __init__(
        self,
        timestamps: npt.ArrayLike,
        positions_xyz: npt.ArrayLike,
        orientations_quat_wxyz: npt.ArrayLike,
        name: Optional[str] = ...,
        format: Optional[str] = ...,
    ) -> None: ...
    @property
    def num_poses(self) -> int: ...
    def __len__(self) -> int: ...
    @property
    def poses_se3(self) -> Floats: ...
    @property
    def distances(self) -> Floats: ...
    @property
    def path_length(self) -> float: ...
    def to_tum_array(self) -> Floats: ...
    def transform(self, matrix: npt.ArrayLike) -> "Trajectory": ...
    def to_evo(self) -> Any: ...
    def write(self, path: PathLike, format: Literal["tum", "kitti", "euroc"] = ...) -> None: ...

class Result:
    info: Dict[str, Any]
    stats: Dict[str, float]
    np_arrays: Dict[str, np.ndarray]
    trajectories: Dict[str, Trajectory]
    def __init__(self) -> None: ...
    def pretty_str(self, title: bool = ..., stats: bool = ..., info: bool = ...) -> str: ...

@dataclass(frozen=True)
class Alignment:
    mode: str
    transform: Floats
    rotation: Floats
    translation: Floats
    scale: float
    aligned: Trajectory
    reference: Trajectory
    estimate: Trajectory
    matched: int
    geometry: Optional[Dict[str, Any]]
    offset: Dict[str, Any]

@dataclass(frozen=True)
class OffsetEstimate:
    value: float
    coarse: float
    correlation: float
    search: float
    fine_rmse: float

def read(
    path: PathLike,
    format: Optional[Format] = ...,
    *,
    topic: Optional[str] = ...,
    tf: Optional[Frame] = ...,
    bag_time: bool = ...,
    times: Optional[PathLike] = ...,
) -> Trajectory: ...
def topics(path: PathLike) -> List[Tuple[str, str, int]]: ...
def write(traj: TrackLike, path: PathLike, format: Literal["tum", "kitti", "euroc"] = ...) -> None: ...
def ape(
    ref: TrackLike,
    est: TrackLike,
    pose_relation: Any = ...,
    *,
    align: Union[AlignModeName, bool] = ...,
    correct_scale: bool = ...,
    align_origin: bool = ...,
    n_to_align: int = ...,
    align_first: Optional[int] = ...,
    align_first_seconds: Optional[float] = ...,
    robust: Optional[str] = ...,
    seed: int = ...,
    sync: SyncName = ...,
    max_diff: float = ...,
    offset: Union[float, str] = ...,
    max_gap: Optional[float] = ...,
    t_start: Optional[float] = ...,
    t_end: Optional[float] = ...,
    project_to_plane: Optional[Plane] = ...,
    format: Optional[Format] = ...,
    ref_topic: Optional[str] = ...,
    est_topic: Optional[str] = ...,
    tf: Optional[Frame] = ...,
    ref_tf: Optional[Frame] = ...,
    est_tf: Optional[Frame] = ...,
    bag_time: bool = ...,
    ref_times: Optional[PathLike] = ...,
    est_times: Optional[PathLike] = ...,
) -> Result: ...
def rpe(
    ref: TrackLike,
    est: TrackLike,
    pose_relation: Any = ...,
    *,
    delta: float = ...,
    delta_unit: Any = ...,
    all_pairs: bool = ...,
    pairs_from_reference: bool = ...,
    delta_tol: Optional[float] = ...,
    rel_delta_tol: float = ...,
    tum_fixed_delta: bool = ...,
    align: Union[AlignModeName, bool] = ...,
    correct_scale: bool = ...,
    align_origin: bool = ...,
    n_to_align: int = ...,
    align_first: Optional[int] = ...,
    align_first_seconds: Optional[float] = ...,
    robust: Optional[str] = ...,
    seed: int = ...,
    sync: SyncName = ...,
    max_diff: float = ...,
    offset: Union[float, str] = ...,
    max_gap: Optional[float] = ...,
    t_start: Optional[float] = ...,
    t_end: Optional[float] = ...,
    project_to_plane: Optional[Plane] = ...,
    format: Optional[Format] = ...,
    ref_topic: Optional[str] = ...,
    est_topic: Optional[str] = ...,
    tf: Optional[Frame] = ...,
    ref_tf: Optional[Frame] = ...,
    est_tf: Optional[Frame] = ...,
    bag_time: bool = ...,
    ref_times: Optional[PathLike] = ...,
    est_times: Optional[PathLike] = ...,
) -> Result: ...
def kitti(
    ref: TrackLike,
    est: TrackLike,
    *,
    align: Literal["none", "se3", "sim3"] = ...,
    lengths: Optional[Sequence[float]] = ...,
    step: int = ...,
    sync: SyncName = ...,
    max_diff: float = ...,
    offset: Union[float, str] = ...,
    format: Optional[Format] = ...,
    ref_topic: Optional[str] = ...,
    est_topic: Optional[str] = ...,
    tf: Optional[Frame] = ...,
    ref_tf: Optional[Frame] = ...,
    est_tf: Optional[Frame] = ...,
    bag_time: bool = ...,
    ref_times: Optional[PathLike] = ...,
    est_times: Optional[PathLike] = ...,
) -> Result: ...
def metrics(
    ref: TrackLike,
    est: TrackLike,
    *,
    u1: float = ...,
    u2: float = ...,
    frames: Optional[Union[PathLike, Sequence[float], npt.ArrayLike]] = ...,
    align: Literal["none", "se3", "sim3"] = ...,
    robust: Optional[str] = ...,
    seed: int = ...,
    sync: SyncName = ...,
    max_diff: float = ...,
    offset: Union[float, str] = ...,
    format: Optional[Format] = ...,
    ref_topic: Optional[str] = ...,
    est_topic: Optional[str] = ...,
    tf: Optional[Frame] = ...,
    ref_tf: Optional[Frame] = ...,
    est_tf: Optional[Frame] = ...,
    bag_time: bool = ...,
    ref_times: Optional[PathLike] = ...,
    est_times: Optional[PathLike] = ...,
) -> Result: ...
def align(
    ref: TrackLike,
    est: TrackLike,
    mode: AlignModeName = ...,
    *,
    align_first: Optional[int] = ...,
    align_first_seconds: Optional[float] = ...,
    robust: Optional[str] = ...,
    seed: int = ...,
    sync: SyncName = ...,
    max_diff: float = ...,
    offset: Union[float, str] = ...,
    max_gap: Optional[float] = ...,
    t_start: Optional[float] = ...,
    t_end: Optional[float] = ...,
    project_to_plane: Optional[Plane] = ...,
    format: Optional[Format] = ...,
    ref_topic: Optional[str] = ...,
    est_topic: Optional[str] = ...,
    tf: Optional[Frame] = ...,
    ref_tf: Optional[Frame] = ...,
    est_tf: Optional[Frame] = ...,
    bag_time: bool = ...,
    ref_times: Optional[PathLike] = ...,
    est_times: Optional[PathLike] = ...,
) -> Alignment: ...
@overload
def sync(
    ref: TrackLike,
    est: TrackLike,
    *,
    method: SyncName = ...,
    max_diff: float = ...,
    offset: Union[float, str] = ...,
    max_gap: Optional[float] = ...,
    return_indices: Literal[False] = ...,
    format: Optional[Format] = ...,
    ref_topic: Optional[str] = ...,
    est_topic: Optional[str] = ...,
    tf: Optional[Frame] = ...,
    ref_tf: Optional[Frame] = ...,
    est_tf: Optional[Frame] = ...,
    bag_time: bool = ...,
    ref_times: Optional[PathLike] = ...,
    est_times: Optional[PathLike] = ...,
) -> Tuple[Trajectory, Trajectory]: ...
@overload
def sync(
    ref: TrackLike,
    est: TrackLike,
    *,
    method: SyncName = ...,
    max_diff: float = ...,
    offset: Union[float, str] = ...,
    max_gap: Optional[float] = ...,
    return_indices: Literal[True],
    format: Optional[Format] = ...,
    ref_topic: Optional[str] = ...,
    est_topic: Optional[str] = ...,
    tf: Optional[Frame] = ...,
    ref_tf: Optional[Frame] = ...,
    est_tf: Optional[Frame] = ...,
    bag_time: bool = ...,
    ref_times: Optional[PathLike] = ...,
    est_times: Optional[PathLike] = ...,
) -> Tuple[Trajectory, Trajectory, npt.NDArray[np.int64], npt.NDArray[np.int64]]: ...
def offset(
    ref: TrackLike,
    est: TrackLike,
    *,
    max: float = ...,
    with_scale: bool = ...,
    format: Optional[Format] = ...,
    ref_topic: Optional[str] = ...,
    est_topic: Optional[str] = ...,
    tf: Optional[Frame] = ...,
    ref_tf: Optional[Frame] = ...,
    est_tf: Optional[Frame] = ...,
    bag_time: bool = ...,
    ref_times: Optional[PathLike] = ...,
    est_times: Optional[PathLike] = ...,
) -> OffsetEstimate: ...

"""LSD-SLAM runner logic: canonical sequence → command line of `lsd_run` (the
headless driver the evalctl/lsd_slam image builds, dockerfiles/lsd_slam/headless/
lsd_run.cc); its trajectory files → poses.txt and keyframes.txt. Kept apart
from `run` so tests exercise it without the algorithm.

    lsd_run <sequence_dir> <calibration.yaml> <work> [--kf_usage=X] [--kf_dist=X] [--min_use_grad=X]

lsd_run reads rgb.txt and calibration.yaml itself (OpenCV undistortion of k1 k2
p1 p2 k3 to a pinhole image of the input size rounded down to multiples of 16),
tracks every frame blocking (reproducible), and after LSD-SLAM's finalize()
writes `work/trajectory.txt` (every frame with a pose, camera-to-world, the
Sim(3) scale of the map dropped: monocular trajectories are aligned with Sim(3))
and `work/keyframes.txt` (the keyframes in the pose graph), both TUM with the
frames' real timestamps; and, per frame fed, the time LSD-SLAM's randomInit / trackFrame
took for it (`work/frame_times.txt`, "stamp seconds", flushed per line; frames unpaced, so
`# paced: no`) → extra/frame_times.txt. Parameters (optional; absent = LSD-SLAM's defaults):
kf_usage, kf_dist, min_use_grad (LSD's KFUsageWeight, KFDistWeight, minUseGrad).
"""

from __future__ import annotations

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from evalctl_runner import (  # noqa: E402
    RunnerError, format_tum, parse_frame_times, parse_tum_trajectory, read_frame_list,
)

DRIVER = os.environ.get("LSD_RUN", "/opt/lsd_slam/bin/lsd_run")
OPTIONS = (("kf_usage", "--kf_usage"), ("kf_dist", "--kf_dist"), ("min_use_grad", "--min_use_grad"))
# lsd_run feeds every frame as soon as the previous one is tracked and mapped.
PACED = False


def prepare(seq: str, calib: str, cal: dict, params: dict, work: str) -> dict:
    """{"argv": [...], "stamps": [...], "trajectory": path, "keyframes": path, "frame_times": path}."""
    os.makedirs(work, exist_ok=True)
    frames = read_frame_list(os.path.join(seq, "rgb.txt"))
    if not frames:
        raise RunnerError(f"{seq}/rgb.txt lists no frames")
    if int(cal["width"]) < 16 or int(cal["height"]) < 16:
        raise RunnerError(f"{cal['width']}x{cal['height']}: LSD-SLAM needs at least 16x16 pixels")
    unknown = sorted(set(params) - {k for k, _ in OPTIONS})
    if unknown:
        raise RunnerError(f"unknown parameter(s) {', '.join(unknown)}: LSD-SLAM takes {', '.join(k for k, _ in OPTIONS)}")
    argv = [DRIVER, seq, calib, work]
    for key, opt in OPTIONS:
        if key in params:
            v = params[key]
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise RunnerError(f"{key} {v!r}: expected a number")
            argv.append(f"{opt}={float(v)!r}")
    return {"argv": argv, "stamps": [t for t, _ in frames],
            "trajectory": os.path.join(work, "trajectory.txt"), "keyframes": os.path.join(work, "keyframes.txt"),
            "frame_times": os.path.join(work, "frame_times.txt")}


def convert(text: str, stamps: list[float]):
    """A TUM file of lsd_run → (poses text, lines skipped)."""
    rows, skipped = parse_tum_trajectory(text, stamps)
    return format_tum(rows), skipped


def frame_times(text: str, stamps: list[float]):
    """lsd_run's frame_times.txt (9-decimal stamps) → (rows (stamp, seconds) in feed order, lines
    skipped)."""
    return parse_frame_times(text, stamps, tol=1e-6)

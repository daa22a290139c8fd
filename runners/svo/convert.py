"""SVO runner logic: canonical sequence → command line of `svo_run` (the headless
driver the evalctl/svo image builds, dockerfiles/svo/headless/svo_run.cpp); its
trajectory → poses.txt. Kept apart from `run` so tests exercise it without SVO.

    svo_run <sequence_dir> <calibration.yaml> <work> [--max_n_kfs=N] [--grid_size=N]

svo_run reads rgb.txt and calibration.yaml itself (vikit's PinholeCamera with
d0..d4 = k1 k2 p1 p2 k3), feeds every frame to FrameHandlerMono::addImage with
its timestamp, and after each frame in which SVO is tracking
(stage == STAGE_DEFAULT_FRAME) appends that frame's camera-to-world pose
(T_f_w_.inverse()) to `work/trajectory.txt`, TUM, the frame's own timestamp.
Frames before initialisation, while relocalising or lost get no pose: SVO 1.0
tracks only part of some sequences (TUM fr1: about a third), a result the report
shows, not an error. SVO's trace files (built with -DSVO_TRACE) go to `work`
too (Config::traceDir). Parameters: max_n_kfs (default 10), grid_size (30).
"""

from __future__ import annotations

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from evalctl_runner import RunnerError, format_tum, parse_tum_trajectory, read_frame_list  # noqa: E402

DRIVER = os.environ.get("SVO_RUN", "/opt/svo/bin/svo_run")
DEFAULTS = {"max_n_kfs": 10, "grid_size": 30}


def prepare(seq: str, calib: str, params: dict, work: str) -> dict:
    """{"argv": [...], "stamps": [...], "trajectory": path}."""
    os.makedirs(work, exist_ok=True)
    frames = read_frame_list(os.path.join(seq, "rgb.txt"))
    if not frames:
        raise RunnerError(f"{seq}/rgb.txt lists no frames")
    unknown = sorted(set(params) - set(DEFAULTS))
    if unknown:
        raise RunnerError(f"unknown parameter(s) {', '.join(unknown)}: SVO takes {', '.join(DEFAULTS)}")
    argv = [DRIVER, seq, calib, work]
    for key, default in DEFAULTS.items():
        v = params.get(key, default)
        if isinstance(v, bool) or not isinstance(v, int) or v < 1:
            raise RunnerError(f"{key} {v!r}: expected a positive integer")
        argv.append(f"--{key}={v}")
    return {"argv": argv, "stamps": [t for t, _ in frames], "trajectory": os.path.join(work, "trajectory.txt")}


def convert(text: str, stamps: list[float]):
    """svo_run's trajectory → (poses text, lines skipped). Its stamps have 9 decimals."""
    rows, skipped = parse_tum_trajectory(text, stamps, tol=1e-6)
    return format_tum(rows), skipped

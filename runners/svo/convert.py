"""SVO runner logic: canonical sequence → camera file, image list and command
line of `svo_run` (the driver the evalctl/svo image builds, see
dockerfiles/svo/svo_run.cpp); SVO's pose trace → poses.txt.

SVO 1.0 (rpg_svo) has no dataset front end outside ROS besides its
`test_pipeline`, which hard-codes one synthetic dataset; `svo_run` is that
benchmark loop with inputs: a camera file `width height fx fy cx cy k1 k2 p1
p2 k3` (vikit's PinholeCamera, OpenCV distortion order) and a list `timestamp
path` in rgb.txt order. After each frame it appends to the trace
`timestamp stage quality n_obs tx ty tz qx qy qz qw`, the pose being
`lastFrame()->T_f_w_.inverse()` (camera-to-world), stage the FrameHandler
stage (0 paused, 1 first frame, 2 second frame, 3 default frame, 4
relocalising) and quality its tracking quality (0 insufficient, 1 bad, 2 good).

Conversion keeps the frames SVO really tracked: stage 3 with quality ≥ 1 (bad
but tracked — SVO's own "default frame" output), and the second frame's
pose (stage 2 → map initialised, quality ≥ 1) ; relocalising frames carry the
last keyframe's pose and are dropped.
"""

from __future__ import annotations

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from evalctl_runner import RunnerError, format_tum, normalise_quat, read_frame_list, snap_to_frames  # noqa: E402

DRIVER = os.environ.get("SVO_RUN", "/opt/svo/bin/svo_run")
TRACKED_STAGES = (2, 3)


def camera_file(cal: dict) -> str:
    v = [int(cal["width"]), int(cal["height"])] + [float(cal[k]) for k in ("fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3")]
    return " ".join(repr(x) for x in v) + "\n"


def prepare(seq: str, cal: dict, params: dict, work: str) -> dict:
    os.makedirs(work, exist_ok=True)
    frames = read_frame_list(os.path.join(seq, "rgb.txt"))
    if not frames:
        raise RunnerError(f"{seq}/rgb.txt lists no frames")
    cam = os.path.join(work, "camera.txt")
    with open(cam, "w", encoding="utf-8") as f:
        f.write(camera_file(cal))
    lst = os.path.join(work, "images.txt")
    with open(lst, "w", encoding="utf-8") as f:
        f.writelines(f"{t:.9f} {os.path.join(seq, p)}\n" for t, p in frames)
    trace = os.path.join(work, "trace_poses.txt")
    argv = [DRIVER, cam, lst, trace,
            f"--max_n_kfs={int(params.get('max_n_kfs', 10))}",
            f"--grid_size={int(params.get('grid_size', 30))}"]
    return {"argv": argv, "trace": trace, "stamps": [t for t, _ in frames]}


def convert(trace_text: str, stamps: list[float]):
    rows, skipped, seen = [], 0, set()
    for line in trace_text.splitlines():
        f = line.split()
        if not f or f[0].startswith("#"):
            continue
        try:
            if len(f) != 11:
                raise ValueError
            t = float(f[0])
            stage, quality = int(f[1]), int(f[2])
            v = [float(x) for x in f[4:]]
            if any(x != x or abs(x) == float("inf") for x in v):
                raise ValueError
            q = normalise_quat(*v[3:7])
        except ValueError:
            skipped += 1
            continue
        if stage not in TRACKED_STAGES or quality < 1:
            continue
        ts = snap_to_frames(t, stamps, tol=1e-6)
        if ts is None or ts in seen:
            skipped += 1
            continue
        seen.add(ts)
        rows.append((ts, (v[0], v[1], v[2]), q))
    rows.sort(key=lambda r: r[0])
    return format_tum(rows), skipped

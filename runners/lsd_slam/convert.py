"""LSD-SLAM runner logic: canonical sequence → calibration file, image list and
command line of `dataset_slam`; the pose trace → poses.txt.

Calibration: LSD-SLAM's "OpenCV" camera file (lsd_slam_core Undistorter): line
1 `fx fy cx cy k1 k2 p1 p2` in pixels, line 2 the input size, line 3 `none`
(no distortion: keep K) or `crop` (undistort, crop to valid pixels), line 4
the output size (= input). LSD's OpenCV model has no k3: a non-zero k3 is
dropped with a warning in the runner's log.

Input: `dataset_slam` reads `_files:=` as a folder (sorted by name) or, when
it is a file, as a list of image paths. The runner writes that list in
rgb.txt order, so the i-th file is the i-th frame. `_hz:=` paces frames
(default the sequence's fps, as the thesis ran it; `pacing: fast` → 0).

Output: LSD-SLAM writes no trajectory. The image's build patches
`main_on_images.cpp` (dockerfiles/lsd_slam/patch_main.py) to append, after each
frame, `i tx ty tz qx qy qz qw` of `SlamSystem::getCurrentPoseEstimate()`
(camera-to-world, scale of the map) to the file named by `_trace:=`. Here the
index becomes the frame's timestamp; a line per index, the last one wins (LSD
may re-report a frame after a relocalisation).
"""

from __future__ import annotations

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from evalctl_runner import RunnerError, format_tum, normalise_quat, read_frame_list  # noqa: E402

ROS_SETUP = os.environ.get("LSD_SLAM_WS", "/opt/lsd_ws")


def calibration_cfg(cal: dict) -> tuple[str, list[str]]:
    warnings = []
    if abs(float(cal.get("k3", 0) or 0)) > 0:
        warnings.append(f"k3 = {cal['k3']} dropped: LSD-SLAM's OpenCV model has k1 k2 p1 p2 only")
    dist = [float(cal[k]) for k in ("k1", "k2", "p1", "p2")]
    mode = "none" if all(d == 0 for d in dist) else "crop"
    w, h = int(cal["width"]), int(cal["height"])
    vals = [float(cal[k]) for k in ("fx", "fy", "cx", "cy")] + dist
    text = " ".join(repr(v) for v in vals) + f"\n{w} {h}\n{mode}\n{w} {h}\n"
    return text, warnings


def prepare(seq: str, cal: dict, params: dict, work: str) -> dict:
    os.makedirs(work, exist_ok=True)
    frames = read_frame_list(os.path.join(seq, "rgb.txt"))
    if not frames:
        raise RunnerError(f"{seq}/rgb.txt lists no frames")
    cfg, warnings = calibration_cfg(cal)
    calib = os.path.join(work, "camera.cfg")
    with open(calib, "w", encoding="utf-8") as f:
        f.write(cfg)
    images = os.path.join(work, "images.txt")
    with open(images, "w", encoding="utf-8") as f:
        f.writelines(os.path.join(seq, p) + "\n" for _, p in frames)
    pacing = params.get("pacing", "realtime")
    if pacing not in ("realtime", "fast"):
        raise RunnerError(f"pacing {pacing!r}: expected realtime or fast")
    hz = 0.0 if pacing == "fast" else float(cal["fps"])
    trace = os.path.join(work, "pose_trace.txt")
    argv = [
        "rosrun", "lsd_slam_core", "dataset_slam",
        f"_files:={images}", f"_hz:={hz!r}", f"_calib:={calib}", f"_trace:={trace}",
        f"_KFUsageWeight:={float(params.get('kf_usage', 5.0))!r}",
        f"_KFDistWeight:={float(params.get('kf_dist', 5.0))!r}",
        f"_minUseGrad:={float(params.get('min_use_grad', 5.0))!r}",
    ]
    return {"argv": argv, "trace": trace, "stamps": [t for t, _ in frames], "warnings": warnings}


def convert(trace_text: str, stamps: list[float]):
    """(poses text, skipped lines)."""
    by_index, skipped = {}, 0
    for line in trace_text.splitlines():
        f = line.split()
        if not f or f[0].startswith("#"):
            continue
        try:
            if len(f) != 8:
                raise ValueError
            i = int(f[0])
            v = [float(x) for x in f[1:]]
            if any(x != x or abs(x) == float("inf") for x in v):
                raise ValueError
            q = normalise_quat(*v[3:7])
            if not 0 <= i < len(stamps):
                raise ValueError
        except ValueError:
            skipped += 1
            continue
        by_index[i] = (stamps[i], (v[0], v[1], v[2]), q)
    rows = [by_index[i] for i in sorted(by_index)]
    return format_tum(rows), skipped

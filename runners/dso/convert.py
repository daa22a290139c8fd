"""DSO runner logic: canonical sequence and calibration → DSO's camera.txt and the command line
of `dso_run` (the headless driver the evalctl/dso image builds, dockerfiles/dso/headless/
dso_run.cpp); its files → poses.txt, keyframes.txt and, when DSO did not initialise or got lost,
extra/tracking.json. Kept apart from `run` so tests exercise it without DSO.

    dso_run <sequence_dir> <work>/camera.txt <work> [--k3=X] [--mode=1|2] [--immature_density=X]
            [--point_density=X] [--min_frames=N] [--max_frames=N] [--min_opt_iterations=N]
            [--max_opt_iterations=N]

Calibration: camera.txt in DSO's own format (Undistort::getUndistorterForFile), so DSO undistorts
the frames itself, as dso_dataset does: "RadTan fx fy cx cy k1 k2 p1 p2" (DSO's name for OpenCV's
radial-tangential model), the input size, "crop" (DSO picks the pinhole K of the largest image
with only valid pixels), the output size (the input's rounded down to multiples of 16, so DSO's
pyramid has its levels: 640x480 and 752x480 stay). DSO's RadTan has no k3; a non-zero k3 (TUM fr1,
fr2: 1.16, 0.92 — 20 px at the left edge of fr1, ~100 px in its corners) goes to dso_run as --k3,
which reads the same file with DSO's RadTan plus the k3·r⁶ term (without k3, DSO's crop of fr1
picks a far narrower pinhole, its initialiser resets and fewer frames get a pose: figures in
docs/benchmarks.md, "Docker images"). Without distortion: "Pinhole fx
fy cx cy 0" and "none" (no resampling) when the size is kept. DSO would take cx, cy < 1 for its
relative format: refused.

Photometric calibration: none (TUM RGB-D and EuRoC publish no response curve or vignette), so
DSO's mode 1 (dso_dataset `mode=1`: no photometric calibration, affine brightness optimised
without prior; auto-exposure cameras). `mode: 2` is DSO's "perfect images" mode (synthetic data).

Pacing: unpaced and blocking (DSO's linearizeOperation, dso_dataset's default): every frame is
tracked and mapped before the next one, so a run does not depend on the machine's speed.

Settings: DSO's defaults (settings.cpp; dso_dataset's preset 0 sets the same) unless a parameter
says otherwise: immature_density (setting_desiredImmatureDensity, 1500), point_density
(setting_desiredPointDensity, 2000), min_frames / max_frames (setting_minFrames / maxFrames, 5 /
7), min_opt_iterations / max_opt_iterations (1 / 6), mode (1).

Outputs of dso_run in work/: trajectory.txt (every tracked frame's camera-to-world pose as DSO
published it after tracking the frame, TUM, the frame's own timestamp) → poses.txt; result.txt
(DSO's printResult: the keyframes' final optimised poses) → keyframes.txt; status.txt ("key
value": frames, fed, initialised, lost, first_lost_frame, resets, tracked) → tracking.json (the
reason when DSO never initialised or lost tracking); frame_times.txt ("stamp seconds" per frame
fed: the time DSO's addActiveFrame took for it, flushed per line; unpaced: `# paced: no`) →
extra/frame_times.txt.
"""

from __future__ import annotations

import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from evalctl_runner import (  # noqa: E402
    RunnerError, format_tum, parse_frame_times, parse_tum_trajectory, read_frame_list,
)

DRIVER = os.environ.get("DSO_RUN", "/opt/dso/bin/dso_run")
# parameter → (dso_run option, kind); absent = DSO's default (mode: 1, no photometric calibration).
OPTIONS = {
    "mode": ("--mode", "mode"),
    "immature_density": ("--immature_density", "positive"),
    "point_density": ("--point_density", "positive"),
    "min_frames": ("--min_frames", "frames"),
    "max_frames": ("--max_frames", "frames"),
    "min_opt_iterations": ("--min_opt_iterations", "count0"),
    "max_opt_iterations": ("--max_opt_iterations", "count1"),
}
# Frame stamps in dso_run's trajectory have 9 decimals; DSO's printResult writes 15 digits.
STAMP_TOL = 1e-4
# dso_run feeds every frame as soon as the previous one is tracked and mapped (linearizeOperation).
PACED = False


def _num(x: float) -> str:
    """A number as DSO's sscanf("%lf") reads it back exactly (repr of the float)."""
    return repr(float(x))


def camera_file(cal: dict) -> tuple[str, float]:
    """calibration.yaml (canonical, pinhole k1 k2 p1 p2 k3) → (camera.txt text, k3 for dso_run)."""
    if cal.get("distortion_model", "radtan") != "radtan":
        raise RunnerError(f"distortion_model {cal.get('distortion_model')!r}: this runner writes DSO's RadTan "
                          "(OpenCV k1 k2 p1 p2 k3) only")
    w, h = cal["width"], cal["height"]
    for key in ("width", "height"):
        if isinstance(cal[key], bool) or not isinstance(cal[key], int) or cal[key] < 1:
            raise RunnerError(f"{key} {cal[key]!r}: expected a positive integer")
    vals = {k: float(cal[k]) for k in ("fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3")}
    if not all(math.isfinite(v) for v in vals.values()):
        raise RunnerError("calibration: a non-finite value")
    if vals["fx"] <= 0 or vals["fy"] <= 0:
        raise RunnerError(f"fx {vals['fx']}, fy {vals['fy']}: expected positive focal lengths")
    if vals["cx"] < 1 and vals["cy"] < 1:
        raise RunnerError(f"cx {vals['cx']}, cy {vals['cy']}: DSO would read them as its relative format")
    ow, oh = w // 16 * 16, h // 16 * 16
    if ow < 64 or oh < 64:
        raise RunnerError(f"{w}x{h}: DSO needs at least 64x64 pixels (its image pyramid)")
    k = " ".join(_num(vals[x]) for x in ("fx", "fy", "cx", "cy"))
    dist = [vals[x] for x in ("k1", "k2", "p1", "p2")]
    if all(d == 0 for d in dist) and vals["k3"] == 0:
        out = "none" if (ow, oh) == (w, h) else "crop"
        return f"Pinhole {k} 0\n{w} {h}\n{out}\n{ow} {oh}\n", 0.0
    return f"RadTan {k} {' '.join(_num(d) for d in dist)}\n{w} {h}\ncrop\n{ow} {oh}\n", vals["k3"]


def _option(key: str, kind: str, v) -> str:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise RunnerError(f"{key} {v!r}: expected a number")
    if kind == "mode":
        if v not in (1, 2):
            raise RunnerError(f"mode {v!r}: DSO without photometric calibration takes mode 1 or 2")
        return str(int(v))
    if kind == "positive":
        if v <= 0:
            raise RunnerError(f"{key} {v!r}: expected a positive number")
        return _num(v)
    if not isinstance(v, int) and v != int(v):
        raise RunnerError(f"{key} {v!r}: expected an integer")
    low = {"frames": 2, "count0": 0, "count1": 1}[kind]
    if v < low:
        raise RunnerError(f"{key} {v!r}: expected an integer of at least {low}")
    return str(int(v))


def prepare(seq: str, calib: str, cal: dict, params: dict, work: str) -> dict:
    """Writes work/camera.txt; returns {"argv", "stamps", "camera", "trajectory", "keyframes",
    "status", "frame_times"}."""
    frames = read_frame_list(os.path.join(seq, "rgb.txt"))
    if not frames:
        raise RunnerError(f"{seq}/rgb.txt lists no frames")
    unknown = sorted(set(params) - set(OPTIONS))
    if unknown:
        raise RunnerError(f"unknown parameter(s) {', '.join(unknown)}: DSO takes {', '.join(OPTIONS)}")
    text, k3 = camera_file(cal)
    opts = []
    if k3 != 0:
        opts.append(f"--k3={_num(k3)}")
    for key, (opt, kind) in OPTIONS.items():
        if key in params:
            opts.append(f"{opt}={_option(key, kind, params[key])}")
    lo, hi = params.get("min_frames", 5), params.get("max_frames", 7)
    if lo > hi:
        raise RunnerError(f"min_frames {lo} exceeds max_frames {hi}")
    os.makedirs(work, exist_ok=True)
    camera = os.path.join(work, "camera.txt")
    with open(camera, "w", encoding="utf-8") as f:
        f.write(text)
    return {"argv": [DRIVER, seq, camera, work] + opts, "stamps": [t for t, _ in frames], "camera": camera,
            "trajectory": os.path.join(work, "trajectory.txt"), "keyframes": os.path.join(work, "result.txt"),
            "status": os.path.join(work, "status.txt"), "frame_times": os.path.join(work, "frame_times.txt")}


def convert(text: str, stamps: list[float]):
    """A TUM file of dso_run (trajectory.txt or result.txt) → (poses text, lines skipped)."""
    rows, skipped = parse_tum_trajectory(text, stamps, tol=STAMP_TOL)
    return format_tum(rows), skipped


def frame_times(text: str, stamps: list[float]):
    """dso_run's frame_times.txt → (rows (stamp, seconds) in feed order, lines skipped)."""
    return parse_frame_times(text, stamps, tol=STAMP_TOL)


def read_status(text: str) -> dict:
    """status.txt → {key: int}; malformed lines are ignored."""
    out = {}
    for line in text.splitlines():
        f = line.split()
        if len(f) == 2:
            try:
                out[f[0]] = int(f[1])
            except ValueError:
                pass
    return out


def tracking_report(status: dict, stamps: list[float], poses: str):
    """What goes into extra/tracking.json (a run that initialised and never got lost: the counts
    without a reason), or None when dso_run wrote no status (it was killed: there is nothing it
    said). `poses`: the poses.txt text (tracked frames are counted from it)."""
    if "initialised" not in status or "lost" not in status:
        return None
    have = {float(l.split()[0]) for l in poses.splitlines() if l.strip()}
    idx = [i for i, t in enumerate(stamps) if t in have]
    rep = {"frames": len(stamps), "tracked_frames": len(idx), "initialised": bool(status["initialised"])}
    if idx:
        rep["first_tracked_frame"] = idx[0]
    if status["lost"]:
        rep["initialised"] = True
        rep["reason"] = "tracking lost"
        rep["stage"] = "isLost"
        k = status.get("first_lost_frame", -1)
        if 0 <= k < len(stamps):
            rep["first_lost_frame"] = k
            rep["first_lost_stamp"] = stamps[k]
        return rep
    if not status["initialised"]:
        rep["reason"] = "not initialised"
        rep["stage"] = "CoarseInitializer"
    return rep

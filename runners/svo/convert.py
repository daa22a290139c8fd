"""SVO runner logic: canonical sequence → command line of `svo_run` (the headless
driver the evalctl/svo image builds, dockerfiles/svo/headless/svo_run.cpp); its
trajectory → poses.txt; its per-frame stages → where and why tracking ended
(extra/tracking.json). Kept apart from `run` so tests exercise it without SVO.

    svo_run <sequence_dir> <calibration.yaml> <work> [--max_n_kfs=N] [--grid_size=N]

svo_run reads rgb.txt and calibration.yaml itself (vikit's PinholeCamera with
d0..d4 = k1 k2 p1 p2 k3), feeds every frame to FrameHandlerMono::addImage with
its timestamp, and after each frame in which SVO is tracking
(stage == STAGE_DEFAULT_FRAME) appends that frame's camera-to-world pose
(T_f_w_.inverse()) to `work/trajectory.txt`, TUM, the frame's own timestamp.
Frames before initialisation, while relocalising or lost get no pose: SVO 1.0
tracks only part of some sequences (TUM fr1), a result the report shows, not an
error. Per frame it also writes `work/stages.txt` ("index stamp stage quality
n_matches n_inliers n_obs_prev n_keyframes", header lines "# key value" with
SVO's thresholds), read by `tracking()`. SVO's trace files (built with -DSVO_TRACE) go
to `work` too (Config::traceDir).

Frame times: SVO's own, from its trace `work/svo.csv` (vikit's PerformanceMonitor: a header of
column names, then one row per frame SVO processed, written at the end of that frame): the
`tot_time` timer (seconds, from the start of addImage's processing to its end; image reading
excluded) and the `timestamp` log (the frame's stamp, 15 decimals) → extra/frame_times.txt. A
frame SVO skipped while paused (after a failed initialisation, before it restarts) has no row:
SVO did not process it. svo_run feeds frames as fast as SVO takes them: `# paced: no`.

Parameters: max_n_kfs, grid_size — only when given are they passed; otherwise
SVO keeps the defaults it was compiled with (svo/src/config.cpp, non-ROS: grid_size
25, max_n_kfs 0 = keyframes are never removed; SVO applies a limit only above 2).
svo_ros's vo_fast.yaml values (grid_size 30, max_n_kfs 10), which the runner used to pass,
tracked less of TUM fr1_xyz: on its first 150 frames grid_size 30 alone tracked 105 frames
against 125 with 25 (both lose features near frame 58; with 30 SVO relocalised at frame 94,
with 25 at 69); max_n_kfs 10 never bit there (5 keyframes), but once a limit does, the
keyframes it removes are what relocalisation aligns to (a limit of 3 tracked 119).
"""

from __future__ import annotations

import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from evalctl_runner import (  # noqa: E402
    RunnerError, format_tum, parse_tum_trajectory, read_frame_list, snap_to_frames, tracking_from_poses,
)

DRIVER = os.environ.get("SVO_RUN", "/opt/svo/bin/svo_run")
# parameter → smallest value svo_run takes (max_n_kfs 0: no limit)
PARAMS = {"max_n_kfs": 0, "grid_size": 1}
# SVO's thresholds (svo/src/config.cpp, frame_handler_mono.cpp) when stages.txt does not give them
THRESHOLDS = {"max_fts": 120, "quality_min_fts": 50, "quality_max_drop_fts": 40, "min_pose_inliers": 20}
STAGES = ("STAGE_PAUSED", "STAGE_FIRST_FRAME", "STAGE_SECOND_FRAME", "STAGE_DEFAULT_FRAME", "STAGE_RELOCALIZING")
QUALITIES = ("TRACKING_INSUFFICIENT", "TRACKING_BAD", "TRACKING_GOOD")
MAX_TEXT = 200
# svo_run feeds every frame as soon as SVO returns from the previous one.
PACED = False


def prepare(seq: str, calib: str, params: dict, work: str) -> dict:
    """{"argv": [...], "stamps": [...], "trajectory": path, "stages": path, "trace": path (SVO's
    svo.csv)}."""
    os.makedirs(work, exist_ok=True)
    frames = read_frame_list(os.path.join(seq, "rgb.txt"))
    if not frames:
        raise RunnerError(f"{seq}/rgb.txt lists no frames")
    unknown = sorted(set(params) - set(PARAMS))
    if unknown:
        raise RunnerError(f"unknown parameter(s) {', '.join(unknown)}: SVO takes {', '.join(PARAMS)}")
    argv = [DRIVER, seq, calib, work]
    for key, least in PARAMS.items():
        if key not in params:
            continue
        v = params[key]
        if isinstance(v, bool) or not isinstance(v, int) or v < least:
            raise RunnerError(f"{key} {v!r}: expected an integer of at least {least}")
        argv.append(f"--{key}={v}")
    return {
        "argv": argv,
        "stamps": [t for t, _ in frames],
        "trajectory": os.path.join(work, "trajectory.txt"),
        "stages": os.path.join(work, "stages.txt"),
        "trace": os.path.join(work, "svo.csv"),
    }


def convert(text: str, stamps: list[float]):
    """svo_run's trajectory → (poses text, lines skipped). Its stamps have 9 decimals."""
    rows, skipped = parse_tum_trajectory(text, stamps, tol=1e-6)
    return format_tum(rows), skipped


def trace_frame_times(text: str, stamps: list[float]):
    """SVO's svo.csv → (rows (frame stamp, tot_time seconds) in the order SVO processed them,
    rows skipped). The first line names the columns (vikit writes them sorted by name; found by
    name here). Skipped: a row with another number of fields, a field that is not a number, a
    non-finite or negative time, a stamp of no frame (within 1e-6 s) or of a frame seen before,
    and a last row without its newline (SVO stopped while writing it)."""
    lines = text.split("\n")
    if len(lines) < 2:
        return [], 0
    names = [c.strip() for c in lines[0].split(",")]
    if "tot_time" not in names or "timestamp" not in names:
        return [], 0
    it, ts = names.index("tot_time"), names.index("timestamp")
    body, partial = lines[1:-1], lines[-1]
    rows, seen = [], set()
    skipped = 1 if partial.strip() else 0
    for line in body:
        if not line.strip():
            continue
        f = line.split(",")
        try:
            if len(f) != len(names):
                raise ValueError
            sec, t = float(f[it]), float(f[ts])
            if not (math.isfinite(sec) and math.isfinite(t)) or sec < 0:
                raise ValueError
        except ValueError:
            skipped += 1
            continue
        frame = snap_to_frames(t, stamps, 1e-6)
        if frame is None or frame in seen:
            skipped += 1
            continue
        seen.add(frame)
        rows.append((frame, sec))
    return rows, skipped


def parse_stages(text: str, stamps: list[float]):
    """svo_run's stages.txt → ({frame index: record}, {threshold: value}). A record: stage,
    quality, n_matches (None: the reprojection did not run), n_inliers, n_obs_prev,
    n_keyframes (None in a 7-column line). Lines
    that do not parse, name an unknown stage or a frame index or stamp that does not match
    rgb.txt are skipped (a run stopped by a signal may end in half a line)."""
    records, consts = {}, dict(THRESHOLDS)
    for line in text.splitlines():
        f = line.split()
        if not f:
            continue
        if f[0] == "#":
            if len(f) == 3 and f[1] in consts:
                try:
                    consts[f[1]] = int(f[2])
                except ValueError:
                    pass
            continue
        try:
            if len(f) not in (7, 8) or f[2] not in STAGES or f[3] not in QUALITIES:
                raise ValueError
            i, t = int(f[0]), float(f[1])
            n_matches, n_inliers, n_prev = int(f[4]), int(f[5]), int(f[6])
            n_kfs = int(f[7]) if len(f) == 8 else None
        except ValueError:
            continue
        if not 0 <= i < len(stamps) or snap_to_frames(t, [stamps[i]], 1e-6) is None or i in records:
            continue
        records[i] = {
            "stage": f[2], "quality": f[3], "n_matches": n_matches if n_matches >= 0 else None,
            "n_inliers": n_inliers, "n_obs_prev": n_prev, "n_keyframes": n_kfs,
        }
    return records, consts


def loss_reason(rec: dict, consts: dict) -> str:
    """Why SVO failed the frame `rec` it was tracking in, in the order processFrame tests."""
    m, n, prev = rec["n_matches"], rec["n_inliers"], rec["n_obs_prev"]
    need, least = consts["quality_min_fts"], consts["min_pose_inliers"]
    if m is not None and m < need:
        return f"not enough matched features: {m} map points matched, SVO needs {need}"
    if m is not None and 0 <= n < least:
        return f"pose optimisation kept {n} of {m} matched features, SVO needs {least}"
    if m is not None and 0 <= n < need:
        return f"tracking less than {need} features: {n} of {m} kept by pose optimisation"
    base = min(prev, consts["max_fts"])  # setTrackingQuality's reference count
    drop = base - n
    if m is not None and n >= 0 and drop > consts["quality_max_drop_fts"]:
        return f"lost {drop} features: {n} of {base} kept by pose optimisation, at most {consts['quality_max_drop_fts']} may go"
    return "tracking lost"


def clip(text: str) -> str:
    """A tracking.json text: no control characters, at most 200 characters."""
    s = "".join(c if c.isprintable() else " " for c in text)
    return s if len(s) <= MAX_TEXT else s[: MAX_TEXT - 1] + "…"


def tracking(poses: str, stages_text: str | None, stamps: list[float]) -> dict:
    """extra/tracking.json: tracking_from_poses, with SVO's stage at the first lost frame (or,
    never initialised, at the last frame fed) and SVO's reason from that frame's numbers."""
    rep = tracking_from_poses(poses, stamps)
    records, consts = parse_stages(stages_text or "", stamps)
    if not records:
        return rep
    if rep["initialised"] and "first_lost_frame" in rep:
        lost = rep["first_lost_frame"]
        rec = records.get(lost)
        if rec is None:
            return rep
        reason = loss_reason(rec, consts) if rec["stage"] == "STAGE_RELOCALIZING" else "tracking lost"
        notes = [rec["quality"]]
        back = next((i for i in sorted(records) if i > lost and records[i]["stage"] == "STAGE_DEFAULT_FRAME"), None)
        if back is not None:
            notes.append(f"relocalised at frame {back}")
            # lost again later and never back: where tracking ended for good
            tracked = [i for i in sorted(records) if records[i]["stage"] == "STAGE_DEFAULT_FRAME"]
            end = tracked[-1] + 1
            if end < len(stamps) and end in records and end > back:
                why = loss_reason(records[end], consts) if records[end]["stage"] == "STAGE_RELOCALIZING" else "lost"
                notes.append(f"ended at frame {end}: {why.split(':')[0].split(',')[0]}")
        else:
            last = max(records)
            notes.append(f"never relocalised: {records[last]['stage']} at the last frame, {last}")
        # evalctl's summary line appends " at frame N [STAGE]": the notes stay in parentheses
        reason += f" ({'; '.join(notes)})"
        rep["reason"] = clip(reason)
        rep["stage"] = rec["stage"]
    elif not rep["initialised"]:
        last = max(records)
        stage = records[last]["stage"]
        why = {
            "STAGE_FIRST_FRAME": "no first frame with 100 features",
            "STAGE_SECOND_FRAME": "no second frame with the 50 px median disparity initialisation needs",
            "STAGE_PAUSED": "initialisation failed and SVO paused (too few features tracked or homography inliers)",
        }.get(stage)
        rep["reason"] = clip("not initialised" + (f": {why}" if why else ""))
        rep["stage"] = stage
    return rep

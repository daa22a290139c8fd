"""Helpers shared by the C++-algorithm runners (orb_slam2, lsd_slam, svo).

Standard library only: the images install no PyYAML for these runners, so the
canonical calibration.yaml (flat `key: value`, schema 1, see
orchestrator/src/adapt/mod.rs) and params.yaml (flat) are read by
`read_flat_yaml`. TUM trajectories are "t tx ty tz qx qy qz qw",
camera-to-world (docs/design.md). Outputs are written atomically (temporary name in
the same folder, then rename), so a runner stopped by the ladder never leaves
half a poses.txt.
"""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import tempfile

CALIBRATION_KEYS = ("width", "height", "fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3", "fps")


class RunnerError(Exception):
    """Bad input: the runner exits 2 with this message."""


def _scalar(text: str):
    t = text.strip()
    if t in ("", "null", "~", "Null", "NULL"):
        return None
    if t in ("true", "True"):
        return True
    if t in ("false", "False"):
        return False
    if len(t) >= 2 and t[0] == t[-1] and t[0] in "'\"":
        return t[1:-1]
    try:
        return int(t)
    except ValueError:
        pass
    try:
        return float(t)
    except ValueError:
        return t


def read_flat_yaml(path: str) -> dict:
    """A flat YAML mapping of scalars (what evalctl writes). Nested values are refused."""
    out = {}
    try:
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
    except OSError as e:
        raise RunnerError(f"cannot read {path}: {e}")
    for n, line in enumerate(lines, 1):
        s = line.split(" #", 1)[0].rstrip() if not line.lstrip().startswith("#") else ""
        if not s.strip() or s.strip() in ("---", "{}"):
            continue
        if s[0] in " \t-":
            raise RunnerError(f"{path}:{n}: only flat `key: value` lines are supported")
        if ":" not in s:
            raise RunnerError(f"{path}:{n}: expected `key: value`, got {line!r}")
        k, v = s.split(":", 1)
        out[k.strip()] = _scalar(v)
    return out


def read_calibration(path: str) -> dict:
    cal = read_flat_yaml(path)
    missing = [k for k in CALIBRATION_KEYS if not isinstance(cal.get(k), (int, float))]
    if missing:
        raise RunnerError(f"{path}: missing or non-numeric {', '.join(missing)} (canonical calibration.yaml schema 1)")
    if cal.get("camera_model", "pinhole") != "pinhole":
        raise RunnerError(f"{path}: camera_model {cal.get('camera_model')!r} is not supported (pinhole only)")
    return cal


def read_params(path: str | None) -> dict:
    return read_flat_yaml(path) if path else {}


def read_frame_list(path: str) -> list[tuple[float, str]]:
    """rgb.txt / depth.txt: "timestamp relative_path" per line, sorted."""
    frames = []
    try:
        with open(path, encoding="utf-8") as f:
            for n, line in enumerate(f, 1):
                s = line.strip()
                if not s or s.startswith("#"):
                    continue
                parts = s.split()
                if len(parts) < 2:
                    raise RunnerError(f"{path}:{n}: expected 'timestamp path'")
                try:
                    t = float(parts[0])
                except ValueError:
                    raise RunnerError(f"{path}:{n}: bad timestamp {parts[0]!r}")
                frames.append((t, parts[1]))
    except OSError as e:
        raise RunnerError(f"cannot read {path}: {e}")
    frames.sort(key=lambda x: x[0])
    return frames


def associate(rgb, depth, max_dt=0.02):
    """Pair each rgb frame with the nearest unused depth frame within max_dt
    (TUM's associate.py: greedy on the smallest time differences)."""
    cands = []
    for i, (tr, _) in enumerate(rgb):
        for j, (td, _) in enumerate(depth):
            d = abs(tr - td)
            if d < max_dt:
                cands.append((d, i, j))
    cands.sort()
    used_r, used_d, pairs = set(), set(), []
    for _, i, j in cands:
        if i in used_r or j in used_d:
            continue
        used_r.add(i)
        used_d.add(j)
        pairs.append((rgb[i], depth[j]))
    pairs.sort(key=lambda p: p[0][0])
    return pairs


def quat_from_matrix(r):
    """Unit quaternion (x, y, z, w) of a 3×3 rotation (Shepperd's method), w ≥ 0."""
    tr = r[0][0] + r[1][1] + r[2][2]
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        w, x, y, z = 0.25 * s, (r[2][1] - r[1][2]) / s, (r[0][2] - r[2][0]) / s, (r[1][0] - r[0][1]) / s
    elif r[0][0] > r[1][1] and r[0][0] > r[2][2]:
        s = math.sqrt(1.0 + r[0][0] - r[1][1] - r[2][2]) * 2
        w, x, y, z = (r[2][1] - r[1][2]) / s, 0.25 * s, (r[0][1] + r[1][0]) / s, (r[0][2] + r[2][0]) / s
    elif r[1][1] > r[2][2]:
        s = math.sqrt(1.0 + r[1][1] - r[0][0] - r[2][2]) * 2
        w, x, y, z = (r[0][2] - r[2][0]) / s, (r[0][1] + r[1][0]) / s, 0.25 * s, (r[1][2] + r[2][1]) / s
    else:
        s = math.sqrt(1.0 + r[2][2] - r[0][0] - r[1][1]) * 2
        w, x, y, z = (r[1][0] - r[0][1]) / s, (r[0][2] + r[2][0]) / s, (r[1][2] + r[2][1]) / s, 0.25 * s
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    if w < 0:
        x, y, z, w = -x, -y, -z, -w
    return x, y, z, w


def normalise_quat(x, y, z, w):
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if not (n > 1e-9) or not math.isfinite(n):
        raise ValueError("zero or non-finite quaternion")
    x, y, z, w = x / n, y / n, z / n, w / n
    if w < 0:
        x, y, z, w = -x, -y, -z, -w
    return x, y, z, w


def snap_to_frames(t: float, stamps: list[float], tol: float = 1e-3):
    """The frame timestamp nearest to t (within tol), or None. ORB-SLAM writes
    timestamps with 6 decimals; the runner API wants the frame's own stamp."""
    import bisect

    i = bisect.bisect_left(stamps, t)
    best = None
    for j in (i - 1, i):
        if 0 <= j < len(stamps):
            d = abs(stamps[j] - t)
            if d <= tol and (best is None or d < abs(stamps[best] - t)):
                best = j
    return None if best is None else stamps[best]


def parse_tum_trajectory(text: str, stamps: list[float], tol: float = 1e-3):
    """Rows (t, (x,y,z), (qx,qy,qz,qw)) of a TUM trajectory an algorithm wrote ("t tx ty tz qx
    qy qz qw", camera-to-world), each snapped to the frame stamp it belongs to (within tol),
    sorted, one per stamp (the first wins); and the number of lines skipped (malformed, not
    finite, zero quaternion, no such frame, duplicate). Blank and '#' lines are ignored."""
    rows, skipped, seen = [], 0, set()
    for line in text.splitlines():
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        f = s.split()
        try:
            if len(f) != 8:
                raise ValueError
            v = [float(x) for x in f]
            if not all(math.isfinite(x) for x in v):
                raise ValueError
            q = normalise_quat(*v[4:8])
        except ValueError:
            skipped += 1
            continue
        t = snap_to_frames(v[0], stamps, tol)
        if t is None or t in seen:
            skipped += 1
            continue
        seen.add(t)
        rows.append((t, (v[1], v[2], v[3]), q))
    rows.sort(key=lambda r: r[0])
    return rows, skipped


def format_tum(rows) -> str:
    """TUM lines; stamps with 9 decimals (EuRoC's nanoseconds survive as far as a double holds them)."""
    return "".join(
        f"{t:.9f} {x:.9f} {y:.9f} {z:.9f} {qx:.9f} {qy:.9f} {qz:.9f} {qw:.9f}\n"
        for t, (x, y, z), (qx, qy, qz, qw) in rows
    )


def write_atomic(path: str, text: str):
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".runner-tmp-", dir=d)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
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


def tracking_report(stamps, tracked, reason=None, stage=None) -> dict:
    """How far an algorithm tracked, for <output_dir>/extra/tracking.json (evalctl copies it
    into run.json `tracking`; docs/runner-api.md). `stamps`: every frame's stamp in order;
    `tracked`: the stamps that got a pose. `reason` and `stage` (the algorithm's own state
    name) override what the stamps say: "not initialised" when no frame has a pose, "tracking
    lost" when a frame after the first tracked one has none, else no reason."""
    have = set(tracked)
    idx = [i for i, t in enumerate(stamps) if t in have]
    rep = {"frames": len(stamps), "tracked_frames": len(idx), "initialised": bool(idx)}
    if idx:
        rep["first_tracked_frame"] = idx[0]
        lost = next((i for i in range(idx[0] + 1, len(stamps)) if stamps[i] not in have), None)
        if lost is not None:
            rep["first_lost_frame"] = lost
            rep["first_lost_stamp"] = stamps[lost]
            rep["reason"] = "tracking lost"
    else:
        rep["reason"] = "not initialised"
    if reason is not None:
        rep["reason"] = reason
    if stage is not None:
        rep["stage"] = stage
    return rep


def tracking_from_poses(poses: str, stamps, reason=None, stage=None) -> dict:
    """tracking_report of the poses.txt text a runner wrote (its 9-decimal stamps snap back to
    the frames' own)."""
    rows, _ = parse_tum_trajectory(poses, stamps, tol=1e-6)
    return tracking_report(stamps, [r[0] for r in rows], reason=reason, stage=stage)


def write_tracking(out: str, report: dict):
    """Write extra/tracking.json (atomic) into the run's output folder."""
    import json

    write_atomic(os.path.join(out, "extra", "tracking.json"), json.dumps(report, sort_keys=True) + "\n")


FRAME_TIMES = os.path.join("extra", "frame_times.txt")


def parse_frame_times(text: str, stamps, tol: float = 1e-3):
    """Rows (stamp, seconds) of an algorithm's per-frame timing file ("t seconds" per line, as the
    images' mains write it), each t snapped to the frame stamp it belongs to (within tol), in the
    file's order (the order the frames were fed); and the number of lines skipped: malformed, not
    finite, negative, no such frame, a frame seen before, and a last line without its newline
    (the algorithm was stopped while writing it). Blank and '#' lines are ignored."""
    lines = text.split("\n")
    # The text after the last newline is a line still being written (or nothing).
    complete, partial = lines[:-1], lines[-1]
    rows, seen = [], set()
    skipped = 1 if partial.strip() else 0
    for line in complete:
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        f = s.split()
        try:
            if len(f) != 2:
                raise ValueError
            t, sec = float(f[0]), float(f[1])
            if not (math.isfinite(t) and math.isfinite(sec)) or sec < 0:
                raise ValueError
        except ValueError:
            skipped += 1
            continue
        frame = snap_to_frames(t, stamps, tol)
        if frame is None or frame in seen:
            skipped += 1
            continue
        seen.add(frame)
        rows.append((frame, sec))
    return rows, skipped


def format_frame_times(stamps_and_seconds, paced: bool) -> str:
    """The text of extra/frame_times.txt (docs/runner-api.md): '#' comment lines, exactly one
    `# paced: yes|no` line, then "<frame stamp> <seconds the algorithm spent on it>" per frame
    processed, in feed order. A non-finite stamp or a non-finite or negative time is refused
    (ValueError): the file holds only measurements."""
    out = [
        "# evalctl frame times: <frame timestamp from rgb.txt> <seconds the algorithm spent on the frame>,\n",
        "# one line per frame the algorithm processed, in the order it was fed\n",
        f"# paced: {'yes' if paced else 'no'}\n",
    ]
    for t, sec in stamps_and_seconds:
        t, sec = float(t), float(sec)
        if not math.isfinite(t) or not math.isfinite(sec) or sec < 0:
            raise ValueError(f"frame time {t!r} {sec!r}: need a finite stamp and finite seconds ≥ 0")
        # repr: the shortest text that reads back as the same double, as rgb.txt gave it.
        out.append(f"{t!r} {sec:.9f}\n")
    return "".join(out)


def write_frame_times(path: str, stamps_and_seconds, paced: bool):
    """Write extra/frame_times.txt (atomic: a runner stopped by the ladder leaves the old file or
    the whole new one) from (stamp, seconds) pairs in feed order; `paced`: whether the frames were
    fed at the sequence's rate."""
    write_atomic(path, format_frame_times(stamps_and_seconds, paced))


def remove_links(folder: str) -> int:
    """Remove every symlink under `folder` (links into the container's /data are dangling on
    the host: copying a results tree would fail on them). Returns how many went."""
    n = 0
    for root, dirs, files in os.walk(folder):
        for name in dirs + files:
            p = os.path.join(root, name)
            if os.path.islink(p):
                os.unlink(p)
                n += 1
    return n


def run_forwarding_signals(argv, cwd=None, env=None) -> int:
    """Run argv (no shell) as a child; SIGINT/SIGTERM to the runner are passed
    on, so the ladder reaches the algorithm and the runner can still convert
    what it saved. Returns the child's status (128 + n for signal n)."""
    # The handlers are in place before the child starts: a signal in between is held and passed
    # on once it runs, so it never ends the runner before it converted anything.
    child, held = [], []

    def forward(sig, _frame):
        if not child:
            held.append(sig)
            return
        try:
            child[0].send_signal(sig)
        except ProcessLookupError:
            pass

    old = {s: signal.signal(s, forward) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        child.append(subprocess.Popen(argv, cwd=cwd, env=env))
        for sig in held:
            child[0].send_signal(sig)
        rc = child[0].wait()
    finally:
        for s, h in old.items():
            signal.signal(s, h)
    return 128 - rc if rc < 0 else rc


def main_guard(fn):
    """Exit 2 with a message for bad input instead of a traceback."""
    try:
        sys.exit(fn(sys.argv[1:]))
    except RunnerError as e:
        print(f"{os.path.basename(os.path.dirname(os.path.abspath(sys.argv[0])))} runner: {e}", file=sys.stderr)
        sys.exit(2)

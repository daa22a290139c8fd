#!/usr/bin/env python3
"""Conversion tests of the LSD-SLAM runner, without LSD-SLAM (run by tests/docker.rs)."""

import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "common"))

import convert  # noqa: E402
from evalctl_runner import RunnerError  # noqa: E402
from stand_in import run_and_stop, write_stand_in  # noqa: E402

CAL = {"width": 640, "height": 480, "fx": 517.3, "fy": 516.5, "cx": 318.6, "cy": 255.3,
       "k1": 0.26, "k2": -0.95, "p1": -0.005, "p2": 0.003, "k3": 1.16, "fps": 30.0}


def check(cond, msg):
    if not cond:
        print("FAIL:", msg)
        sys.exit(1)


def refused(f, what):
    try:
        f()
    except RunnerError:
        return
    check(False, f"{what} accepted")


def test_inputs(d):
    seq = os.path.join(d, "seq")
    os.makedirs(seq)
    with open(os.path.join(seq, "rgb.txt"), "w") as f:
        f.write("0.033333 rgb/1.png\n0.000000 rgb/0.png\n0.066667 rgb/2.png\n")  # unsorted on purpose
    work = os.path.join(d, "work")
    calib = os.path.join(d, "calibration.yaml")
    job = convert.prepare(seq, calib, CAL, {}, work)
    # lsd_run reads the sequence and calibration itself; no parameter → LSD-SLAM's defaults.
    check(job["argv"] == [convert.DRIVER, seq, calib, work], job["argv"])
    check(job["stamps"] == [0.0, 0.033333, 0.066667], job["stamps"])
    check(job["trajectory"] == os.path.join(work, "trajectory.txt"), job)
    check(job["keyframes"] == os.path.join(work, "keyframes.txt"), job)
    job = convert.prepare(seq, calib, CAL, {"kf_usage": 7, "min_use_grad": 2.5}, work)
    check(job["argv"][4:] == ["--kf_usage=7.0", "--min_use_grad=2.5"], job["argv"])
    refused(lambda: convert.prepare(seq, calib, CAL, {"pacing": "fast"}, work), "an unknown parameter")
    refused(lambda: convert.prepare(seq, calib, CAL, {"kf_dist": "far"}, work), "a non-numeric kf_dist")
    refused(lambda: convert.prepare(seq, calib, dict(CAL, width=8), {}, work), "an 8-pixel-wide camera")
    return job["stamps"]


def test_output(stamps):
    # What lsd_run writes: TUM lines with 9 decimals, sorted by frame.
    traj = "\n".join([
        "0.000000000 0 0 0 0 0 0 1",
        "0.033333000 0.1 0.0 0.0 0 0 0.7071068 0.7071068",
        "0.033333000 0.2 0.0 0.0 0 0 0 1",   # a second pose for one frame: the first wins
        "0.066667000 0.3 0.1",               # cut short by a kill
        "9.000000000 1 1 1 0 0 0 1",         # no such frame
        "0.066667000 nan 0 0 0 0 0 1",       # not finite
        "0.066667000 0 0 0 0 0 0 0",         # zero quaternion
    ])
    poses, skipped = convert.convert(traj, stamps)
    lines = poses.splitlines()
    check(skipped == 5 and len(lines) == 2, (skipped, lines))
    check(lines[0] == "0.000000000 0.000000000 0.000000000 0.000000000 0.000000000 0.000000000 0.000000000 1.000000000", lines[0])
    check(lines[1].startswith("0.033333000 0.100000000 0.000000000 0.000000000 0.000000000 0.000000000 0.707106"), lines[1])
    check(convert.convert("", stamps) == ("", 0), "empty trajectory")


def data_lines(path):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    paced = [l for l in text.splitlines() if l.startswith("# paced:")]
    return paced, [l.split() for l in text.splitlines() if l.strip() and not l.startswith("#")]


def test_frame_times(d, stamps):
    # What lsd_run writes: "stamp seconds", 9 decimals, one line per frame fed, flushed per line.
    text = (f"{stamps[0]:.9f} 0.412000000\n{stamps[1]:.9f} 0.021500000\n"
            f"{stamps[1]:.9f} 0.5\n"       # the same frame twice: the first wins
            "9.000000000 0.1\n"            # no such frame
            f"{stamps[2]:.9f} 0.03")       # cut off by a kill (no newline)
    rows, skipped = convert.frame_times(text, stamps)
    check(rows == [(stamps[0], 0.412), (stamps[1], 0.0215)] and skipped == 3, (rows, skipped))
    check(convert.PACED is False, "lsd_run feeds frames unpaced")

    # The runner with a stand-in for lsd_run (argv: SEQ CALIB WORK), run to its end and stopped
    # by the ladder's SIGTERM after two frames: extra/frame_times.txt both times.
    seq = os.path.join(d, "seq")
    calib = os.path.join(d, "calibration.yaml")
    with open(calib, "w") as f:
        f.write("".join(f"{k}: {v}\n" for k, v in CAL.items()))
    times = "".join(f"{t:.9f} {0.01 * (i + 1):.9f}\\n" for i, t in enumerate(stamps))
    traj = "".join(f"{t:.9f} {i} 0 0 0 0 0 1\\n" for i, t in enumerate(stamps))
    done = write_stand_in(os.path.join(d, "lsd_run_done"),
                          f"printf '{traj}' > \"$3/trajectory.txt\"\nprintf '{times}' > \"$3/frame_times.txt\"")
    out = os.path.join(d, "out_done")
    r = subprocess.run([sys.executable, os.path.join(HERE, "run"), seq, calib, out],
                       env=dict(os.environ, LSD_RUN=done), capture_output=True, text=True)
    check(r.returncode == 0, f"run exited {r.returncode}: {r.stdout} {r.stderr}")
    paced, lines = data_lines(os.path.join(out, "extra", "frame_times.txt"))
    check(paced == ["# paced: no"], paced)
    check([(float(a), float(b)) for a, b in lines] == [(t, 0.01 * (i + 1)) for i, t in enumerate(stamps)], lines)

    ready = os.path.join(d, "lsd_ready")
    two = "".join(f"{t:.9f} 0.25\\n" for t in stamps[:2])
    stopped = write_stand_in(os.path.join(d, "lsd_run_stopped"), f"printf '{two}' > \"$3/frame_times.txt\"", ready)
    out = os.path.join(d, "out_stopped")
    rc, log = run_and_stop([sys.executable, os.path.join(HERE, "run"), seq, calib, out], ready,
                           env=dict(os.environ, LSD_RUN=stopped))
    check(rc == 128 + 15, f"status {rc}: {log}")
    paced, lines = data_lines(os.path.join(out, "extra", "frame_times.txt"))
    check(paced == ["# paced: no"] and [float(a) for a, _ in lines] == stamps[:2], (paced, lines, log))
    check(os.path.isfile(os.path.join(out, "poses.txt")), "poses.txt after SIGTERM")


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as d:
        stamps = test_inputs(d)
        test_output(stamps)
        test_frame_times(d, stamps)
    print("lsd_slam conversion: 3 tests passed")

#!/usr/bin/env python3
"""Conversion tests of the SVO runner, without SVO (run by tests/docker.rs)."""

import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "common"))

import convert  # noqa: E402
from evalctl_runner import RunnerError  # noqa: E402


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
        f.write("1403636579.763555527 rgb/a.png\n1403636579.813555527 rgb/b.png\n1403636579.863555527 rgb/c.png\n")
    work, calib = os.path.join(d, "work"), os.path.join(d, "calibration.yaml")
    job = convert.prepare(seq, calib, {"max_n_kfs": 5}, work)
    check(job["argv"] == [convert.DRIVER, seq, calib, work, "--max_n_kfs=5", "--grid_size=30"], job["argv"])
    check(job["trajectory"] == os.path.join(work, "trajectory.txt"), job)
    check(os.path.isdir(work), "work folder (SVO's trace directory) made")
    refused(lambda: convert.prepare(seq, calib, {"grid_size": 0}, work), "grid_size 0")
    refused(lambda: convert.prepare(seq, calib, {"max_n_kfs": 2.5}, work), "a fractional max_n_kfs")
    refused(lambda: convert.prepare(seq, calib, {"pacing": "fast"}, work), "an unknown parameter")
    return job["stamps"]


def test_output(stamps):
    # svo_run's trajectory: only frames tracked in STAGE_DEFAULT_FRAME, stamps with 9 decimals
    # (EuRoC's nanosecond stamps are told apart as far as a double holds them).
    t0, t1, t2 = (f"{t:.9f}" for t in stamps)
    traj = "\n".join([
        f"{t1} 0.1 0 0 0 0 0 1",
        f"{t2} 0.2 0.01 0 0 0 0.0998334 0.9950042",
        f"{t2} 0.2 0.01 0 0 0 0 1",              # duplicate frame: dropped
        f"{float(t2) + 0.01:.9f} 0 0 0 0 0 0 1",  # 10 ms off any frame
        f"{t0} 0.2",                              # truncated
    ])
    poses, skipped = convert.convert(traj, stamps)
    lines = poses.splitlines()
    check(skipped == 3 and len(lines) == 2, (skipped, lines))
    check(float(lines[0].split()[0]) == stamps[1] and lines[0].split()[1:3] == ["0.100000000", "0.000000000"], lines[0])
    check(abs(float(lines[1].split()[7]) - 0.9950042) < 1e-6, lines[1])


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as d:
        test_output(test_inputs(d))
    print("svo conversion: 2 tests passed")

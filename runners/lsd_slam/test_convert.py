#!/usr/bin/env python3
"""Conversion tests of the LSD-SLAM runner, without LSD-SLAM (run by tests/docker.rs)."""

import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "common"))

import convert  # noqa: E402
from evalctl_runner import RunnerError  # noqa: E402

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


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as d:
        test_output(test_inputs(d))
    print("lsd_slam conversion: 2 tests passed")

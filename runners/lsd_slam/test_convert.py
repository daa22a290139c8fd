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

CAL = {"width": 640, "height": 480, "fx": 481.2, "fy": -480.0, "cx": 319.5, "cy": 239.5,
       "k1": 0.0, "k2": 0.0, "p1": 0.0, "p2": 0.0, "k3": 0.0, "fps": 30.0}


def check(cond, msg):
    if not cond:
        print("FAIL:", msg)
        sys.exit(1)


def test_inputs(d):
    seq = os.path.join(d, "seq")
    os.makedirs(seq)
    with open(os.path.join(seq, "rgb.txt"), "w") as f:
        f.write("0.033333 rgb/1.png\n0.000000 rgb/0.png\n0.066667 rgb/2.png\n")  # unsorted on purpose
    work = os.path.join(d, "work")
    job = convert.prepare(seq, CAL, {}, work)
    cfg = open(os.path.join(work, "camera.cfg")).read().splitlines()
    # ICL-NUIM's negative fy kept as published; no distortion → "none".
    check(cfg == ["481.2 -480.0 319.5 239.5 0.0 0.0 0.0 0.0", "640 480", "none", "640 480"], cfg)
    imgs = open(os.path.join(work, "images.txt")).read().splitlines()
    check(imgs == [os.path.join(seq, "rgb/0.png"), os.path.join(seq, "rgb/1.png"), os.path.join(seq, "rgb/2.png")], imgs)
    check(job["argv"][:3] == ["rosrun", "lsd_slam_core", "dataset_slam"], job["argv"])
    check(f"_files:={os.path.join(work, 'images.txt')}" in job["argv"], job["argv"])
    check("_hz:=30.0" in job["argv"] and f"_trace:={job['trace']}" in job["argv"], job["argv"])
    check("_KFUsageWeight:=5.0" in job["argv"], job["argv"])
    job = convert.prepare(seq, dict(CAL, k1=0.1, k3=0.01), {"pacing": "fast", "kf_usage": 7}, work)
    cfg = open(os.path.join(work, "camera.cfg")).read().splitlines()
    check(cfg[2] == "crop" and cfg[0].split()[4] == "0.1", cfg)
    check(len(job["warnings"]) == 1 and "k3" in job["warnings"][0], job["warnings"])
    check("_hz:=0.0" in job["argv"] and "_KFUsageWeight:=7.0" in job["argv"], job["argv"])
    try:
        convert.prepare(seq, CAL, {"pacing": "sometimes"}, work)
        check(False, "bad pacing accepted")
    except RunnerError:
        pass
    return job["stamps"]


def test_output(stamps):
    trace = "\n".join([
        "0 0 0 0 0 0 0 1",
        "1 0.1 0.0 0.0 0 0 0.7071068 0.7071068",
        "1 0.2 0.0 0.0 0 0 0 1",          # re-reported: the last one wins
        "2 0.3 0.1",                      # cut short by a kill
        "9 1 1 1 0 0 0 1",                # no such frame
        "2 nan 0 0 0 0 0 1",              # not finite
    ])
    poses, skipped = convert.convert(trace, stamps)
    lines = poses.splitlines()
    check(skipped == 3 and len(lines) == 2, (skipped, lines))
    check(lines[0] == "0.000000000 0.000000000 0.000000000 0.000000000 0.000000000 0.000000000 0.000000000 1.000000000", lines[0])
    check(lines[1].startswith("0.033333000 0.200000000 "), lines[1])
    check(convert.convert("", stamps) == ("", 0), "empty trace")


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as d:
        test_output(test_inputs(d))
    print("lsd_slam conversion: 2 tests passed")

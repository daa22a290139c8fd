#!/usr/bin/env python3
"""Conversion tests of the SVO runner, without SVO (run by tests/docker.rs)."""

import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "common"))

import convert  # noqa: E402

CAL = {"width": 752, "height": 480, "fx": 458.654, "fy": 457.296, "cx": 367.215, "cy": 248.375,
       "k1": -0.28340811, "k2": 0.07395907, "p1": 0.00019359, "p2": 1.76187114e-05, "k3": 0.0, "fps": 20.0}


def check(cond, msg):
    if not cond:
        print("FAIL:", msg)
        sys.exit(1)


def test_inputs(d):
    seq = os.path.join(d, "seq")
    os.makedirs(seq)
    with open(os.path.join(seq, "rgb.txt"), "w") as f:
        f.write("1403636579.763555527 rgb/a.png\n1403636579.813555527 rgb/b.png\n1403636579.863555527 rgb/c.png\n")
    work = os.path.join(d, "work")
    job = convert.prepare(seq, CAL, {"max_n_kfs": 5}, work)
    cam = open(os.path.join(work, "camera.txt")).read()
    check(cam == "752 480 458.654 457.296 367.215 248.375 -0.28340811 0.07395907 0.00019359 1.76187114e-05 0.0\n", cam)
    lst = open(os.path.join(work, "images.txt")).read().splitlines()
    check(lst[0] == f"1403636579.763555527 {os.path.join(seq, 'rgb/a.png')}", lst[0])
    check(job["argv"] == [convert.DRIVER, os.path.join(work, "camera.txt"), os.path.join(work, "images.txt"),
                          job["trace"], "--max_n_kfs=5", "--grid_size=30"], job["argv"])
    return job["stamps"]


def test_output(stamps):
    t0, t1, t2 = (f"{t:.9f}" for t in stamps)
    trace = "\n".join([
        f"{t0} 1 0 0 0 0 0 0 0 0 1",                 # first frame: not tracked yet
        f"{t1} 2 2 120 0.1 0 0 0 0 0 1",             # second frame: map initialised
        f"{t2} 3 1 80 0.2 0.01 0 0 0 0.0998334 0.9950042",
        f"{t2} 4 0 0 0.2 0.01 0 0 0 0 1",             # relocalising: dropped
        f"{t2} 3 2 80 0.2",                           # truncated
    ])
    poses, skipped = convert.convert(trace, stamps)
    lines = poses.splitlines()
    check(skipped == 1 and len(lines) == 2, (skipped, lines))
    check(float(lines[0].split()[0]) == stamps[1] and lines[0].split()[1:3] == ["0.100000000", "0.000000000"], lines[0])
    check(lines[1].split()[7] == "0.995004165" or abs(float(lines[1].split()[7]) - 0.9950042) < 1e-6, lines[1])


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as d:
        test_output(test_inputs(d))
    print("svo conversion: 2 tests passed")

#!/usr/bin/env python3
"""Tests of the shared runner helpers' per-frame times (run by tests/docker.rs)."""

import math
import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from evalctl_runner import format_frame_times, parse_frame_times, write_frame_times  # noqa: E402

# TUM fr1/xyz's first five stamps (30 Hz, with the sensor's jitter).
STAMPS = [1305031102.175304, 1305031102.211214, 1305031102.243211, 1305031102.275326, 1305031102.311267]


def check(cond, msg):
    if not cond:
        print("FAIL:", msg)
        sys.exit(1)


def data_lines(text):
    return [l for l in text.splitlines() if l.strip() and not l.startswith("#")]


def test_parse():
    # What a main writes: 6-decimal stamps (ORB-SLAM2's rgb.txt copy) or 9 (evalctl's mains).
    text = (
        "# stamp seconds\n"
        f"{STAMPS[0]:.6f} 0.5\n"
        f"{STAMPS[1]:.9f} 0.0213\n"
        "\n"
        f"{STAMPS[1]:.6f} 0.9\n"          # the same frame again: the first wins
        f"{STAMPS[2]:.6f} -0.001\n"       # negative: not a measurement
        f"{STAMPS[2]:.6f} nan\n"          # not finite
        f"{STAMPS[2]:.6f}\n"              # one field
        "1305031999.000000 0.02\n"        # no such frame
        f"{STAMPS[4]:.6f} 0.031\n"        # fed out of stamp order: kept in the file's order
        f"{STAMPS[3]:.6f} 0.0\n"          # zero is a time
        f"{STAMPS[2]:.6f} 0.04"           # cut off while being written (no newline): skipped
    )
    rows, skipped = parse_frame_times(text, STAMPS)
    check(rows == [(STAMPS[0], 0.5), (STAMPS[1], 0.0213), (STAMPS[4], 0.031), (STAMPS[3], 0.0)], rows)
    check(skipped == 6, skipped)
    # Within tol only: 2 ms off is another frame's business.
    rows, skipped = parse_frame_times(f"{STAMPS[0] + 0.002:.6f} 0.1\n", STAMPS)
    check(rows == [] and skipped == 1, (rows, skipped))
    rows, skipped = parse_frame_times(f"{STAMPS[0] + 0.002:.6f} 0.1\n", STAMPS, tol=0.003)
    check(rows == [(STAMPS[0], 0.1)] and skipped == 0, (rows, skipped))
    check(parse_frame_times("", STAMPS) == ([], 0), "an empty file")
    check(parse_frame_times("\r\n", STAMPS) == ([], 0), "a blank line")


def test_format_and_write(d):
    rows = [(STAMPS[0], 0.5), (STAMPS[2], 0.0123456789), (STAMPS[1], 0.0)]
    text = format_frame_times(rows, paced=True)
    paced = [l for l in text.splitlines() if l.startswith("# paced:")]
    check(paced == ["# paced: yes"], text)
    check(all(l.startswith("#") for l in text.splitlines()[:3]), text)
    lines = data_lines(text)
    check(lines == ["1305031102.175304 0.500000000", "1305031102.243211 0.012345679",
                    "1305031102.211214 0.000000000"], lines)
    # The stamps read back as the frames' own doubles.
    check([float(l.split()[0]) for l in lines] == [STAMPS[0], STAMPS[2], STAMPS[1]], lines)
    # EuRoC's nanosecond stamps (as far as a double holds them) and a synthetic 0 come back exact.
    for t in (float("1403636579.763555584"), 0.0, 0.25):
        back = float(data_lines(format_frame_times([(t, 0.01)], paced=False))[0].split()[0])
        check(back == t, (t, back))
    check([l for l in format_frame_times([], paced=False).splitlines() if not l.startswith("# evalctl")
           and not l.startswith("# one")] == ["# paced: no"], "no frame: only the comments")
    for bad in [(STAMPS[0], -0.1), (STAMPS[0], math.inf), (math.nan, 0.1), (STAMPS[0], math.nan)]:
        try:
            format_frame_times([bad], paced=False)
            check(False, f"{bad} accepted")
        except ValueError:
            pass
    # Atomic write into extra/: the folder is made, no temporary file is left, and a refused
    # row leaves the previous file whole.
    path = os.path.join(d, "out", "extra", "frame_times.txt")
    write_frame_times(path, rows, paced=False)
    with open(path, encoding="utf-8") as f:
        first = f.read()
    check(first == format_frame_times(rows, paced=False), first)
    try:
        write_frame_times(path, rows + [(STAMPS[3], -1.0)], paced=True)
        check(False, "a negative time written")
    except ValueError:
        pass
    with open(path, encoding="utf-8") as f:
        check(f.read() == first, "the old file changed")
    check(os.listdir(os.path.dirname(path)) == ["frame_times.txt"], os.listdir(os.path.dirname(path)))
    # Round trip: what the helper writes, the parser reads back.
    back, skipped = parse_frame_times(first, sorted(STAMPS))
    check(back == [(STAMPS[0], 0.5), (STAMPS[2], 0.012345679), (STAMPS[1], 0.0)] and skipped == 0, back)


if __name__ == "__main__":
    test_parse()
    with tempfile.TemporaryDirectory() as d:
        test_format_and_write(d)
    print("common helpers: 2 tests passed")

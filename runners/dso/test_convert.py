#!/usr/bin/env python3
"""Conversion tests of the DSO runner, without DSO (run by tests/docker.rs)."""

import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "common"))

import convert  # noqa: E402
from evalctl_runner import RunnerError  # noqa: E402
from stand_in import run_and_stop, write_stand_in  # noqa: E402

# TUM fr1's published calibration (datasets.yaml).
CAL = {"width": 640, "height": 480, "fx": 517.306408, "fy": 516.469215, "cx": 318.643040, "cy": 255.313989,
       "k1": 0.262383, "k2": -0.953104, "p1": -0.005358, "p2": 0.002628, "k3": 1.163314, "fps": 30.0}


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


def test_camera_file():
    # RadTan (DSO's name for k1 k2 p1 p2), the input size, crop, the output size; k3 apart.
    text, k3 = convert.camera_file(CAL)
    lines = text.splitlines()
    check(lines == ["RadTan 517.306408 516.469215 318.64304 255.313989 0.262383 -0.953104 -0.005358 0.002628",
                    "640 480", "crop", "640 480"], lines)
    check(k3 == 1.163314, k3)
    # No k3: DSO's own RadTan alone; a size off the multiples of 16 is cropped down.
    text, k3 = convert.camera_file(dict(CAL, k3=0.0, width=650, height=490))
    check(text.splitlines()[1:] == ["650 490", "crop", "640 480"] and k3 == 0.0, text)
    # No distortion at all: Pinhole, no resampling when the size stays.
    flat = dict(CAL, k1=0.0, k2=0.0, p1=0.0, p2=0.0, k3=0.0)
    text, k3 = convert.camera_file(flat)
    check(text == "Pinhole 517.306408 516.469215 318.64304 255.313989 0\n640 480\nnone\n640 480\n", text)
    text, _ = convert.camera_file(dict(flat, width=752 + 8))
    check(text.splitlines()[2:] == ["crop", "752 480"], text)
    # Every number is read back by sscanf("%lf") as the same value.
    text, _ = convert.camera_file(dict(CAL, fx=1.0 / 3.0 * 1500))
    check(float(text.split()[1]) == 500.0, text)
    refused(lambda: convert.camera_file(dict(CAL, width=48)), "a 48-pixel-wide camera")
    refused(lambda: convert.camera_file(dict(CAL, cx=0.5, cy=0.5)), "a calibration DSO would read as relative")
    refused(lambda: convert.camera_file(dict(CAL, fx=-1.0)), "a negative focal length")
    refused(lambda: convert.camera_file(dict(CAL, k1=float("nan"))), "a NaN coefficient")
    refused(lambda: convert.camera_file(dict(CAL, width=640.5)), "a fractional width")
    refused(lambda: convert.camera_file(dict(CAL, distortion_model="equidistant")), "an equidistant model")
    check(convert.camera_file(dict(CAL, distortion_model="radtan")) == convert.camera_file(CAL), "radtan named")


def test_inputs(d):
    seq = os.path.join(d, "seq")
    os.makedirs(seq)
    with open(os.path.join(seq, "rgb.txt"), "w") as f:
        f.write("# color images\n1305031102.211214 rgb/b.png\n1305031102.175304 rgb/a.png\n"
                "1305031102.243211 rgb/c.png\n1305031102.275326 rgb/d.png\n")  # unsorted on purpose
    work, calib = os.path.join(d, "work"), os.path.join(d, "calibration.yaml")
    job = convert.prepare(seq, calib, CAL, {}, work)
    camera = os.path.join(work, "camera.txt")
    # DSO's defaults: only the camera file and k3 (fr1 has one).
    check(job["argv"] == [convert.DRIVER, seq, camera, work, "--k3=1.163314"], job["argv"])
    check(job["stamps"] == [1305031102.175304, 1305031102.211214, 1305031102.243211, 1305031102.275326],
          job["stamps"])
    with open(camera) as f:
        check(f.read() == convert.camera_file(CAL)[0], "camera.txt written as camera_file says")
    check(job["trajectory"] == os.path.join(work, "trajectory.txt"), job)
    check(job["keyframes"] == os.path.join(work, "result.txt"), job)
    check(job["status"] == os.path.join(work, "status.txt"), job)
    job2 = convert.prepare(seq, calib, dict(CAL, k3=0.0),
                           {"mode": 2, "immature_density": 600, "point_density": 800.0, "min_frames": 4,
                            "max_frames": 6, "max_opt_iterations": 4, "min_opt_iterations": 1}, work)
    check(job2["argv"][4:] == ["--mode=2", "--immature_density=600.0", "--point_density=800.0", "--min_frames=4",
                               "--max_frames=6", "--min_opt_iterations=1", "--max_opt_iterations=4"], job2["argv"])
    refused(lambda: convert.prepare(seq, calib, CAL, {"pacing": "realtime"}, work), "an unknown parameter")
    refused(lambda: convert.prepare(seq, calib, CAL, {"mode": 0}, work), "mode 0 (needs a photometric calibration)")
    refused(lambda: convert.prepare(seq, calib, CAL, {"mode": True}, work), "a boolean mode")
    refused(lambda: convert.prepare(seq, calib, CAL, {"point_density": "many"}, work), "a non-numeric density")
    refused(lambda: convert.prepare(seq, calib, CAL, {"immature_density": 0}, work), "a zero density")
    refused(lambda: convert.prepare(seq, calib, CAL, {"max_frames": 6.5}, work), "a fractional max_frames")
    refused(lambda: convert.prepare(seq, calib, CAL, {"min_frames": 1}, work), "min_frames 1")
    refused(lambda: convert.prepare(seq, calib, CAL, {"min_frames": 8}, work), "min_frames above max_frames' 7")
    empty = os.path.join(d, "empty")
    os.makedirs(empty)
    open(os.path.join(empty, "rgb.txt"), "w").close()
    refused(lambda: convert.prepare(empty, calib, CAL, {}, work), "a sequence without frames")
    refused(lambda: convert.prepare(os.path.join(d, "none"), calib, CAL, {}, work), "a missing rgb.txt")
    return job["stamps"]


def test_output(stamps):
    # dso_run's trajectory: TUM, 9 decimals, sorted; DSO's result.txt: 15 significant digits.
    t0, t1, t2, _ = (f"{t:.9f}" for t in stamps)
    traj = "\n".join([
        f"{t0} 0 0 0 0 0 0 1",
        f"{t1} 0.01 -0.002 0.003 0 0 0.0998334 0.9950042",
        f"{t1} 0.5 0 0 0 0 0 1",                  # a second pose for one frame: the first wins
        f"{t2} 0.02 0.01",                        # cut short by a kill
        f"{float(t2) + 0.01:.9f} 0 0 0 0 0 0 1",  # 10 ms off any frame
        f"{t2} inf 0 0 0 0 0 1",                  # not finite
        f"{t2} 0 0 0 0 0 0 0",                    # zero quaternion
    ])
    poses, skipped = convert.convert(traj, stamps)
    lines = poses.splitlines()
    check(skipped == 5 and len(lines) == 2, (skipped, lines))
    check(lines[0] == f"{stamps[0]:.9f} 0.000000000 0.000000000 0.000000000 0.000000000 0.000000000 0.000000000 1.000000000",
          lines[0])
    check(lines[1].split()[1:4] == ["0.010000000", "-0.002000000", "0.003000000"], lines[1])
    check(abs(float(lines[1].split()[7]) - 0.9950042) < 1e-6, lines[1])
    kf, skipped = convert.convert("1305031102.17530 0 0 0 0 0 0 1\n1305031102.24321 1 2 3 0 0 0 1\n", stamps)
    check(skipped == 0 and [float(l.split()[0]) for l in kf.splitlines()] == [stamps[0], stamps[2]], kf)
    check(convert.convert("", stamps) == ("", 0), "empty trajectory")
    return poses


def test_tracking(stamps, poses):
    status = convert.read_status("frames 4\nfed 4\ninitialised 1\nlost 0\nfirst_lost_frame -1\nresets 0\ntracked 2\n")
    check(status["initialised"] == 1 and status["first_lost_frame"] == -1, status)
    # Initialised and never lost: the counts, no reason.
    rep = convert.tracking_report(status, stamps, poses)
    check(rep is not None and rep["initialised"] and "reason" not in rep and rep["frames"] == len(stamps), rep)
    # dso_run killed before it wrote its status: nothing to report.
    check(convert.tracking_report(convert.read_status(""), stamps, "") is None, "no status")
    check(convert.tracking_report(convert.read_status("frames x\ngarbage\n"), stamps, "") is None, "bad status")
    rep = convert.tracking_report(dict(status, initialised=0), stamps, "")
    check(rep == {"frames": 4, "tracked_frames": 0, "initialised": False, "reason": "not initialised",
                  "stage": "CoarseInitializer"}, rep)
    rep = convert.tracking_report(dict(status, lost=1, first_lost_frame=2), stamps, poses)
    check(rep == {"frames": 4, "tracked_frames": 2, "initialised": True, "first_tracked_frame": 0,
                  "reason": "tracking lost", "stage": "isLost", "first_lost_frame": 2,
                  "first_lost_stamp": stamps[2]}, rep)
    # A lost frame index out of range is left out rather than reported wrong.
    rep = convert.tracking_report(dict(status, lost=1, first_lost_frame=9), stamps, poses)
    check("first_lost_frame" not in rep and rep["reason"] == "tracking lost", rep)


def test_run_with_a_stand_in_driver(d, stamps):
    # The runner itself (run), with a stand-in for dso_run that writes what the real one writes:
    # a good run (tracked, no reason) and a lost one; exit 0 both times, tracking.json both times.
    import json
    import subprocess

    seq = os.path.join(d, "seq")
    calib = os.path.join(d, "calibration.yaml")
    with open(calib, "w") as f:
        f.write("".join(f"{k}: {v}\n" for k, v in dict(CAL, camera_model="pinhole", distortion_model="radtan").items()))
    for lost in (0, 1):
        fake = os.path.join(d, f"fake_dso_run_{lost}")
        traj = "".join(f"{t:.6f} {i} 0 0 0 0 0 1\\n" for i, t in enumerate(stamps[: 3 - lost]))
        # A lost run stops feeding at the lost frame: 3 frames timed, else all 4.
        times = "".join(f"{t:.9f} {0.02 * (i + 1):.9f}\\n" for i, t in enumerate(stamps[: 4 - lost]))
        with open(fake, "w") as f:
            f.write("#!/bin/sh\n# dso_run SEQ CAMERA WORK [opts]\n"
                    f"printf '{traj}' > \"$3/trajectory.txt\"\n"
                    f"printf '{times}' > \"$3/frame_times.txt\"\n"
                    f"printf 'frames 4\\nfed {4 - lost}\\ninitialised 1\\nlost {lost}\\nfirst_lost_frame {2 if lost else -1}\\n"
                    f"resets 0\\ntracked {3 - lost}\\n' > \"$3/status.txt\"\n")
        os.chmod(fake, 0o755)
        out = os.path.join(d, f"out{lost}")
        os.makedirs(out)
        env = dict(os.environ, DSO_RUN=fake)
        r = subprocess.run([sys.executable, os.path.join(HERE, "run"), seq, calib, out],
                           env=env, capture_output=True, text=True)
        check(r.returncode == 0, f"run exited {r.returncode}: {r.stdout} {r.stderr}")
        with open(os.path.join(out, "poses.txt")) as f:
            check(len(f.read().splitlines()) == 3 - lost, "poses.txt")
        with open(os.path.join(out, "extra", "tracking.json")) as f:
            rep = json.load(f)
        check(rep["frames"] == 4 and rep["tracked_frames"] == 3 - lost, rep)
        check(("reason" in rep) == bool(lost), rep)
        paced, lines = frame_time_lines(os.path.join(out, "extra", "frame_times.txt"))
        check(paced == ["# paced: no"], paced)
        check([(float(a), float(b)) for a, b in lines] == [(t, 0.02 * (i + 1)) for i, t in enumerate(stamps[: 4 - lost])],
              lines)
    # Stopped by the ladder's SIGTERM after two frames (dso_run writes each frame's time as it
    # goes): the runner passes the signal on, and extra/frame_times.txt holds those two.
    ready = os.path.join(d, "dso_ready")
    two = "".join(f"{t:.9f} 0.125\\n" for t in stamps[:2])
    stopped = write_stand_in(os.path.join(d, "dso_run_stopped"), f"printf '{two}' > \"$3/frame_times.txt\"", ready)
    out = os.path.join(d, "out_stopped")
    rc, log = run_and_stop([sys.executable, os.path.join(HERE, "run"), seq, calib, out], ready,
                           env=dict(os.environ, DSO_RUN=stopped))
    check(rc == 128 + 15, f"status {rc}: {log}")
    paced, lines = frame_time_lines(os.path.join(out, "extra", "frame_times.txt"))
    check(paced == ["# paced: no"] and lines == [[f"{t!r}", "0.125000000"] for t in stamps[:2]], (lines, log))


def frame_time_lines(path):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    return ([l for l in text.splitlines() if l.startswith("# paced:")],
            [l.split() for l in text.splitlines() if l.strip() and not l.startswith("#")])


def test_frame_times(stamps):
    # dso_run's frame_times.txt: 9-decimal stamps in feed order; a line cut off by a kill and
    # lines of no frame are skipped.
    text = (f"{stamps[0]:.9f} 0.3\n{stamps[2]:.9f} 0.01\n{stamps[1]:.9f} 0.02\n"
            "123.000000000 0.1\n" f"{stamps[3]:.9f} 0.0")
    rows, skipped = convert.frame_times(text, stamps)
    check(rows == [(stamps[0], 0.3), (stamps[2], 0.01), (stamps[1], 0.02)] and skipped == 2, (rows, skipped))
    check(convert.PACED is False, "dso_run feeds frames unpaced")


if __name__ == "__main__":
    test_camera_file()
    with tempfile.TemporaryDirectory() as d:
        s = test_inputs(d)
        test_tracking(s, test_output(s))
        test_frame_times(s)
        test_run_with_a_stand_in_driver(d, s)
    print("dso conversion: 6 tests passed")

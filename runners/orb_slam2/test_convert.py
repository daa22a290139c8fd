#!/usr/bin/env python3
"""Conversion tests of the ORB-SLAM2 runner, without ORB-SLAM2 (run by tests/docker.rs).

Given a canonical sequence, the settings file, work folder and command line are
right; given ORB-SLAM2's native trajectory files, poses.txt is right.
"""

import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "common"))

import convert  # noqa: E402
from evalctl_runner import RunnerError, read_calibration, remove_links  # noqa: E402
from stand_in import run_and_stop, write_stand_in  # noqa: E402

CAL = """# evalctl canonical calibration (schema 1)
schema: 1
camera_model: pinhole
width: 640
height: 480
fx: 517.3
fy: 516.5
cx: 318.6
cy: 255.3
distortion_model: radtan
k1: 0.2624
k2: -0.9531
p1: -0.0054
p2: 0.0026
k3: 1.1633
fps: 30
depth_factor: 5000
color: rgb
"""


def sequence(root):
    seq = os.path.join(root, "seq")
    os.makedirs(root, exist_ok=True)
    os.makedirs(os.path.join(seq, "rgb"))
    os.makedirs(os.path.join(seq, "depth"))
    with open(os.path.join(seq, "calibration.yaml"), "w") as f:
        f.write(CAL)
    with open(os.path.join(seq, "rgb.txt"), "w") as f:
        for i in range(5):
            f.write(f"{1305031102.175304 + i / 30:.6f} rgb/{i:03d}.png\n")
    with open(os.path.join(seq, "depth.txt"), "w") as f:
        # depth 5 ms after rgb, plus one stray frame with no rgb partner
        for i in range(5):
            f.write(f"{1305031102.180304 + i / 30:.6f} depth/{i:03d}.png\n")
        f.write("1305031200.000000 depth/stray.png\n")
    return seq


def check(cond, msg):
    if not cond:
        print("FAIL:", msg)
        sys.exit(1)


def settings_as_dict(text):
    d = {}
    for line in text.splitlines():
        if ":" in line and not line.startswith("%"):
            k, v = line.split(":", 1)
            d[k.strip()] = v.strip()
    return d


def test_mono(root):
    seq = sequence(root)
    cal = read_calibration(os.path.join(seq, "calibration.yaml"))
    work = os.path.join(root, "out", "extra", "work")
    job = convert.prepare(seq, cal, {"sensor": "mono"}, work)
    check(job["argv"] == [f"{convert.INSTALL}/Examples/Monocular/mono_tum", convert.VOCABULARY,
                          os.path.join(work, "settings.yaml"), work], job["argv"])
    s = open(os.path.join(work, "settings.yaml")).read()
    check(s.startswith("%YAML:1.0\n"), "OpenCV FileStorage header")
    d = settings_as_dict(s)
    check(d["Camera.fx"] == "517.3" and d["Camera.fy"] == "516.5" and d["Camera.cx"] == "318.6", d)
    check(d["Camera.k1"] == "0.2624" and d["Camera.k3"] == "1.1633" and d["Camera.p1"] == "-0.0054", d)
    check(d["Camera.fps"] == "30.0" and d["Camera.RGB"] == "1", d)
    check(d["ORBextractor.nFeatures"] == "1000", "TUM-sized images get 1000 features")
    check("Camera.type" not in d and "DepthMapFactor" not in d, d)
    rgb = open(os.path.join(work, "rgb.txt")).read().splitlines()
    # mono_tum skips three header lines: they must be there, then every frame.
    check(len(rgb) == 8 and all(l.startswith("#") for l in rgb[:3]), rgb)
    check(rgb[3] == "1305031102.175304 rgb/000.png", rgb[3])
    check(os.path.realpath(os.path.join(work, "rgb")) == os.path.realpath(os.path.join(seq, "rgb")), "rgb link")
    return job["stamps"], work


def test_rgbd_and_orb_slam3(root):
    seq = sequence(root)
    cal = read_calibration(os.path.join(seq, "calibration.yaml"))
    work = os.path.join(root, "w3")
    job = convert.prepare(seq, cal, {"sensor": "rgbd", "variant": "orb_slam3", "n_features": 1500}, work)
    assoc = os.path.join(work, "associations.txt")
    check(job["argv"] == [f"{convert.INSTALL}/Examples/RGB-D/rgbd_tum", convert.VOCABULARY,
                          os.path.join(work, "settings.yaml"), work, assoc], job["argv"])
    lines = open(assoc).read().splitlines()
    check(len(lines) == 5, lines)
    check(lines[0] == "1305031102.175304 rgb/000.png 1305031102.180304 depth/000.png", lines[0])
    d = settings_as_dict(open(os.path.join(work, "settings.yaml")).read())
    check(d["Camera.type"] == '"PinHole"' and d["Camera.width"] == "640" and d["Camera.height"] == "480", d)
    check(d["DepthMapFactor"] == "5000.0" and d["Camera.bf"] == "40.0" and d["ThDepth"] == "40.0", d)
    check(d["ORBextractor.nFeatures"] == "1500", d)
    check(job["fed"] == job["stamps"], "every colour frame has its depth image")
    # A colour frame without a depth image within 20 ms is not fed to rgbd_tum: it is not a
    # frame that tracking lost (tracking.json counts the fed frames).
    seq2 = os.path.join(root, "seq2")
    shutil.copytree(seq, seq2)
    with open(os.path.join(seq2, "depth.txt")) as f:
        kept = [l for i, l in enumerate(f.read().splitlines(True)) if i != 3]
    with open(os.path.join(seq2, "depth.txt"), "w") as f:
        f.writelines(kept)
    job2 = convert.prepare(seq2, cal, {"sensor": "rgbd"}, os.path.join(root, "w5"))
    check(len(job2["stamps"]) == 5 and job2["fed"] == [t for i, t in enumerate(job2["stamps"]) if i != 3], job2)
    res = {"tracked": job2["fed"], "source": "CameraTrajectory.txt"}
    rep = convert.tracking(res, job2["fed"])
    check(rep["frames"] == 4 and rep["tracked_frames"] == 4 and "first_lost_frame" not in rep, rep)
    # Bad input is a RunnerError, not a traceback.
    try:
        convert.prepare(seq, cal, {"sensor": "stereo"}, os.path.join(root, "w4"))
        check(False, "stereo accepted")
    except RunnerError:
        pass
    nodepth = dict(cal, depth_factor=None)
    try:
        convert.settings_yaml(nodepth, {}, "rgbd")
        check(False, "rgbd without depth_factor accepted")
    except RunnerError:
        pass


def test_kitti_width():
    cal = {"fx": 707.0912, "fy": 707.0912, "cx": 601.8873, "cy": 183.1104, "k1": 0, "k2": 0, "p1": 0,
           "p2": 0, "k3": 0, "width": 1226, "height": 370, "fps": 10, "color": "gray"}
    d = settings_as_dict(convert.settings_yaml(cal, {}, "mono"))
    check(d["ORBextractor.nFeatures"] == "2000" and d["Camera.RGB"] == "0", d)


def test_output(stamps, work):
    # KeyFrameTrajectory.txt as ORB-SLAM2 writes it: 6-decimal stamps, 7 significant digits,
    # a non-normalised quaternion, a line cut short by a kill, a stamp of no frame.
    with open(os.path.join(work, "KeyFrameTrajectory.txt"), "w") as f:
        f.write("1305031102.175304 0.0000000 0.0000000 0.0000000 0.0000000 0.0000000 0.0000000 1.0000000\n")
        f.write("1305031102.241971 0.0100000 -0.0200000 0.0300000 0.0000000 0.0000000 0.0000000 -2.0000000\n")
        f.write("1305031102.275304 0.02 0.03\n")
        f.write("1305031999.000000 1 1 1 0 0 0 1\n")
    res = convert.convert(work, stamps)
    check(res["source"] == "KeyFrameTrajectory.txt" and res["skipped"] == 2, res)
    lines = res["poses"].splitlines()
    check(len(lines) == 2, lines)
    # Stamp snapped to the frame's own (1305031102.175304 + 2/30), quaternion normalised, w ≥ 0.
    check(lines[1] == "1305031102.241971 0.010000000 -0.020000000 0.030000000 -0.000000000 -0.000000000 "
                      "-0.000000000 1.000000000" or lines[1].split()[7] == "1.000000000", lines[1])
    check(abs(float(lines[1].split()[0]) - stamps[2]) < 1e-9, lines[1])
    check(res["keyframes"] == res["poses"], "keyframes = KeyFrameTrajectory")
    # With CameraTrajectory.txt (RGB-D), poses come from it, keyframes stay.
    with open(os.path.join(work, "CameraTrajectory.txt"), "w") as f:
        for i, t in enumerate(stamps):
            f.write(f"{t:.6f} {i * 0.1:.7f} 0 0 0 0 0 1\n")
    res = convert.convert(work, stamps)
    check(res["source"] == "CameraTrajectory.txt" and len(res["poses"].splitlines()) == 5, res)
    check(len(res["keyframes"].splitlines()) == 2, res)
    # No output at all (never initialised): empty poses, no keyframes.
    empty = os.path.join(os.path.dirname(work), "empty")
    os.makedirs(empty)
    res = convert.convert(empty, stamps)
    check(res["poses"] == "" and res["keyframes"] is None, res)
    rep = convert.tracking(res, stamps)
    check(rep == {"frames": 5, "tracked_frames": 0, "initialised": False, "reason": "not initialised"}, rep)
    # An empty KeyFrameTrajectory.txt and no CameraTrajectory.txt (patch 0004: the map is empty).
    with open(os.path.join(empty, "KeyFrameTrajectory.txt"), "w") as f:
        f.write("")
    res = convert.convert(empty, stamps)
    check(res["poses"] == "" and convert.tracking(res, stamps)["reason"] == "not initialised", res)
    # Tracked from frame 1, lost at frame 3: the first lost frame and its stamp.
    lost = os.path.join(os.path.dirname(work), "lost")
    os.makedirs(lost)
    with open(os.path.join(lost, "CameraTrajectory.txt"), "w") as f:
        for i in (1, 2, 4):
            f.write(f"{stamps[i]:.6f} {i * 0.1:.7f} 0 0 0 0 0 1\n")
    res = convert.convert(lost, stamps)
    rep = convert.tracking(res, stamps)
    check(rep["tracked_frames"] == 3 and rep["first_tracked_frame"] == 1 and rep["first_lost_frame"] == 3, rep)
    check(rep["first_lost_stamp"] == stamps[3] and rep["reason"] == "tracking lost" and rep["initialised"], rep)
    # Keyframes only (a run stopped before the all-frame file): gaps are no losses.
    os.remove(os.path.join(lost, "CameraTrajectory.txt"))
    with open(os.path.join(lost, "KeyFrameTrajectory.txt"), "w") as f:
        f.write(f"{stamps[0]:.6f} 0 0 0 0 0 0 1\n{stamps[3]:.6f} 1 0 0 0 0 0 1\n")
    rep = convert.tracking(convert.convert(lost, stamps), stamps)
    check("first_lost_frame" not in rep and rep["tracked_frames"] == 2, rep)


def test_links_removed(root):
    # The work folder's links into the container's /data dangle on the host: remove_links takes
    # every symlink (dangling or not) and leaves files and folders.
    os.makedirs(os.path.join(root, "w", "sub"))
    os.symlink("/data/sequence/rgb", os.path.join(root, "w", "rgb"))
    os.symlink("/nonexistent", os.path.join(root, "w", "sub", "x"))
    with open(os.path.join(root, "w", "settings.yaml"), "w") as f:
        f.write("x")
    check(remove_links(os.path.join(root, "w")) == 2, "two links removed")
    left = sorted(os.path.relpath(os.path.join(r, n), root) for r, ds, fs in os.walk(root) for n in ds + fs)
    check(left == ["w", "w/settings.yaml", "w/sub"], left)


def frame_time_rows(out):
    with open(os.path.join(out, "extra", "frame_times.txt"), encoding="utf-8") as f:
        text = f.read()
    paced = [l for l in text.splitlines() if l.startswith("# paced:")]
    return paced, [tuple(float(x) for x in l.split()) for l in text.splitlines() if l.strip() and not l.startswith("#")]


def test_frame_times(root):
    seq = sequence(root)
    stamps = [t for t, _ in convert.read_frame_list(os.path.join(seq, "rgb.txt"))]
    # FrameTimes.txt as the patched examples write it: 6-decimal stamps, 9-decimal seconds.
    work = os.path.join(root, "w")
    os.makedirs(work)
    check(convert.frame_times(work, stamps) is None, "no FrameTimes.txt: no frame times")
    with open(os.path.join(work, "FrameTimes.txt"), "w") as f:
        f.write("".join(f"{t:.6f} {0.015 + i / 1000:.9f}\n" for i, t in enumerate(stamps[:4])) + f"{stamps[4]:.6f} 0.0")
    rows, skipped = convert.frame_times(work, stamps)
    check(rows == [(t, 0.015 + i / 1000) for i, t in enumerate(stamps[:4])] and skipped == 1, (rows, skipped))
    check(convert.PACED is True, "the examples pace frames at the sequence's rate")

    # The runner with stand-ins for mono_tum and rgbd_tum (ORB_SLAM_ROOT; argv: VOCABULARY
    # SETTINGS WORK [ASSOCIATIONS], run in WORK), to their end and stopped by the ladder's SIGTERM.
    install = os.path.join(root, "install")
    for sub in ("Monocular", "RGB-D"):
        os.makedirs(os.path.join(install, "Examples", sub))
    lines = "".join(f"{t:.6f} {0.02 + i / 100:.9f}\\n" for i, t in enumerate(stamps))
    write_stand_in(os.path.join(install, "Examples", "Monocular", "mono_tum"),
                   f"printf '{lines}' > FrameTimes.txt\n: > KeyFrameTrajectory.txt")
    # rgbd_tum gets the associated frames only: frame 2 has no depth image here.
    depth = os.path.join(seq, "depth.txt")
    with open(depth) as f:
        kept = [l for i, l in enumerate(f.read().splitlines(True)) if i != 2]
    with open(depth, "w") as f:
        f.writelines(kept)
    fed = [t for i, t in enumerate(stamps) if i != 2]
    ready = os.path.join(root, "rgbd_ready")
    two = "".join(f"{t:.6f} 0.05\\n" for t in fed[:2])
    write_stand_in(os.path.join(install, "Examples", "RGB-D", "rgbd_tum"), f"printf '{two}' > FrameTimes.txt", ready)
    env = dict(os.environ, ORB_SLAM_ROOT=install, ORB_SLAM_VOCABULARY=os.path.join(root, "ORBvoc.txt"))
    calib = os.path.join(seq, "calibration.yaml")
    run = [sys.executable, os.path.join(HERE, "run"), seq, calib]
    out = os.path.join(root, "out_mono")
    r = subprocess.run(run + [out], env=env, capture_output=True, text=True)
    check(r.returncode == 0, f"run exited {r.returncode}: {r.stdout} {r.stderr}")
    paced, rows = frame_time_rows(out)
    check(paced == ["# paced: yes"] and rows == [(t, 0.02 + i / 100) for i, t in enumerate(stamps)], (paced, rows))
    params = os.path.join(root, "rgbd.yaml")
    with open(params, "w") as f:
        f.write("sensor: rgbd\n")
    out = os.path.join(root, "out_rgbd")
    rc, log = run_and_stop(run + [out, params], ready, env=env)
    check(rc == 128 + 15, f"status {rc}: {log}")
    paced, rows = frame_time_rows(out)
    check(paced == ["# paced: yes"] and rows == [(t, 0.05) for t in fed[:2]], (paced, rows, log))


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as d:
        stamps, work = test_mono(d)
        test_output(stamps, work)
        test_rgbd_and_orb_slam3(os.path.join(d, "b"))
        test_kitti_width()
        test_links_removed(os.path.join(d, "links"))
        test_frame_times(os.path.join(d, "times"))
    print("orb_slam2 conversion: 6 tests passed")

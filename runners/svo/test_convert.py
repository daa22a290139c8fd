#!/usr/bin/env python3
"""Conversion tests of the SVO runner, without SVO (run by tests/docker.rs)."""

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

# SVO's trace columns (frame_handler_base.cpp addTimer / addLog), in the order vikit's
# PerformanceMonitor writes them: its std::map sorts timers and logs by name, timers first.
TIMERS = sorted(["pyramid_creation", "sparse_img_align", "reproject", "reproject_kfs", "reproject_candidates",
                 "feature_align", "pose_optimizer", "point_optimizer", "local_ba", "tot_time"])
LOGS = sorted(["timestamp", "img_align_n_tracked", "repr_n_mps", "repr_n_new_references", "sfba_thresh",
               "sfba_error_init", "sfba_error_final", "sfba_n_edges_final", "loba_n_erredges_init",
               "loba_n_erredges_fin", "loba_err_init", "loba_err_fin", "n_candidates", "dropout"])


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
    # no parameters: SVO's own compiled-in defaults, nothing passed
    job = convert.prepare(seq, calib, {}, work)
    check(job["argv"] == [convert.DRIVER, seq, calib, work], job["argv"])
    check(job["trajectory"] == os.path.join(work, "trajectory.txt"), job)
    check(job["stages"] == os.path.join(work, "stages.txt"), job)
    check(os.path.isdir(work), "work folder (SVO's trace directory) made")
    job = convert.prepare(seq, calib, {"max_n_kfs": 5}, work)
    check(job["argv"] == [convert.DRIVER, seq, calib, work, "--max_n_kfs=5"], job["argv"])
    job = convert.prepare(seq, calib, {"grid_size": 30, "max_n_kfs": 0}, work)
    check(job["argv"][4:] == ["--max_n_kfs=0", "--grid_size=30"], job["argv"])
    refused(lambda: convert.prepare(seq, calib, {"grid_size": 0}, work), "grid_size 0")
    refused(lambda: convert.prepare(seq, calib, {"max_n_kfs": -1}, work), "a negative max_n_kfs")
    refused(lambda: convert.prepare(seq, calib, {"grid_size": True}, work), "a boolean grid_size")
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


STAGES_HEAD = """# index stamp stage quality n_matches n_inliers n_obs_prev n_keyframes
# grid_size 25
# max_n_kfs 0
# max_fts 120
# quality_min_fts 50
# quality_max_drop_fts 40
# min_pose_inliers 20
"""


def stages_text(stamps, rows):
    return STAGES_HEAD + "".join(f"{i} {stamps[i]:.9f} {' '.join(str(x) for x in r)} 3\n" for i, r in enumerate(rows))


def poses_of(stamps, idx):
    return "".join(f"{stamps[i]:.9f} 0 0 0 0 0 0 1\n" for i in idx)


def test_tracking():
    stamps = [1305031102.175304 + 0.033 * i for i in range(8)]
    first = ["STAGE_FIRST_FRAME", "TRACKING_INSUFFICIENT", -1, 0, 0]
    second = ["STAGE_SECOND_FRAME", "TRACKING_INSUFFICIENT", -1, 0, 0]
    good = ["STAGE_DEFAULT_FRAME", "TRACKING_GOOD", 118, 110, 118]
    reloc = ["STAGE_RELOCALIZING", "TRACKING_INSUFFICIENT", -1, 0, 0]

    # initialised at 2, lost at 5 by the reprojection (31 matches), never back
    lost = ["STAGE_RELOCALIZING", "TRACKING_INSUFFICIENT", 31, 29, 97]
    rows = [first, second, good, good, good, lost, reloc, reloc]
    rep = convert.tracking(poses_of(stamps, [2, 3, 4]), stages_text(stamps, rows), stamps)
    check(rep["frames"] == 8 and rep["tracked_frames"] == 3 and rep["initialised"], rep)
    check(rep["first_tracked_frame"] == 2 and rep["first_lost_frame"] == 5, rep)
    check(rep["first_lost_stamp"] == stamps[5], rep)
    check(rep["stage"] == "STAGE_RELOCALIZING", rep)
    check(rep["reason"] == "not enough matched features: 31 map points matched, SVO needs 50 (TRACKING_INSUFFICIENT; "
          "never relocalised: STAGE_RELOCALIZING at the last frame, 7)", rep)
    records, consts = convert.parse_stages(stages_text(stamps, rows), stamps)
    check(records[5] == {"stage": "STAGE_RELOCALIZING", "quality": "TRACKING_INSUFFICIENT", "n_matches": 31,
                         "n_inliers": 29, "n_obs_prev": 97, "n_keyframes": 3}, records[5])
    check(records[0]["n_matches"] is None and consts["quality_max_drop_fts"] == 40, (records[0], consts))
    # a 7-column line (no keyframe count) still reads
    records, _ = convert.parse_stages(f"5 {stamps[5]:.9f} STAGE_RELOCALIZING TRACKING_BAD 31 29 97\n", stamps)
    check(records[5]["n_keyframes"] is None and records[5]["quality"] == "TRACKING_BAD", records)

    # lost at 4 by the feature drop (118 before, 70 kept: 48 > 40), relocalised at 6
    drop = ["STAGE_RELOCALIZING", "TRACKING_INSUFFICIENT", 95, 70, 118]
    rows = [first, second, good, good, drop, reloc, good, good]
    rep = convert.tracking(poses_of(stamps, [2, 3, 6, 7]), stages_text(stamps, rows), stamps)
    check(rep["first_lost_frame"] == 4 and rep["stage"] == "STAGE_RELOCALIZING", rep)
    check(rep["reason"].startswith("lost 48 features: 70 of 118 kept by pose optimisation, at most 40 may go"), rep)
    check(rep["reason"].endswith("(TRACKING_INSUFFICIENT; relocalised at frame 6)"), rep)
    # more features than max_fts (120) in the frame before: SVO compares with 120
    rows[4] = ["STAGE_RELOCALIZING", "TRACKING_INSUFFICIENT", 121, 71, 121]
    rep = convert.tracking(poses_of(stamps, [2, 3, 6, 7]), stages_text(stamps, rows), stamps)
    check(rep["reason"].startswith("lost 49 features: 71 of 120 kept by pose optimisation"), rep)

    # lost at 3, back at 4, lost for good at 6 (12 inliers)
    rows = [first, second, good, drop, good, good, ["STAGE_RELOCALIZING", "TRACKING_INSUFFICIENT", 60, 12, 118], reloc]
    rep = convert.tracking(poses_of(stamps, [2, 4, 5]), stages_text(stamps, rows), stamps)
    check(rep["first_lost_frame"] == 3 and rep["reason"].startswith("lost 48 features"), rep)
    check(rep["reason"].endswith("(TRACKING_INSUFFICIENT; relocalised at frame 4; ended at frame 6: "
                                 "pose optimisation kept 12 of 60 matched features)"), rep)

    # the pose optimisation's own bound (20) and SVO's quality bound (50)
    for n, words in ((12, "pose optimisation kept 12 of 60 matched features, SVO needs 20"),
                     (45, "tracking less than 50 features: 45 of 60 kept by pose optimisation")):
        rows = [first, second, good, ["STAGE_RELOCALIZING", "TRACKING_INSUFFICIENT", 60, n, 60]] + [reloc] * 4
        rep = convert.tracking(poses_of(stamps, [2]), stages_text(stamps, rows), stamps)
        check(rep["first_lost_frame"] == 3 and rep["reason"].startswith(words), (n, rep))

    # thresholds from the header win over the built-in ones
    rows = [first, second, good, ["STAGE_RELOCALIZING", "TRACKING_INSUFFICIENT", 60, 55, 60]] + [reloc] * 4
    text = stages_text(stamps, rows).replace("# quality_min_fts 50", "# quality_min_fts 70")
    rep = convert.tracking(poses_of(stamps, [2]), text, stamps)
    check(rep["reason"].startswith("not enough matched features: 60 map points matched, SVO needs 70"), rep)

    # never initialised: SVO's stage at the last frame
    rep = convert.tracking("", stages_text(stamps, [first] + [second] * 7), stamps)
    check(not rep["initialised"] and rep["stage"] == "STAGE_SECOND_FRAME", rep)
    check(rep["reason"].startswith("not initialised: no second frame"), rep)
    rep = convert.tracking("", stages_text(stamps, [first, second] + [["STAGE_PAUSED", "TRACKING_INSUFFICIENT", -1, 0, 0]] * 6), stamps)
    check(rep["stage"] == "STAGE_PAUSED" and rep["reason"].startswith("not initialised: initialisation failed"), rep)

    # tracked to the end: no reason, no stage
    rows = [first, second] + [good] * 6
    rep = convert.tracking(poses_of(stamps, range(2, 8)), stages_text(stamps, rows), stamps)
    check("reason" not in rep and "stage" not in rep and "first_lost_frame" not in rep, rep)

    # no stages.txt (SVO crashed before writing it), or one without the lost frame's line,
    # or with bad lines only: the report of the poses alone
    for text in (None, "", stages_text(stamps, [first, second, good, good]),
                 "5 x STAGE_RELOCALIZING TRACKING_INSUFFICIENT 1 1 1\n"
                 f"5 {stamps[5]:.9f} STAGE_LOST TRACKING_INSUFFICIENT 1 1 1\n"
                 f"5 {stamps[4]:.9f} STAGE_RELOCALIZING TRACKING_INSUFFICIENT 1 1 1\n"
                 f"9 {stamps[5]:.9f} STAGE_RELOCALIZING TRACKING_INSUFFICIENT 1 1 1\n"
                 f"5 {stamps[5]:.9f} STAGE_RELOCALIZING TRACKING_INSUFF"):
        rep = convert.tracking(poses_of(stamps, [2, 3, 4]), text, stamps)
        check(rep["first_lost_frame"] == 5 and rep["reason"] == "tracking lost" and "stage" not in rep, (text, rep))

    # texts are clipped to 200 characters without control characters
    check(convert.clip("a\tb\x1bc") == "a b c", convert.clip("a\tb\x1bc"))
    long = convert.clip("x" * 300)
    check(len(long) == 200 and long.endswith("…"), len(long))
    rows = [first, second, good, ["STAGE_RELOCALIZING", "TRACKING_INSUFFICIENT", 10 ** 250, 5, 60]] + [reloc] * 4
    rep = convert.tracking(poses_of(stamps, [2]), stages_text(stamps, rows), stamps)
    check(len(rep["reason"]) == 200 and rep["reason"].startswith("pose optimisation kept 5 of 1000"), rep)


def svo_csv(frames):
    """svo.csv as vikit writes it: the header, then per (stamp, tot_time) a row of every timer
    and log with 15 decimals (a timer that did not run is 0, a log not set -1)."""
    out = [",".join(TIMERS + LOGS)]
    for t, tot in frames:
        vals = [tot if n == "tot_time" else (0.25 * tot if n == "sparse_img_align" else 0.0) for n in TIMERS]
        vals += [t if n == "timestamp" else (-1.0 if n != "dropout" else 2.0) for n in LOGS]
        out.append(",".join(f"{v:.15f}" for v in vals))
    return "\n".join(out) + "\n"


def test_frame_times(d, stamps):
    # Frame 1 has no row (SVO paused after a failed initialisation: not processed).
    text = svo_csv([(stamps[0], 0.0043), (stamps[2], 0.0152)])
    rows, skipped = convert.trace_frame_times(text, stamps)
    check(rows == [(stamps[0], 0.0043), (stamps[2], 0.0152)] and skipped == 0, (rows, skipped))
    check(convert.PACED is False, "svo_run feeds frames unpaced")
    # A row cut off by a kill, a row of too few fields, a negative time, a stamp of no frame,
    # a repeated frame: skipped. Columns are found by name.
    bad = svo_csv([(stamps[0], 0.004), (stamps[0], 0.5), (stamps[1], -0.1), (99.0, 0.1)])
    bad += "0.1,0.2\n" + svo_csv([(stamps[2], 0.01)]).splitlines()[1][:40]
    rows, skipped = convert.trace_frame_times(bad, stamps)
    check(rows == [(stamps[0], 0.004)] and skipped == 5, (rows, skipped))
    swapped = svo_csv([(stamps[1], 0.02)]).splitlines()
    names, vals = swapped[0].split(","), swapped[1].split(",")
    order = list(reversed(range(len(names))))
    text = ",".join(names[i] for i in order) + "\n" + ",".join(vals[i] for i in order) + "\n"
    check(convert.trace_frame_times(text, stamps) == ([(stamps[1], 0.02)], 0), "columns by name")
    check(convert.trace_frame_times("", stamps) == ([], 0), "no trace")
    check(convert.trace_frame_times("a,b\n1,2\n", stamps) == ([], 0), "a trace without tot_time")

    # The runner with a stand-in for svo_run (argv: SEQ CALIB WORK): run to its end, and stopped
    # by the ladder's SIGTERM (SVO's trace holds the rows written so far).
    seq = os.path.join(d, "seq")
    calib = os.path.join(d, "calibration.yaml")
    with open(calib, "w") as f:
        f.write("width: 752\nheight: 480\nfx: 458.654\nfy: 457.296\ncx: 367.215\ncy: 248.375\n"
                "k1: -0.28340811\nk2: 0.07395907\np1: 0.00019359\np2: 1.76187114e-05\nk3: 0.0\nfps: 20.0\n")
    trace = svo_csv([(stamps[0], 0.004), (stamps[2], 0.016)]).replace("\n", "\\n")
    done = write_stand_in(os.path.join(d, "svo_run_done"), f"printf '{trace}' > \"$3/svo.csv\"")
    out = os.path.join(d, "out_done")
    r = subprocess.run([sys.executable, os.path.join(HERE, "run"), seq, calib, out],
                       env=dict(os.environ, SVO_RUN=done), capture_output=True, text=True)
    check(r.returncode == 0, f"run exited {r.returncode}: {r.stdout} {r.stderr}")
    with open(os.path.join(out, "extra", "frame_times.txt"), encoding="utf-8") as f:
        text = f.read()
    lines = [l.split() for l in text.splitlines() if l.strip() and not l.startswith("#")]
    check([l for l in text.splitlines() if l.startswith("# paced:")] == ["# paced: no"], text)
    check([(float(a), float(b)) for a, b in lines] == [(stamps[0], 0.004), (stamps[2], 0.016)], lines)

    ready = os.path.join(d, "svo_ready")
    one = svo_csv([(stamps[0], 0.007)]).replace("\n", "\\n")
    stopped = write_stand_in(os.path.join(d, "svo_run_stopped"), f"printf '{one}' > \"$3/svo.csv\"", ready)
    out = os.path.join(d, "out_stopped")
    rc, log = run_and_stop([sys.executable, os.path.join(HERE, "run"), seq, calib, out], ready,
                           env=dict(os.environ, SVO_RUN=stopped))
    check(rc == 128 + 15, f"status {rc}: {log}")
    with open(os.path.join(out, "extra", "frame_times.txt"), encoding="utf-8") as f:
        lines = [l.split() for l in f.read().splitlines() if l.strip() and not l.startswith("#")]
    check([(float(a), float(b)) for a, b in lines] == [(stamps[0], 0.007)], (lines, log))


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as d:
        stamps = test_inputs(d)
        test_output(stamps)
        test_frame_times(d, stamps)
    test_tracking()
    print("svo conversion: 4 tests passed")

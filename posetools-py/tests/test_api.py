"""The rest of the Python API: errors and warnings, recordings, alignment,
offset, the KITTI and thesis metrics, and the same numbers as the evalctl CLI
of the same build (which the Rust tests check against evo and the devkit)."""

import json
import subprocess
import warnings

import numpy as np
import pytest

import posetools
from conftest import perturbed, quat_mul, random_rotation, write_tum

TOL = 1e-9


def cli(evalctl, *args):
    out = subprocess.run([evalctl, *map(str, args), "--json"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def close(a, b, what, tol=TOL):
    assert abs(a - b) <= tol * max(1.0, abs(b)), f"{what}: {a!r} vs {b!r}"


# --- errors ------------------------------------------------------------------------


def test_a_bad_row_is_a_read_error_with_file_and_line(tmp_path):
    p = tmp_path / "est.txt"
    p.write_text("1.0 0 0 0 0 0 0 1\n2.0 0 0 zero 0 0 0 1\n")
    with pytest.raises(posetools.ReadError) as e:
        posetools.read(p)
    assert e.value.file == str(p)
    assert e.value.line == 2
    assert f"{p}:2:" in str(e.value) and "not a number" in str(e.value)
    assert isinstance(e.value, posetools.PosetoolsError) and isinstance(e.value, ValueError)


def test_a_missing_file_is_a_read_error_naming_it(tmp_path, fr1):
    missing = tmp_path / "nope.txt"
    with pytest.raises(posetools.ReadError) as e:
        posetools.ape(fr1 / "groundtruth.txt", missing)
    assert e.value.file == str(missing) and e.value.line is None
    assert str(missing) in str(e.value)


def test_time_going_backwards_is_refused_in_files_and_arrays(tmp_path):
    p = tmp_path / "t.txt"
    p.write_text("2.0 0 0 0 0 0 0 1\n1.0 0 0 0 0 0 0 1\n")
    with pytest.raises(posetools.ReadError, match="must not go backwards") as e:
        posetools.read(p)
    assert e.value.line == 2
    arrays = (np.array([2.0, 1.0]), np.zeros((2, 3)), np.tile([1.0, 0, 0, 0], (2, 1)))
    with pytest.raises(posetools.PosetoolsError, match="pose 1: timestamp 1 is earlier"):
        posetools.ape(arrays, arrays)


def test_no_overlap_in_time_is_a_sync_error(fr1):
    gt = posetools.read(fr1 / "groundtruth.txt")
    later = posetools.Trajectory(gt.timestamps + 1e4, gt.positions_xyz, gt.orientations_quat_wxyz)
    with pytest.raises(posetools.SyncError, match="found no matching timestamps"):
        posetools.ape(gt, later)


def test_a_collinear_estimate_is_an_alignment_error():
    n = 50
    t = np.arange(n, dtype=float)
    line = np.column_stack([t, np.zeros(n), np.zeros(n)])
    q = np.tile([1.0, 0, 0, 0], (n, 1))
    ref = (t, np.column_stack([t, np.sin(t), np.cos(t)]), q)
    with pytest.raises(posetools.AlignmentError):
        posetools.ape(ref, (t, line, q), align="se3")


def test_bad_options_are_value_errors(fr1):
    g, e = fr1 / "groundtruth.txt", fr1 / "rgbdslam_drift.txt"
    with pytest.raises(ValueError, match='align "affine"'):
        posetools.ape(g, e, align="affine")
    with pytest.raises(ValueError, match="robust needs"):
        posetools.ape(g, e, robust="ls-star")
    with pytest.raises(ValueError, match="unknown registration method"):
        posetools.ape(g, e, align="se3", robust="nonsense")
    with pytest.raises(ValueError, match="max_diff"):
        posetools.ape(g, e, max_diff=-1)
    with pytest.raises(TypeError, match="a track is a path"):
        posetools.ape(g, 42)
    with pytest.raises(ValueError, match="expected timestamps"):
        posetools.ape(g, (np.zeros(3), np.zeros((3, 3)), np.zeros((2, 4))))


def test_non_unit_quaternions_warn_and_are_normalised():
    n = 20
    t = np.arange(n, dtype=float)
    xyz = np.column_stack([t, np.sin(t), np.cos(t)])
    q = np.tile([2.0, 0, 0, 0], (n, 1))
    with pytest.warns(posetools.PosetoolsWarning, match="20 non-unit quaternion"):
        r = posetools.ape((t, xyz, np.tile([1.0, 0, 0, 0], (n, 1))), (t, xyz, q),
                          pose_relation="angle_deg")
    assert np.all(r.np_arrays["error_array"] == 0.0)


def test_few_matches_warn(fr1):
    gt = posetools.read(fr1 / "groundtruth.txt")
    est = posetools.read(fr1 / "rgbdslam_drift.txt")
    # REFERENCE: evo_ape … --t_max_diff 0.001 matches 155 of the 788 estimate poses.
    with pytest.warns(posetools.PosetoolsWarning, match="only 155 of 788 estimate poses"):
        r = posetools.ape(gt, est, max_diff=0.001)
    assert r.info["matched"] == 155


# --- reading and writing -----------------------------------------------------------


@pytest.mark.parametrize("fmt", ["tum", "kitti", "euroc"])
def test_write_then_read_round_trips(tmp_path, fr1, fmt):
    tr = posetools.read(fr1 / "rgbdslam_drift.txt")
    p = tmp_path / f"out.{fmt}"
    tr.write(p, fmt)
    back = posetools.read(p, fmt)
    assert back.format == fmt and len(back) == len(tr)
    np.testing.assert_allclose(back.positions_xyz, tr.positions_xyz, atol=1e-6)
    if fmt == "tum":
        np.testing.assert_allclose(back.timestamps, tr.timestamps, atol=1e-6)
    np.testing.assert_allclose(back.poses_se3[:, :3, :3], tr.poses_se3[:, :3, :3], atol=1e-6)


def test_poses_se3_and_transform_agree(fr1):
    tr = posetools.read(fr1 / "rgbdslam_drift.txt")
    rng = np.random.default_rng(5)
    q = random_rotation(rng, np.pi)
    T = posetools.Trajectory([0.0], [[0, 0, 0]], [q]).poses_se3[0]
    T[:3, :3] *= 1.5
    T[:3, 3] = [1.0, -2.0, 0.5]
    moved = tr.transform(T)
    want = T @ tr.poses_se3
    want[:, :3, :3] /= 1.5  # a pose's rotation keeps no scale
    np.testing.assert_allclose(moved.poses_se3, want, atol=1e-12)


# --- recordings ----------------------------------------------------------------------


def test_bag_topics_read_as_the_tum_files_and_evaluate_as_evo(bags, fr1):
    from evo.core import sync as esync
    from evo.core.metrics import PoseRelation
    from evo.main_ape import ape as evo_ape
    from evo.tools import file_interface as fi
    from rosbags.rosbag1 import Reader

    bag = bags / "ros1.bag"
    names = {name for name, _, _ in posetools.topics(bag)}
    assert {"/gt", "/est", "/est_odom"} <= names
    gt = posetools.read(bag, topic="/gt")
    tum = posetools.read(fr1 / "groundtruth.txt")
    assert gt.format == "bag" and len(gt) == len(tum) == 3000
    np.testing.assert_allclose(gt.timestamps, tum.timestamps, rtol=0, atol=TOL)
    np.testing.assert_allclose(gt.positions_xyz, tum.positions_xyz, rtol=0, atol=TOL)
    ours = posetools.ape(bag, bag, ref_topic="/gt", est_topic="/est_odom", align="sim3")
    files = posetools.ape(fr1 / "groundtruth.txt", fr1 / "rgbdslam_drift.txt", align="sim3")
    for k in ("rmse", "mean", "max", "sse"):
        close(ours.stats[k], files.stats[k], k)
    with Reader(bag) as r:
        ref = fi.read_bag_trajectory(r, "/gt")
        est = fi.read_bag_trajectory(r, "/est_odom")
    ref, est = esync.associate_trajectories(ref, est, max_diff=0.01)
    theirs = evo_ape(ref, est, PoseRelation.translation_part, align=True, correct_scale=True)
    # evo turns header stamps into float seconds by its own arithmetic: 1e-6 here.
    for k in ("rmse", "mean", "median", "max", "sse"):
        close(ours.stats[k], theirs.stats[k], k, tol=1e-6)
    tf = posetools.read(bags / "tf.bag", tf="world:base_link")
    np.testing.assert_allclose(tf.positions_xyz, tum.positions_xyz, rtol=0, atol=1e-6)


def test_a_truncated_recording_is_a_read_error_with_an_offset(bags, tmp_path):
    data = (bags / "ros1.bag").read_bytes()
    cut = tmp_path / "cut.bag"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(posetools.ReadError) as e:
        posetools.read(cut, topic="/gt")
    assert e.value.file == str(cut)
    assert e.value.offset is not None and str(e.value.offset) in str(e.value)


# --- alignment, offset ----------------------------------------------------------------


@pytest.mark.parametrize("mode", ["none", "origin", "se3", "sim3", "scale", "posyaw"])
def test_align_gives_the_transform_ape_applies(fr1, mode):
    g, e = fr1 / "groundtruth.txt", fr1 / "rgbdslam_drift.txt"
    a = posetools.align(g, e, mode)
    r = posetools.ape(g, e, align=mode)
    T = r.np_arrays.get("alignment_transformation_sim3", np.eye(4))
    np.testing.assert_array_equal(a.transform, T)
    assert a.mode == mode and a.matched == r.info["matched"] == 785
    est = posetools.read(e)
    np.testing.assert_allclose(a.aligned.positions_xyz, est.transform(a.transform).positions_xyz,
                               atol=1e-12)
    np.testing.assert_allclose(a.transform[:3, :3], a.scale * a.rotation, atol=1e-15)
    np.testing.assert_array_equal(a.translation, a.transform[:3, 3])
    err = np.linalg.norm(a.reference.positions_xyz - a.estimate.positions_xyz, axis=1)
    np.testing.assert_allclose(err, r.np_arrays["error_array"], rtol=1e-14, atol=0)


def test_robust_alignment_and_auto_offset_equal_the_cli(fr1, evalctl):
    g, e = fr1 / "groundtruth.txt", fr1 / "rgbdslam_drift.txt"
    r = posetools.ape(g, e, align="sim3", robust="gransac-5cm", seed=3, offset="auto")
    v = cli(evalctl, "ape", g, e, "--align", "sim3", "--robust", "gransac-5cm", "--seed", "3",
            "--offset", "auto")
    for k in ("rmse", "mean", "median", "std", "min", "max", "sse"):
        assert r.stats[k] == v[k], k
    assert r.info["offset"]["value"] == v["offset"]["value"]
    assert r.info["offset"]["method"] == "auto"
    o = posetools.offset(g, e)
    assert o.value == v["offset"]["value"] and o.coarse == v["offset"]["coarse"]


def test_offset_finds_a_known_shift(fr1):
    gt = posetools.read(fr1 / "groundtruth.txt")
    est = posetools.read(fr1 / "rgbdslam.txt")
    shifted = posetools.Trajectory(est.timestamps - 0.25, est.positions_xyz,
                                   est.orientations_quat_wxyz)
    o = posetools.offset(gt, shifted)
    assert abs(o.value - 0.25) < 0.01, o
    r = posetools.ape(gt, shifted, align="se3", offset=o.value)
    assert r.stats["rmse"] < 0.02


def test_sync_methods_and_indices(fr1):
    g, e = fr1 / "groundtruth.txt", fr1 / "rgbdslam_drift.txt"
    ref, est, ri, ei = posetools.sync(g, e, return_indices=True)
    full_g, full_e = posetools.read(g), posetools.read(e)
    np.testing.assert_array_equal(ref.timestamps, full_g.timestamps[ri])
    np.testing.assert_array_equal(est.timestamps, full_e.timestamps[ei])
    assert len(ref) == 785
    ref, est = posetools.sync(g, e, method="one_to_one", max_diff=0.02)
    assert len(ref) == 786  # REFERENCE: evaluate_ate.py, max_difference 0.02 → 786 pairs
    ref, est = posetools.sync(g, e, method="interpolate")
    np.testing.assert_array_equal(ref.timestamps, est.timestamps)


# --- KITTI and thesis metrics, TUM fixed delta: the CLI's numbers ----------------------


def test_kitti_metric_equals_the_cli(kitti07, evalctl, tmp_path):
    gt = posetools.read(kitti07 / "groundtruth_full_seq07.txt")
    t, xyz, q = perturbed(gt.timestamps, gt.positions_xyz, gt.orientations_quat_wxyz, seed=9,
                          drift=3.0, noise=0.05, sim=(1.0, 1.0))
    write_tum(tmp_path / "est.txt", t, xyz, q)
    for align in ("se3", "sim3"):
        r = posetools.kitti(kitti07 / "groundtruth_full_seq07.txt", tmp_path / "est.txt",
                            align=align)
        v = cli(evalctl, "kitti", kitti07 / "groundtruth_full_seq07.txt", tmp_path / "est.txt",
                "--align", align)
        assert r.info["segments"] == v["segments"] > 0
        assert r.stats["t_err_percent"] == v["t_err_percent"]
        assert r.stats["r_err_deg_per_100m"] == v["r_err_deg_per_100m"]
        assert r.stats["path_length"] == v["path_length"]
        assert list(r.np_arrays["segment_t_err"]) == [s["t_err"] for s in v["segment_errors"]]
        assert [p["segments"] for p in r.info["per_length"]] == [
            p["segments"] for p in v["per_length"]]
    short = posetools.kitti(kitti07 / "groundtruth.txt", kitti07 / "groundtruth.txt")
    assert short.info["segments"] == 0 and np.isnan(short.stats["t_err_percent"])


def test_thesis_metrics_equal_the_cli(fr1, evalctl, tmp_path):
    g, e = fr1 / "groundtruth.txt", fr1 / "rgbdslam_drift.txt"
    rng = np.random.default_rng(2)
    # Rounded to the 6 decimals written to rgb.txt, so file and array are the same stamps.
    frames = np.round(np.sort(rng.uniform(1305031102.2, 1305031129.0, size=798)), 6)
    (tmp_path / "rgb.txt").write_text("".join(f"{t:.6f} rgb/{i}.png\n" for i, t in enumerate(frames)))
    for kw, args in [({}, []), ({"align": "se3", "u1": 0.02, "u2": 0.2},
                                ["--align", "se3", "--u1", "0.02", "--u2", "0.2"]),
                     ({"frames": tmp_path / "rgb.txt"}, ["--frames", tmp_path / "rgb.txt"])]:
        r = posetools.metrics(g, e, **kw)
        v = cli(evalctl, "metrics", g, e, *args)
        for k in ("m1", "m2_u1", "m2_u2", "m3", "m3_star", "m4", "m5", "m6"):
            assert r.stats[k] == v[k], k
        assert r.stats["rmse"] == v["ate"]["rmse"]
        assert r.info["n_groundtruth"] == v["n_groundtruth"]
        assert r.info["n_matched"] == v["n_matched"]
        assert r.info["counted"] == v["counted"]
    by_stamps = posetools.metrics(g, e, frames=frames)
    assert by_stamps.stats["m3"] == posetools.metrics(g, e, frames=tmp_path / "rgb.txt").stats["m3"]


def test_tum_fixed_delta_equals_the_tum_script(fr1):
    # REFERENCE: evaluate_rpe.py --fixed_delta --delta 1 --delta_unit f → 783 pairs,
    # rmse 0.00576345563, rot rmse 0.352969405 deg.
    r = posetools.rpe(fr1 / "groundtruth.txt", fr1 / "rgbdslam_drift.txt", tum_fixed_delta=True,
                      delta=1, delta_unit="f")
    assert len(r.np_arrays["error_array"]) == 783
    assert abs(r.stats["rmse"] - 0.00576345563) < 1e-9
    assert abs(np.degrees(r.info["rot_stats"]["rmse"]) - 0.352969405) < 1e-6


def test_concurrent_evaluations_give_the_numbers_of_one(fr1):
    # The GIL is released while posetools computes: four threads at once.
    import threading

    g, e = fr1 / "groundtruth.txt", fr1 / "rgbdslam_drift.txt"
    want = posetools.ape(g, e, align="sim3").stats["rmse"]
    got = []
    ts = [threading.Thread(target=lambda: got.append(posetools.ape(g, e, align="sim3").stats["rmse"]))
          for _ in range(4)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert got == [want] * 4


def test_no_warning_on_clean_input(fr1):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        posetools.ape(fr1 / "groundtruth.txt", fr1 / "rgbdslam_drift.txt", align="se3")

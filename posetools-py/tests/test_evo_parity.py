"""posetools against evo 1.38.1 in the same process, on the same inputs.

Every case runs evo's own functions (file_interface readers,
sync.associate_trajectories, main_ape.ape, main_rpe.rpe) and posetools' on
the same files, and asserts that the statistics and the arrays of the result
(error_array, timestamps, seconds_from_start, distances, distances_from_start,
alignment_transformation_sim3, the synchronised trajectories) agree to 1e-9
(relative to magnitudes above 1). Inputs: the real TUM fr1/xyz runs
(RGBD-SLAM, its drifting variant, ORB-SLAM keyframes), KITTI 07 with an
estimate generated from a fixed seed, generated EuRoC and TUM pairs.
"""

import copy

import numpy as np
import pytest
from evo.core import sync as esync
from evo.core.metrics import PoseRelation, Unit
from evo.core.sync import SyncMethod
from evo.core.trajectory import Plane
from evo.main_ape import ape as evo_ape
from evo.main_rpe import rpe as evo_rpe
from evo.tools import file_interface as fi

import posetools
from conftest import perturbed, write_tum

TOL = 1e-9


def assert_close(a, b, what):
    assert abs(a - b) <= TOL * max(1.0, abs(b)), f"{what}: posetools {a!r} vs evo {b!r}"


def assert_arrays(a, b, what):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape, f"{what}: shape {a.shape} vs evo {b.shape}"
    np.testing.assert_allclose(a, b, rtol=TOL, atol=TOL, err_msg=what)


STATS = ("rmse", "mean", "median", "std", "min", "max", "sse")


def compare(ours, theirs, arrays=("error_array", "timestamps", "seconds_from_start",
                                   "distances", "distances_from_start")):
    for k in STATS:
        assert_close(ours.stats[k], theirs.stats[k], k)
    assert set(theirs.stats) == set(STATS)
    for k in arrays:
        assert_arrays(ours.np_arrays[k], theirs.np_arrays[k], k)
    ref = ours.trajectories[ours.info["ref_name"]]
    est = ours.trajectories[ours.info["est_name"]]
    eref = theirs.trajectories[theirs.info["ref_name"]]
    eest = theirs.trajectories[theirs.info["est_name"]]
    for mine, evo, side in ((ref, eref, "reference"), (est, eest, "estimate")):
        assert_arrays(mine.positions_xyz, evo.positions_xyz, f"{side} positions")
        if hasattr(evo, "timestamps"):  # a PosePath3D (KITTI poses) has none
            assert_arrays(mine.timestamps, evo.timestamps, f"{side} timestamps")
        # posetools stores unit quaternions (TUM files print 4 decimals: |q| − 1 ~ 1e-4),
        # evo the file's; and q and −q are one rotation: compare normalised, up to sign.
        q = evo.orientations_quat_wxyz / np.linalg.norm(evo.orientations_quat_wxyz, axis=1)[:, None]
        sign = np.sign(np.sum(mine.orientations_quat_wxyz * q, axis=1))
        assert_arrays(mine.orientations_quat_wxyz * sign[:, None], q, f"{side} orientations")


def evo_pair(ref_path, est_path, *, max_diff=0.01, offset=0.0, t_start=None, t_end=None,
             method=SyncMethod.nearest_time):
    ref = fi.read_tum_trajectory_file(str(ref_path))
    est = fi.read_tum_trajectory_file(str(est_path))
    if t_start or t_end:
        ref.reduce_to_time_range(t_start, t_end)
    return esync.associate_trajectories(ref, est, sync_method=method, max_diff=max_diff,
                                        offset_2=offset)


# (id, evo ape options, posetools ape options); the sync options go to both.
APE_CASES = [
    ("none", {}, {}),
    ("se3", {"align": True}, {"align": "se3"}),
    ("sim3", {"align": True, "correct_scale": True}, {"align": "sim3"}),
    ("origin", {"align_origin": True}, {"align": "origin"}),
    ("se3_n100", {"align": True, "n_to_align": 100}, {"align": "se3", "align_first": 100}),
    ("sim3_n100", {"align": True, "correct_scale": True, "n_to_align": 100},
     {"align": "sim3", "align_first": 100}),
    ("se3_maxdiff0.02", {"align": True, "sync": {"max_diff": 0.02}}, {"align": "se3"}),
    ("se3_maxdiff0.005", {"align": True, "sync": {"max_diff": 0.005}}, {"align": "se3"}),
    ("se3_maxdiff0.001", {"align": True, "sync": {"max_diff": 0.001}}, {"align": "se3"}),
    ("se3_offset0.005", {"align": True, "sync": {"offset": 0.005}}, {"align": "se3"}),
    ("se3_offset-0.05", {"align": True, "sync": {"offset": -0.05, "max_diff": 0.02}},
     {"align": "se3"}),
    ("se3_offset0.1", {"align": True, "sync": {"offset": 0.1, "max_diff": 0.02}},
     {"align": "se3"}),
    ("none_full", {"pose_relation": PoseRelation.full_transformation}, {"pose_relation": "full"}),
    ("se3_full", {"align": True, "pose_relation": PoseRelation.full_transformation},
     {"align": "se3", "pose_relation": PoseRelation.full_transformation}),
    ("none_rot", {"pose_relation": PoseRelation.rotation_part}, {"pose_relation": "rot_part"}),
    ("se3_rot", {"align": True, "pose_relation": PoseRelation.rotation_part},
     {"align": "se3", "pose_relation": "rot_part"}),
    ("none_deg", {"pose_relation": PoseRelation.rotation_angle_deg}, {"pose_relation": "angle_deg"}),
    ("se3_deg", {"align": True, "pose_relation": PoseRelation.rotation_angle_deg},
     {"align": "se3", "pose_relation": "angle_deg"}),
    ("sim3_deg", {"align": True, "correct_scale": True,
                  "pose_relation": PoseRelation.rotation_angle_deg},
     {"align": "sim3", "pose_relation": PoseRelation.rotation_angle_deg}),
    ("se3_rad", {"align": True, "pose_relation": PoseRelation.rotation_angle_rad},
     {"align": "se3", "pose_relation": "angle_rad"}),
    ("none_point_distance", {"pose_relation": PoseRelation.point_distance},
     {"pose_relation": "point_distance"}),
    ("se3_proj_xy", {"align": True, "project_to_plane": Plane.XY},
     {"align": "se3", "project_to_plane": "xy"}),
    ("se3_tstart_tend", {"align": True, "sync": {"t_start": 1305031105, "t_end": 1305031115}},
     {"align": "se3"}),
    ("se3_interp_maxgap", {"align": True,
                           "sync": {"method": SyncMethod.interpolation, "max_diff": 0.02}},
     {"align": "se3", "sync": "interpolate", "max_gap": 1.0}),
]


@pytest.mark.parametrize("case", APE_CASES, ids=[c[0] for c in APE_CASES])
def test_ape_on_tum_fr1_xyz_equals_evo(fr1, case):
    _, evo_opts, ours_opts = case
    evo_opts = dict(evo_opts)
    sync = evo_opts.pop("sync", {})
    rel = evo_opts.pop("pose_relation", PoseRelation.translation_part)
    ref, est = evo_pair(fr1 / "groundtruth.txt", fr1 / "rgbdslam_drift.txt", **sync)
    theirs = evo_ape(ref, est, rel, **evo_opts)
    ours_sync = {k: v for k, v in sync.items() if k != "method"}
    ours = posetools.ape(fr1 / "groundtruth.txt", fr1 / "rgbdslam_drift.txt",
                         **ours_sync, **ours_opts)
    compare(ours, theirs)
    if "alignment_transformation_sim3" in theirs.np_arrays:
        assert_arrays(ours.np_arrays["alignment_transformation_sim3"],
                      theirs.np_arrays["alignment_transformation_sim3"], "alignment")
    else:
        assert "alignment_transformation_sim3" not in ours.np_arrays
    assert ours.info["matched"] == len(theirs.np_arrays["error_array"])
    assert ours.info["label"] == theirs.info["label"]


def test_ape_scale_only_equals_evo_and_reports_the_applied_transform(fr1):
    ref, est = evo_pair(fr1 / "groundtruth.txt", fr1 / "rgbdslam_drift.txt")
    theirs = evo_ape(ref, est, PoseRelation.translation_part, correct_scale=True)
    ours = posetools.ape(fr1 / "groundtruth.txt", fr1 / "rgbdslam_drift.txt", align="scale")
    compare(ours, theirs)
    # evo stores the whole Umeyama Sim3 but applies only its scale; posetools
    # reports what it applied: s·I and no translation (a deliberate difference).
    s = np.cbrt(np.linalg.det(theirs.np_arrays["alignment_transformation_sim3"][:3, :3]))
    assert_arrays(ours.np_arrays["alignment_transformation_sim3"], np.diag([s, s, s, 1.0]),
                  "scale-only transform")


@pytest.mark.parametrize(
    "est_file, evo_opts, align",
    [("rgbdslam.txt", {"align": True}, "se3"),
     ("orb_kf_mono.txt", {"align": True, "correct_scale": True}, "sim3")],
)
def test_ape_of_the_other_real_estimates_equals_evo(fr1, est_file, evo_opts, align):
    ref, est = evo_pair(fr1 / "groundtruth.txt", fr1 / est_file)
    theirs = evo_ape(ref, est, PoseRelation.translation_part, **evo_opts)
    ours = posetools.ape(fr1 / "groundtruth.txt", fr1 / est_file, align=align)
    compare(ours, theirs)
    assert_arrays(ours.np_arrays["alignment_transformation_sim3"],
                  theirs.np_arrays["alignment_transformation_sim3"], "alignment")


# (id, evo rpe options, posetools rpe options)
RPE_CASES = [
    ("d1f", {"delta": 1, "delta_unit": Unit.frames}, {"delta": 1, "delta_unit": "f"}),
    ("d10f", {"delta": 10, "delta_unit": Unit.frames}, {"delta": 10, "delta_unit": Unit.frames}),
    ("d10f_all", {"delta": 10, "delta_unit": Unit.frames, "all_pairs": True},
     {"delta": 10, "delta_unit": "f", "all_pairs": True}),
    ("d1m", {"delta": 1, "delta_unit": Unit.meters}, {"delta": 1, "delta_unit": "m"}),
    ("d1m_all", {"delta": 1, "delta_unit": Unit.meters, "all_pairs": True},
     {"delta": 1, "delta_unit": Unit.meters, "all_pairs": True}),
    ("d0.1m", {"delta": 0.1, "delta_unit": Unit.meters}, {"delta": 0.1, "delta_unit": "m"}),
    ("d0.1m_all", {"delta": 0.1, "delta_unit": Unit.meters, "all_pairs": True},
     {"delta": 0.1, "delta_unit": "m", "all_pairs": True}),
    ("d10deg", {"delta": 10, "delta_unit": Unit.degrees}, {"delta": 10, "delta_unit": "d"}),
    ("d1m_from_ref", {"delta": 1, "delta_unit": Unit.meters, "pairs_from_reference": True},
     {"delta": 1, "delta_unit": "m", "pairs_from_reference": True}),
    ("d1f_deg", {"delta": 1, "delta_unit": Unit.frames,
                 "pose_relation": PoseRelation.rotation_angle_deg},
     {"delta": 1, "delta_unit": "f", "pose_relation": "angle_deg"}),
    ("d1f_full", {"delta": 1, "delta_unit": Unit.frames,
                  "pose_relation": PoseRelation.full_transformation},
     {"delta": 1, "delta_unit": "f", "pose_relation": "full"}),
    ("d1f_rot", {"delta": 1, "delta_unit": Unit.frames,
                 "pose_relation": PoseRelation.rotation_part},
     {"delta": 1, "delta_unit": "f", "pose_relation": "rot_part"}),
    ("d1f_point_distance", {"delta": 1, "delta_unit": Unit.frames,
                            "pose_relation": PoseRelation.point_distance},
     {"delta": 1, "delta_unit": "f", "pose_relation": "point_distance"}),
    ("d1f_sim3", {"delta": 1, "delta_unit": Unit.frames, "align": True, "correct_scale": True},
     {"delta": 1, "delta_unit": "f", "align": "sim3"}),
]


@pytest.mark.parametrize("case", RPE_CASES, ids=[c[0] for c in RPE_CASES])
def test_rpe_on_tum_fr1_xyz_equals_evo(fr1, case):
    _, evo_opts, ours_opts = case
    evo_opts = dict(evo_opts)
    rel = evo_opts.pop("pose_relation", PoseRelation.translation_part)
    ref, est = evo_pair(fr1 / "groundtruth.txt", fr1 / "rgbdslam_drift.txt")
    theirs = evo_rpe(ref, est, rel, **evo_opts)
    ours = posetools.rpe(fr1 / "groundtruth.txt", fr1 / "rgbdslam_drift.txt", **ours_opts)
    compare(ours, theirs)
    assert ours.info["pairs"] == len(theirs.np_arrays["error_array"])


@pytest.fixture(scope="module")
def kitti_pair(kitti07, tmp_path_factory):
    """KITTI 07's first 160 ground-truth poses and an estimate made from them
    (drift, noise and a random Sim3, seed 7), as TUM and as KITTI files."""
    gt = posetools.read(kitti07 / "groundtruth.txt")
    t, xyz, q = perturbed(gt.timestamps, gt.positions_xyz, gt.orientations_quat_wxyz, seed=7,
                          drift=0.8, noise=0.05)
    d = tmp_path_factory.mktemp("kitti")
    est = posetools.Trajectory(t, xyz, q)
    write_tum(d / "est.txt", t, xyz, q)
    posetools.write(gt, d / "gt_kitti.txt", "kitti")
    posetools.write(est, d / "est_kitti.txt", "kitti")
    return kitti07 / "groundtruth.txt", d / "est.txt", d / "gt_kitti.txt", d / "est_kitti.txt"


@pytest.mark.parametrize("align", ["se3", "sim3"])
def test_ape_on_kitti07_equals_evo(kitti_pair, align):
    gt, est, _, _ = kitti_pair
    ref, e = evo_pair(gt, est)
    theirs = evo_ape(ref, e, PoseRelation.translation_part, align=True,
                     correct_scale=align == "sim3")
    ours = posetools.ape(gt, est, align=align)
    compare(ours, theirs)
    assert_arrays(ours.np_arrays["alignment_transformation_sim3"],
                  theirs.np_arrays["alignment_transformation_sim3"], "alignment")
    assert ours.info["matched"] == 160


def test_kitti_files_equal_evo_kitti_reader(kitti_pair):
    # KITTI pose files have no stamps: evo compares pose k with pose k, posetools
    # gives time = frame index, which associates the same pairs.
    _, _, gtk, estk = kitti_pair
    ref = fi.read_kitti_poses_file(str(gtk))
    est = fi.read_kitti_poses_file(str(estk))
    theirs = evo_ape(ref, est, PoseRelation.full_transformation, align=True, correct_scale=True)
    ours = posetools.ape(gtk, estk, align="sim3", pose_relation="full")
    compare(ours, theirs, arrays=("error_array",))
    tr = posetools.read(gtk)
    assert tr.format == "kitti"
    assert_arrays(tr.poses_se3, np.array(ref.poses_se3), "KITTI poses")


def test_rpe_on_kitti07_in_metres_equals_evo(kitti_pair):
    gt, est, _, _ = kitti_pair
    ref, e = evo_pair(gt, est)
    theirs = evo_rpe(ref, e, PoseRelation.rotation_angle_deg, delta=10, delta_unit=Unit.meters,
                     align=True, correct_scale=True)
    ours = posetools.rpe(gt, est, delta=10, delta_unit="m", align="sim3",
                         pose_relation="angle_deg")
    compare(ours, theirs)


def test_euroc_csv_equals_evo_reader_and_ape(tmp_path):
    # A EuRoC state_groundtruth_estimate0/data.csv-like file (17 columns, ns stamps), seed 3.
    rng = np.random.default_rng(3)
    n = 900
    ns = 1403636579758555392 + np.cumsum(rng.integers(4_900_000, 5_100_000, size=n))
    s = np.arange(n) * 0.005
    xyz = np.column_stack([np.sin(s), np.cos(0.7 * s), 0.3 * s])
    q = np.column_stack([np.cos(s / 3), np.sin(s / 3) * 0.6, np.sin(s / 3) * 0.8, np.zeros(n)])
    rest = rng.normal(size=(n, 9))
    path = tmp_path / "data.csv"
    with open(path, "w") as f:
        f.write("#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], "
                "q_RS_y [], q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], "
                "b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], "
                "b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]\n")
        for i in range(n):
            vals = ",".join(f"{v:.9f}" for v in (*xyz[i], *q[i], *rest[i]))
            f.write(f"{ns[i]},{vals}\n")
    ours = posetools.read(path)
    theirs = fi.read_euroc_csv_trajectory(str(path))
    assert ours.format == "euroc"
    assert_arrays(ours.timestamps, theirs.timestamps, "stamps")
    assert_arrays(ours.positions_xyz, theirs.positions_xyz, "positions")
    assert_arrays(ours.orientations_quat_wxyz, theirs.orientations_quat_wxyz, "orientations")
    t, pe, qe = perturbed(ours.timestamps[::3], ours.positions_xyz[::3],
                          ours.orientations_quat_wxyz[::3], seed=4)
    write_tum(tmp_path / "est.txt", t + 0.0004, pe, qe)
    ref = copy.deepcopy(theirs)
    e = fi.read_tum_trajectory_file(str(tmp_path / "est.txt"))
    ref, e = esync.associate_trajectories(ref, e, max_diff=0.01)
    evo_res = evo_ape(ref, e, PoseRelation.translation_part, align=True, correct_scale=True)
    res = posetools.ape(path, tmp_path / "est.txt", align="sim3")
    compare(res, evo_res)


def test_generated_pair_with_jitter_sync_and_ape_equal_evo(tmp_path):
    # 100 Hz ground truth, a 30 Hz estimate with timing jitter and a few dropped
    # poses: several estimate poses may share a ground-truth pose (evo's rule).
    rng = np.random.default_rng(11)
    n = 6000
    tg = 1000.0 + np.arange(n) * 0.01
    s = tg - tg[0]
    xyz = np.column_stack([np.sin(0.5 * s), np.cos(0.3 * s), 0.05 * s])
    q = np.column_stack([np.cos(s / 8), np.zeros(n), np.zeros(n), np.sin(s / 8)])
    write_tum(tmp_path / "gt.txt", tg, xyz, q)
    te = np.sort(1000.0 + rng.uniform(0, 59.9, size=1700))
    te = te[rng.random(te.size) > 0.05]
    idx = np.clip(np.round((te - 1000.0) / 0.01).astype(int), 0, n - 1)
    t, pe, qe = perturbed(te, xyz[idx], q[idx], seed=12)
    write_tum(tmp_path / "est.txt", t, pe, qe)
    ref = fi.read_tum_trajectory_file(str(tmp_path / "gt.txt"))
    est = fi.read_tum_trajectory_file(str(tmp_path / "est.txt"))
    eref, eest = esync.associate_trajectories(ref, est, max_diff=0.004, offset_2=0.001)
    r, e = posetools.sync(tmp_path / "gt.txt", tmp_path / "est.txt", max_diff=0.004, offset=0.001)
    assert len(r) == eref.num_poses
    assert_arrays(r.timestamps, eref.timestamps, "synced reference stamps")
    assert_arrays(e.timestamps, eest.timestamps, "synced estimate stamps")
    assert_arrays(r.positions_xyz, eref.positions_xyz, "synced reference positions")
    theirs = evo_ape(eref, eest, PoseRelation.translation_part, align=True)
    ours = posetools.ape(tmp_path / "gt.txt", tmp_path / "est.txt", align="se3",
                         max_diff=0.004, offset=0.001)
    compare(ours, theirs)


def test_arrays_and_evo_trajectories_give_the_numbers_of_the_files(fr1):
    from_files = posetools.ape(fr1 / "groundtruth.txt", fr1 / "rgbdslam_drift.txt", align="sim3")
    gt = fi.read_tum_trajectory_file(str(fr1 / "groundtruth.txt"))
    est = fi.read_tum_trajectory_file(str(fr1 / "rgbdslam_drift.txt"))
    mine = posetools.read(fr1 / "rgbdslam_drift.txt")
    tum_rows = np.loadtxt(fr1 / "rgbdslam_drift.txt")
    for ref_in, est_in in [
        (gt, est),                                              # evo PoseTrajectory3D
        (posetools.read(fr1 / "groundtruth.txt"), mine),        # posetools.Trajectory
        (np.loadtxt(fr1 / "groundtruth.txt"), tum_rows),        # (n, 8) TUM rows
        ((gt.timestamps, gt.positions_xyz, gt.orientations_quat_wxyz),
         (mine.timestamps, mine.positions_xyz, mine.orientations_quat_wxyz)),
    ]:
        r = posetools.ape(ref_in, est_in, align="sim3")
        for k in STATS:
            assert r.stats[k] == from_files.stats[k], k
        assert np.array_equal(r.np_arrays["error_array"], from_files.np_arrays["error_array"])


def test_the_readme_example_runs(fr1, tmp_path, monkeypatch, capsys):
    # The README's Python block, run as written, on fr1/xyz (the drifting estimate).
    from conftest import REPO

    text = (REPO / "README.md").read_text()
    section = text[text.index("## posetools for Python"):]
    code = section[section.index("```python\n") + 10: section.index("```\n", section.index("```python"))]
    assert len(code.strip().splitlines()) == 5, code
    (tmp_path / "groundtruth.txt").write_bytes((fr1 / "groundtruth.txt").read_bytes())
    (tmp_path / "estimate.txt").write_bytes((fr1 / "rgbdslam_drift.txt").read_bytes())
    monkeypatch.chdir(tmp_path)
    scope = {}
    exec(compile(code, "README.md", "exec"), scope)
    r, rpe = scope["r"], scope["rpe"]
    # REFERENCE: evo_ape tum groundtruth.txt rgbdslam_drift.txt -a → 785 pairs, rmse 0.013470119.
    assert abs(r.stats["rmse"] - 0.013470119) < 1e-9
    assert r.np_arrays["error_array"].shape == (785,)
    assert "with SE(3) Umeyama alignment" in r.info["title"]
    out = capsys.readouterr().out
    assert out.startswith(f"{r.stats['rmse']} (785,)\n")
    assert "      rmse\t0.013470" in out and f"{rpe.stats['median']}" in out


def test_an_evo_call_runs_with_only_the_module_changed(fr1):
    # evo's main_ape/main_rpe call, word for word, on evo's synchronised trajectories.
    ref, est = evo_pair(fr1 / "groundtruth.txt", fr1 / "rgbdslam_drift.txt")
    for fn, kwargs in (
        (("ape", evo_ape), {}),
        (("rpe", evo_rpe), {"delta": 1, "delta_unit": Unit.meters, "rel_delta_tol": 0.1}),
    ):
        name, evo_fn = fn
        theirs = evo_fn(copy.deepcopy(ref), copy.deepcopy(est), PoseRelation.translation_part,
                        align=True, correct_scale=True, n_to_align=100, **kwargs)
        ours = getattr(posetools, name)(ref, est, PoseRelation.translation_part,
                                        align=True, correct_scale=True, n_to_align=100, **kwargs)
        compare(ours, theirs)

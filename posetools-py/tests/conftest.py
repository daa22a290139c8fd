"""Fixtures of the posetools wheel's tests (run by the workspace test tests/python.rs,
or by hand: `pytest posetools-py/tests` in a venv with the wheel, evo 1.38.1 and pytest).

Real inputs come from the shared data folder beside the checkout
(POSETOOLS_TEST_DATA or EVALCTL_SHARED_DATA override it); generated ones from fixed seeds.
"""

import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parents[1]


def _data_dir() -> pathlib.Path:
    for var in ("POSETOOLS_TEST_DATA", "EVALCTL_SHARED_DATA"):
        if os.environ.get(var):
            return pathlib.Path(os.environ[var])
    return REPO.parent / "shared" / "data"


DATA = _data_dir()


@pytest.fixture(scope="session")
def fr1():
    d = DATA / "tum_fr1_xyz"
    if not (d / "groundtruth.txt").is_file():
        pytest.fail(f"the TUM fr1/xyz fixture is missing: {d}")
    return d


@pytest.fixture(scope="session")
def kitti07():
    d = DATA / "kitti07_first160"
    if not (d / "groundtruth.txt").is_file():
        pytest.fail(f"the KITTI 07 fixture is missing: {d}")
    return d


@pytest.fixture(scope="session")
def evalctl():
    """The evalctl binary of the same build (EVALCTL_BIN), for CLI parity; else skip."""
    b = os.environ.get("EVALCTL_BIN")
    if not b:
        pytest.skip("EVALCTL_BIN is not set (tests/python.rs sets it)")
    return b


@pytest.fixture(scope="session")
def bags(tmp_path_factory, fr1):
    """The recordings of tests/support/make_bags.py (rosbags, mcap: the test venv's)."""
    pytest.importorskip("rosbags")
    out = tmp_path_factory.mktemp("bags")
    subprocess.run(
        [
            sys.executable,
            str(REPO / "tests" / "support" / "make_bags.py"),
            str(fr1 / "groundtruth.txt"),
            str(fr1 / "rgbdslam_drift.txt"),
            str(out),
        ],
        check=True,
    )
    return out


def random_rotation(rng, angle_max):
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    a = rng.uniform(-angle_max, angle_max)
    return np.concatenate(([np.cos(a / 2)], np.sin(a / 2) * axis))


def quat_mul(a, b):
    """Hamilton products of (…, 4) w x y z arrays."""
    w1, x1, y1, z1 = np.moveaxis(a, -1, 0)
    w2, x2, y2, z2 = np.moveaxis(b, -1, 0)
    return np.stack(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ],
        axis=-1,
    )


def quat_rotate(q, v):
    """Rotate (n, 3) vectors by one w x y z quaternion."""
    w, u = q[0], q[1:]
    t = 2 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def perturbed(t, xyz, q, seed, drift=0.02, noise=0.003, rot_noise=0.004, sim=(0.8, 1.3)):
    """An 'estimate' of a ground truth: random-walk drift, noise, then a random Sim3
    (rotation, translation, scale `sim`[0]..`sim`[1]) — fixed by `seed`."""
    rng = np.random.default_rng(seed)
    n = len(t)
    walk = np.cumsum(rng.normal(scale=drift / np.sqrt(max(n, 1)), size=(n, 3)), axis=0)
    p = xyz + walk + rng.normal(scale=noise, size=(n, 3))
    dq = np.array([random_rotation(rng, rot_noise) for _ in range(n)])
    qq = quat_mul(q, dq)
    r = random_rotation(rng, np.pi)
    s = rng.uniform(*sim)
    trans = rng.normal(scale=2.0, size=3)
    p = s * quat_rotate(r, p) + trans
    qq = quat_mul(np.broadcast_to(r, qq.shape), qq)
    qq /= np.linalg.norm(qq, axis=1, keepdims=True)
    return t.copy(), p, qq


def write_tum(path, t, xyz, q_wxyz):
    rows = np.column_stack([t, xyz, q_wxyz[:, 1:], q_wxyz[:, :1]])
    np.savetxt(path, rows, fmt="%.9f")
    return path

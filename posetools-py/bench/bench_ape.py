"""posetools.ape beside evo 1.38.1's main_ape, in one Python process, on 1 M poses.

Usage (a venv with evo==1.38.1 and the posetools wheel, a release build):
    maturin build --release -m posetools-py/Cargo.toml && pip install target/wheels/posetools-*.whl
    python posetools-py/bench/bench_ape.py [--poses 1000000] [--dir target/bench-python] [--runs 3]

Writes a 100 Hz ground truth and an estimate (a Sim3-transformed, noisy copy
with stamps 2 ms later; numpy seed 42) as TUM files once, then times, best of
--runs for posetools and one run of evo (it takes tens of seconds):
  files:  the whole evaluation from the two paths (read, associate, Sim3 align, APE);
  memory: from trajectories already in memory (evo PoseTrajectory3D objects).
Prints a Markdown table with the ratio. Not run in CI.
"""

import argparse
import copy
import os
import platform
import time

import numpy as np


def make_pair(d, n):
    os.makedirs(d, exist_ok=True)
    gt_p, est_p = os.path.join(d, f"gt_{n}.txt"), os.path.join(d, f"est_{n}.txt")
    if os.path.exists(gt_p) and os.path.exists(est_p):
        return gt_p, est_p
    rng = np.random.default_rng(42)
    t = 1.3e9 + np.arange(n) * 0.01
    s = np.arange(n) * 0.01
    xyz = np.column_stack([np.sin(0.05 * s) * 10, np.cos(0.03 * s) * 8, 0.001 * s])
    half = 0.5 * (0.02 * s)
    q = np.column_stack([np.cos(half), np.zeros(n), np.zeros(n), np.sin(half)])
    np.savetxt(gt_p, np.column_stack([t, xyz, q[:, 1:], q[:, :1]]), fmt="%.6f")
    a = 0.7
    r = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    pe = 1.2 * xyz @ r.T + [1.0, -2.0, 0.5] + rng.normal(scale=0.01, size=(n, 3))
    qa = np.array([np.cos(a / 2), 0, 0, np.sin(a / 2)])
    w1, x1, y1, z1 = qa
    w2, x2, y2, z2 = q.T
    qe = np.column_stack([
        w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
        w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
        w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
        w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
    ])
    np.savetxt(est_p, np.column_stack([t + 0.002, pe, qe[:, 1:], qe[:, :1]]), fmt="%.6f")
    return gt_p, est_p


def best(runs, f):
    out, times = None, []
    for _ in range(runs):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return min(times), out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--poses", type=int, default=1_000_000)
    ap.add_argument("--dir", default="target/bench-python")
    ap.add_argument("--runs", type=int, default=3)
    a = ap.parse_args()

    import posetools
    from evo.core import sync
    from evo.core.metrics import PoseRelation
    from evo.main_ape import ape as evo_ape
    from evo.tools import file_interface

    gt_p, est_p = make_pair(a.dir, a.poses)

    def evo_files():
        ref = file_interface.read_tum_trajectory_file(gt_p)
        est = file_interface.read_tum_trajectory_file(est_p)
        ref, est = sync.associate_trajectories(ref, est, max_diff=0.01)
        return evo_ape(ref, est, PoseRelation.translation_part, align=True, correct_scale=True)

    def ours_files():
        return posetools.ape(gt_p, est_p, align="sim3")

    t_ours, r_ours = best(a.runs, ours_files)
    t0 = time.perf_counter()
    r_evo = evo_files()
    t_evo = time.perf_counter() - t0

    ref0 = file_interface.read_tum_trajectory_file(gt_p)
    est0 = file_interface.read_tum_trajectory_file(est_p)

    def evo_memory():
        ref, est = sync.associate_trajectories(copy.deepcopy(ref0), copy.deepcopy(est0),
                                               max_diff=0.01)
        return evo_ape(ref, est, PoseRelation.translation_part, align=True, correct_scale=True)

    t_ours_mem, r_mem = best(a.runs, lambda: posetools.ape(ref0, est0, align="sim3"))
    # deepcopy is evo's own cost here too (its align mutates the trajectories): timed apart.
    t0 = time.perf_counter()
    copy.deepcopy(ref0), copy.deepcopy(est0)
    t_copy = time.perf_counter() - t0
    t0 = time.perf_counter()
    r_evo_mem = evo_memory()
    t_evo_mem = time.perf_counter() - t0 - t_copy

    for k in ("rmse", "mean", "median", "std", "min", "max", "sse"):
        for mine, theirs in ((r_ours, r_evo), (r_mem, r_evo_mem)):
            d = abs(mine.stats[k] - theirs.stats[k])
            assert d <= 1e-9 * max(1.0, abs(theirs.stats[k])), (k, mine.stats[k], theirs.stats[k])

    print(f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, {platform.node()}, "
          f"{platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, "
          f"Python {platform.python_version()}, posetools {posetools.__version__}")
    print(f"rmse {r_ours.stats['rmse']:.9f} (evo {r_evo.stats['rmse']:.9f}), "
          f"{r_ours.info['matched']} pairs")
    print()
    print("| case (1 M poses, ape sim3) | posetools (best of "
          f"{a.runs}) | evo 1.38.1 main_ape | ratio |")
    print("|---|---|---|---|")
    print(f"| from the two files (read, sync, align, APE) | {t_ours:.3f} s | {t_evo:.2f} s "
          f"| {t_evo / t_ours:.0f}× |")
    print(f"| from trajectories in memory (sync, align, APE) | {t_ours_mem:.3f} s "
          f"| {t_evo_mem:.2f} s | {t_evo_mem / t_ours_mem:.0f}× |")


if __name__ == "__main__":
    main()

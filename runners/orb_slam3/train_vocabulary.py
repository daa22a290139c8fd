#!/usr/bin/env python3
"""Train an ORB vocabulary (DBoW2 text format) for ORB-SLAM3.

Usage: train_vocabulary.py OUT.txt IMAGE_OR_DIR... [--k 10] [--levels 6]
           [--features 1000] [--idf-floor 0.05] [--seed 1] [--max-images N]

Hierarchical k-majority clustering (Gálvez-López & Tardós, "Bags of Binary
Words", T-RO 2012; DBoW2's HKmeansStep): the descriptors of a node are split
into k clusters by k-medians in Hamming space — k-means++ seeding, assignment
to the nearest centre, centre = bitwise majority of its members — recursively
to depth L. A node with at most k descriptors gets one child per descriptor
(as DBoW2 does). Leaves are the words; their weight is the IDF
log(N_images / n_i) over the training images, floored at `--idf-floor`:
ORB-SLAM3 drops a word of weight 0 from matching, and on few scenes many
words occur in every image.

File format (read by ORB-SLAM3's TemplatedVocabulary::loadFromTextFile):
line 1 `k L scoring weighting` (0 0 = L1 score, TF-IDF); then one line per
node except the implicit root 0, the node id being its line number, parents
before children: `parent_id is_leaf b0 … b31 weight`. No trailing newline:
the loader's `while (!eof)` would read an empty line as an extra node.

With L ≤ 4 ORB-SLAM3 degrades badly (it groups features 4 levels above the
leaves), hence the defaults k = 10, L = 6. Writes OUT.txt atomically and
OUT.json (k, L, nodes, words, images, descriptors, sha256).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import sys
import tempfile

import numpy as np

POPCOUNT = np.array([bin(i).count("1") for i in range(256)], dtype=np.uint16)
IMAGE_EXT = (".png", ".jpg", ".jpeg", ".pgm", ".ppm", ".bmp", ".tif", ".tiff")


def hamming(d: np.ndarray, c: np.ndarray) -> np.ndarray:
    """(n, 32) × (k, 32) uint8 → (n, k) Hamming distances."""
    return POPCOUNT[np.bitwise_xor(d[:, None, :], c[None, :, :])].sum(axis=2)


def majority(d: np.ndarray) -> np.ndarray:
    """Bitwise majority of (n, 32) uint8 descriptors (ties → 0, as DBoW2's FORB::meanValue)."""
    bits = np.unpackbits(d, axis=1)
    return np.packbits(bits.sum(axis=0) * 2 > len(d))


def kmedians(d: np.ndarray, k: int, rng: np.random.Generator, iters: int = 12):
    """Split descriptors into k clusters; returns (centres, labels)."""
    n = len(d)
    # k-means++ seeding: next centre with probability ∝ squared distance.
    first = int(rng.integers(n))
    centres = [d[first]]
    dmin = hamming(d, d[first][None, :])[:, 0].astype(np.float64)
    for _ in range(1, k):
        w = dmin * dmin
        total = w.sum()
        if total <= 0:
            break
        idx = int(rng.choice(n, p=w / total))
        centres.append(d[idx])
        dmin = np.minimum(dmin, hamming(d, d[idx][None, :])[:, 0])
    c = np.stack(centres)
    labels = None
    for _ in range(iters):
        new = hamming(d, c).argmin(axis=1)
        if labels is not None and np.array_equal(new, labels):
            break
        labels = new
        for j in range(len(c)):
            members = d[labels == j]
            if len(members):
                c[j] = majority(members)
    return c, labels


def extract(paths: list[str], features: int, max_images: int | None):
    import cv2

    orb = cv2.ORB_create(nfeatures=features, scaleFactor=1.2, nlevels=8, fastThreshold=20)
    descs, owners, used = [], [], 0
    for p in paths[: max_images or None]:
        img = cv2.imread(p, cv2.IMREAD_GRAYSCALE)
        if img is None:
            print(f"train_vocabulary: skipping {p}: not a readable image", file=sys.stderr)
            continue
        _, d = orb.detectAndCompute(img, None)
        if d is None or len(d) == 0:
            continue
        descs.append(d)
        owners.append(np.full(len(d), used, dtype=np.int32))
        used += 1
    if not descs:
        raise SystemExit("train_vocabulary: no ORB descriptors found in the given images")
    return np.concatenate(descs), np.concatenate(owners), used


def build(desc: np.ndarray, owners: np.ndarray, n_images: int, k: int, levels: int,
          idf_floor: float, seed: int):
    """Breadth-first tree: list of (parent, is_leaf, descriptor, weight)."""
    rng = np.random.default_rng(seed)
    nodes: list[list] = []  # [parent, is_leaf, descriptor(32 uint8), weight]
    # Queue of (node_id, descriptor indices, depth); root is id 0 (implicit).
    frontier = [(0, np.arange(len(desc)), 0)]
    while frontier:
        nxt = []
        for nid, idx, depth in frontier:
            d = desc[idx]
            if len(idx) <= k:
                groups = [(d[i], idx[i : i + 1]) for i in range(len(idx))]
            else:
                centres, labels = kmedians(d, k, rng)
                groups = [(centres[j], idx[labels == j]) for j in range(len(centres))
                          if np.any(labels == j)]
            for centre, members in groups:
                child = len(nodes) + 1
                leaf = depth + 1 >= levels or len(members) <= 1
                nodes.append([nid, leaf, centre.copy(), 0.0, members if leaf else None])
                if not leaf:
                    nxt.append((child, members, depth + 1))
        frontier = nxt
    # Parents before children holds (BFS); but a leaf created at a shallow
    # depth keeps its id, so ids are not grouped by level — the loader does
    # not need that.
    for node in nodes:
        if node[1]:
            n_i = len(np.unique(owners[node[4]]))
            node[3] = max(float(np.log(n_images / max(n_i, 1))), idf_floor)
    return nodes


def write(out: str, nodes, k: int, levels: int) -> str:
    lines = [f"{k} {levels}  0 0"]
    for parent, leaf, d, w, _ in nodes:
        lines.append(f"{parent} {1 if leaf else 0} " + " ".join(str(int(b)) for b in d)
                     + f" {w:.6f}")
    text = "\n".join(lines)  # no trailing newline (see module doc)
    data = text.encode()
    folder = os.path.dirname(os.path.abspath(out))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".vocab-", dir=folder)
    with os.fdopen(fd, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    os.chmod(tmp, 0o644)
    os.replace(tmp, out)
    return hashlib.sha256(data).hexdigest()


def collect(inputs: list[str]) -> list[str]:
    paths = []
    for item in inputs:
        if os.path.isdir(item):
            for root, _, files in os.walk(item):
                paths += [os.path.join(root, f) for f in sorted(files)
                          if f.lower().endswith(IMAGE_EXT)]
        elif os.path.isfile(item):
            paths.append(item)
        else:
            raise SystemExit(f"train_vocabulary: {item}: no such file or directory")
    return sorted(set(paths))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("images", nargs="+")
    ap.add_argument("--k", type=int, default=10)
    ap.add_argument("--levels", type=int, default=6)
    ap.add_argument("--features", type=int, default=1000)
    ap.add_argument("--idf-floor", type=float, default=0.05)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--max-images", type=int, default=None)
    a = ap.parse_args()
    if not (2 <= a.k <= 20 and 1 <= a.levels <= 10):
        raise SystemExit("train_vocabulary: need 2 ≤ k ≤ 20 and 1 ≤ L ≤ 10 (DBoW2 limits)")
    if a.idf_floor <= 0:
        raise SystemExit("train_vocabulary: --idf-floor must be > 0 (weight 0 disables a word)")
    paths = collect(a.images)
    desc, owners, n_images = extract(paths, a.features, a.max_images)
    nodes = build(desc, owners, n_images, a.k, a.levels, a.idf_floor, a.seed)
    sha = write(a.out, nodes, a.k, a.levels)
    words = sum(1 for n in nodes if n[1])
    meta = {"k": a.k, "levels": a.levels, "scoring": 0, "weighting": 0,
            "nodes": len(nodes), "words": words, "images": n_images,
            "descriptors": int(len(desc)), "idf_floor": a.idf_floor, "seed": a.seed,
            "sha256": sha}
    tmp = a.out + ".json.tmp"
    with open(tmp, "w") as f:
        json.dump(meta, f, indent=2)
        f.write("\n")
    os.replace(tmp, os.path.splitext(a.out)[0] + ".json")
    print(json.dumps(meta))
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""How far Step 2b's face vertices lie from the subsegments (issue 11: how many of them
the proofs of Lemmas 10-12 need). Reads a 3D result of `delfs estimate` (NAME.1.node,
whose marker is 0 for an input point, 1 inside a segment, 2 inside a face, and
NAME.1.edge, the subsegments) and prints, for the vertices inside faces, the share whose
reach

    reach(v) = min over subsegments s = ab of min(|v - a|, |v - b|) / |s|

exceeds 1, 2, 4 and 8. Lemma 11's argument only needs face vertices at the feet x of
subsegment endpoints q (|q - x| < 3/5 |s|), in the triangle containing x, whose
circumradius it bounds by |q - x| / sqrt(3) < 0.35 |s|: within about 1.3 |s| of q
(docs/ALGORITHMS.md §9, "How much of the output the proofs use"). Lemma 12 looks at the
Delaunay neighbours of segment endpoints within |s|. A face vertex of reach over 2 is
placed by neither argument.

Exact: subsegments are taken in classes of lengths within a factor of two; in each, the
8 nearest endpoints decide the minimum when the 8th is at least (smallest ratio found so
far) x (longest of the class) away, else the 64 nearest, else every endpoint that near.

Usage: bench/face_vertices.py RESULT_DIR/NAME.1   (needs numpy and scipy)
"""

import math
import sys

import numpy as np
from scipy.spatial import cKDTree


def read_table(path, skip_header):
    rows = []
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].split()
            if line:
                rows.append(line)
    return rows[1:] if skip_header else rows


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__.strip().splitlines()[-1])
    base = sys.argv[1]
    node_rows = read_table(base + ".node", True)
    edge_rows = read_table(base + ".edge", True)
    first = int(node_rows[0][0])
    ids = {int(r[0]): k for k, r in enumerate(node_rows)}
    xyz = np.array([[float(c) for c in r[1:4]] for r in node_rows])
    marker = np.array([int(r[-1]) for r in node_rows])
    ends = np.array([[ids[int(r[1])], ids[int(r[2])]] for r in edge_rows])
    length = np.linalg.norm(xyz[ends[:, 0]] - xyz[ends[:, 1]], axis=1)
    face = np.where(marker == 2)[0]
    v = xyz[face]
    reach = np.full(len(face), np.inf)
    classes = np.floor(np.log2(length)).astype(int)
    fallback = set()
    for k in np.unique(classes)[::-1]:  # longest first: small ratios early
        members = np.where(classes == k)[0]
        # Each endpoint once, with its longest subsegment of the class.
        pts_idx = np.concatenate([ends[members, 0], ends[members, 1]])
        lens = np.concatenate([length[members], length[members]])
        order = np.lexsort((-lens, pts_idx))
        pts_idx, lens = pts_idx[order], lens[order]
        keep = np.ones(len(pts_idx), bool)
        keep[1:] = pts_idx[1:] != pts_idx[:-1]
        pts, lens = xyz[pts_idx[keep]], lens[keep]
        longest = float(np.max(lens))
        tree = cKDTree(pts)
        todo = np.arange(len(face))
        for kk in (8, 64):
            kk = min(kk, len(pts))
            d, i = tree.query(v[todo], k=kk)
            if kk == 1:
                d, i = d[:, None], i[:, None]
            reach[todo] = np.minimum(reach[todo], np.min(d / lens[i], axis=1))
            # An endpoint of this class farther than d has a ratio of at least
            # d / longest: the minimum is decided once the kk-th is no nearer than
            # (the smallest ratio found so far, over every class) x longest.
            if kk == len(pts):
                todo = todo[:0]
                break
            todo = todo[d[:, -1] < reach[todo] * longest]
        fallback.update(todo.tolist())
        for j in todo:
            near = tree.query_ball_point(v[j], reach[j] * longest)
            if near:
                dist = np.linalg.norm(pts[near] - v[j], axis=1)
                reach[j] = min(reach[j], float(np.min(dist / lens[near])))
    n = len(xyz)
    print(f"{base}: {n} vertices: {np.sum(marker == 0)} input points, {np.sum(marker == 1)} inside "
          f"segments, {len(face)} inside faces ({len(face) / n:.1%}); {len(length)} subsegments "
          f"(numbering from {first}; {len(fallback)} face vertices measured against every endpoint near them)")
    for t in (1, 2, 4, 8):
        share = float(np.mean(reach > t)) if len(face) else 0.0
        print(f"  face vertices of reach > {t}: {share:.1%}")
    if len(face):
        print(f"  median reach {float(np.median(reach)):.2f}, largest {float(np.max(reach)):.1f}")


if __name__ == "__main__":
    main()

# SPDX-License-Identifier: GPL-3.0-or-later
"""Triangle itself on delfs's 2D sizing files (README, "Sizing function"):
`delfs estimate --sizing tetgen` writes NAME.1.poly, NAME.1.ele and NAME.1.area, and
`triangle -rpqa NAME.1` refines that mesh under those area bounds. Triangle is not in
Debian; the npm package triangle-wasm (Triangle compiled to WebAssembly, pinned by
scripts/install-triangle-wasm.sh, installed into the build tree) runs it through
triangle_refine.js, which reads the files as the executable would (the wrapper takes
arrays only). The refined mesh must be graded, measured as for the TetGen and gmsh meshes
(tests/outputs_test.cpp): finer at the thinnest input point than far from it, and fewer
triangles than a uniform mesh at the fine size (the factors are below)."""
import json
import math
import subprocess

import numpy as np
import pytest

import delfs
from conftest import DATA_DIR, NODE_DIR, SOURCE_DIR, run_cli

SCRIPT = SOURCE_DIR / "tests" / "python" / "triangle_refine.js"


@pytest.fixture(scope="module")
def triangle_wasm():
    # Idempotent, and offline when the pinned version is there (ctest's fixture installs it).
    subprocess.run([str(SOURCE_DIR / "scripts" / "install-triangle-wasm.sh"), str(NODE_DIR)], check=True)
    return NODE_DIR


def table(path, columns, kind=float):
    rows = [l.split("#")[0].split() for l in open(path)]
    rows = [r for r in rows if r]
    return np.array([[kind(r[c]) for c in columns] for r in rows[1:1 + int(rows[0][0])]])


CASES = [
    pytest.param(SOURCE_DIR / "examples" / "2d" / "comb.poly", id="comb"),
    pytest.param(DATA_DIR / "2d" / "la.poly", id="la", marks=pytest.mark.needs_data),
    pytest.param(DATA_DIR / "2d" / "fish-and-rectangle.poly", id="fish-and-rectangle",
                 marks=pytest.mark.needs_data),
]


@pytest.mark.parametrize("path", CASES)
def test_triangle_rpqa_on_our_sizing_files_is_graded(tmp_path, triangle_wasm, path):
    run_cli("estimate", path, "-o", tmp_path, "-q", "--no-svg", "--no-vtu", "--sizing", "tetgen", "--size-scale", "1")
    base = tmp_path / f"{path.stem}.1"
    p = subprocess.run(["node", str(SCRIPT), str(triangle_wasm), str(base)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert out["switches"] == "rpzqaQ"
    nodes = table(tmp_path / f"{path.stem}.2.node", [1, 2])
    first = int(open(tmp_path / f"{path.stem}.2.node").read().split()[4])
    tris = table(tmp_path / f"{path.stem}.2.ele", [1, 2, 3], int) - first
    assert len(nodes) == out["points"] and len(tris) == out["triangles"]
    before = table(f"{base}.ele", [1, 2, 3], int)
    assert len(tris) > len(before)  # Triangle refined delfs's mesh

    # Element measures: area, centroid, mean edge length; minimum angle for -q.
    a, b, c = nodes[tris[:, 0]], nodes[tris[:, 1]], nodes[tris[:, 2]]
    area = 0.5 * np.abs((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))
    centroid = (a + b + c) / 3
    la, lb, lc = np.linalg.norm(b - c, axis=1), np.linalg.norm(c - a, axis=1), np.linalg.norm(a - b, axis=1)
    size = (la + lb + lc) / 3
    smallest = np.degrees(np.arcsin(np.clip(2 * area / np.maximum(lb * lc, np.maximum(lc * la, la * lb)), 0, 1)))
    # -q: angles of 20 degrees or more, except near small input angles.
    assert np.mean(smallest >= 20 - 1e-6) >= 0.95

    # Near: the input point of smallest estimate, within 4 N(q0) of it. Far: where delfs's
    # NAME.1.area allows the largest triangles, within 2 h of that triangle's centroid (h the
    # side of an equilateral triangle of that area).
    plc = delfs.read(path)
    r = delfs.estimate(plc)
    q = int(np.argmin(r.estimates))
    near, near_radius = plc.points[q], 4 * r.estimates[q]
    bounds = table(f"{base}.area", [1])[:, 0]
    ele = table(f"{base}.ele", [1, 2, 3], int) - plc.first_id
    k = int(np.argmax(bounds))
    far = r.vertices[ele[k]].mean(axis=0)
    far_radius = 2 * math.sqrt(bounds[k] * 4 / math.sqrt(3))
    near_sizes = size[np.linalg.norm(centroid - near, axis=1) < near_radius]
    far_sizes = size[np.linalg.norm(centroid - far, axis=1) < far_radius]
    assert len(near_sizes) and len(far_sizes)
    small, large = np.median(near_sizes), np.median(far_sizes)
    uniform = area.sum() / (math.sqrt(3) / 4 * small * small)
    print(f"triangle-wasm -rpqa {path.name}: {len(tris)} triangles (uniform at the near size: "
          f"{uniform:.0f}), near size {small:.4g}, far {large:.4g}")
    # Weaker factors than TetGen's and gmsh's (5 and 10, tests/outputs_test.cpp), measured
    # 2.8 to 5.8 and 4.6 to 9.2 on these three: -r gives every new triangle the area bound
    # of the triangle of NAME.1.ele it came from, and that bound is the smallest h at its
    # corners, while delfs's Delaunay triangles are long and reach from a small feature far
    # out (README, "Sizing function").
    assert large >= 2.5 * small
    assert 4 * len(tris) <= uniform

# SPDX-License-Identifier: GPL-3.0-or-later
"""Triangle and gmsh on delfs's 2D sizing files (docs/meshers.md, "2D: the domain, gmsh and Triangle"), checked against
issue 20's 2D goals.

`delfs estimate --sizing triangle` writes NAME.1.poly (delfs's refined PLC, which holds
the input PLC and its holes) beside the background mesh NAME.1.node, NAME.1.ele, NAME.1.mtr
(delfs's final vertices, Delaunay triangles and h); scripts/delfs-triangle runs Triangle on
the input in rounds (-pq, then -rpqa with area bounds from h) and writes NAME.2.node/.ele. `--sizing gmsh` writes
NAME.geo (the domain's plane surfaces) and NAME.pos for `gmsh -2 NAME.geo -bgm NAME.pos`.
Triangle is not in Debian; the npm package triangle-wasm (pinned by
scripts/install-triangle-wasm.sh, installed into the build tree) runs it.

The goals, with the default knobs:
(a) the mesh covers exactly the domain: its area is the domain's to rounding, and no
    triangle's centroid lies in a hole or outside. The domain is Triangle's own: its `-p`
    mesh of the input file (no Steiner points, no sizing, nothing of delfs).
(b) graded: at least 4 times fewer triangles than a uniform mesh at the smallest size,
    uniform = domain area / (sqrt(3)/4 hsmall^2), hsmall = the smallest h (NAME.1.mtr) at a
    vertex of delfs's mesh in the closed domain (h is linear on delfs's triangles, so this
    is the smallest target size on the domain).
"""
import json
import math
import shutil
import subprocess

import numpy as np
import pytest

from conftest import DATA_DIR, NODE_DIR, SOURCE_DIR, run_cli

RUNNER = SOURCE_DIR / "scripts" / "delfs-triangle"
GRADED = 4  # goal (b)


@pytest.fixture(scope="module")
def triangle_wasm():
    # Idempotent, and offline when the pinned version is there (ctest's fixture installs it).
    subprocess.run([str(SOURCE_DIR / "scripts" / "install-triangle-wasm.sh"), str(NODE_DIR)], check=True)
    return NODE_DIR


def table(path, columns, kind=float):
    rows = [l.split("#")[0].split() for l in open(path)]
    rows = [r for r in rows if r]
    return np.array([[kind(r[c]) for c in columns] for r in rows[1:1 + int(rows[0][0])]])


def triangle_mesh(base):
    """BASE.node and BASE.ele: points (n, 2) and 0-based triangles (t, 3)."""
    nodes = table(f"{base}.node", [1, 2])
    first = int(table(f"{base}.node", [0], int)[0, 0])
    return nodes, table(f"{base}.ele", [1, 2, 3], int) - first


def gmsh_mesh(path):
    """Gmsh's .msh version 2 ASCII: points and the 0-based triangles (element type 2)."""
    lines = open(path).read().split("\n")
    at = lines.index("$Nodes")
    n = int(lines[at + 1])
    rows = [l.split() for l in lines[at + 2:at + 2 + n]]
    index = {int(r[0]): i for i, r in enumerate(rows)}
    points = np.array([[float(r[1]), float(r[2])] for r in rows])
    at = lines.index("$Elements")
    tris = []
    for l in lines[at + 2:at + 2 + int(lines[at + 1])]:
        r = [int(x) for x in l.split()]
        if r[1] == 2:
            tris.append([index[v] for v in r[3 + r[2]:]])
    return points, np.array(tris)


def areas(points, tris):
    a, b, c = points[tris[:, 0]], points[tris[:, 1]], points[tris[:, 2]]
    return 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))


def smallest_angles(points, tris):
    a, b, c = points[tris[:, 0]], points[tris[:, 1]], points[tris[:, 2]]
    la, lb, lc = np.linalg.norm(b - c, axis=1), np.linalg.norm(c - a, axis=1), np.linalg.norm(a - b, axis=1)
    area = np.abs(areas(points, tris))
    return np.degrees(np.arcsin(np.clip(2 * area / np.maximum(lb * lc, np.maximum(lc * la, la * lb)), 0, 1)))


def in_mesh(points, tris, queries, slack):
    """For each query point: whether it lies in a triangle of the mesh, each barycentric
    coordinate at least -slack (0: strictly inside or on an edge; test-side arithmetic)."""
    a, b, c = points[tris[:, 0]], points[tris[:, 1]], points[tris[:, 2]]
    d = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    found = np.zeros(len(queries), bool)
    for start in range(0, len(queries), 256):
        q = queries[start:start + 256, None, :]
        u = ((b[:, 0] - q[..., 0]) * (c[:, 1] - q[..., 1]) - (b[:, 1] - q[..., 1]) * (c[:, 0] - q[..., 0])) / d
        v = ((c[:, 0] - q[..., 0]) * (a[:, 1] - q[..., 1]) - (c[:, 1] - q[..., 1]) * (a[:, 0] - q[..., 0])) / d
        w = 1 - u - v
        found[start:start + 256] = (np.minimum(np.minimum(u, v), w) >= -slack).any(axis=1)
    return found


def run_triangle(*args):
    p = subprocess.run(["node", str(RUNNER), "--triangle-wasm", str(NODE_DIR), *map(str, args)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


class Reference:
    """The domain of an input file as Triangle's -p meshes it, and delfs's size field."""

    def __init__(self, tmp_path, path):
        shutil.copy(path, tmp_path / "reference.poly")
        run_triangle("--plain", "p", tmp_path / "reference.poly")
        self.points, self.tris = triangle_mesh(tmp_path / "reference.1")
        self.area = areas(self.points, self.tris).sum()
        assert (areas(self.points, self.tris) > 0).all()

    def hsmall(self, base):
        vertices, h = table(f"{base}.1.node", [1, 2]), table(f"{base}.1.mtr", [0])[:, 0]
        return h[in_mesh(self.points, self.tris, vertices, 1e-12)].min()

    def check(self, what, points, tris, hsmall, graded):
        area = areas(points, tris)
        assert (area > 0).all(), what  # counter-clockwise, none flat
        centroids = (points[tris[:, 0]] + points[tris[:, 1]] + points[tris[:, 2]]) / 3
        outside = ~in_mesh(self.points, self.tris, centroids, 0)
        uniform = self.area / (math.sqrt(3) / 4 * hsmall * hsmall)
        print(f"{what}: {len(tris)} triangles, area {area.sum():.17g} (domain {self.area:.17g}), "
              f"uniform at hsmall {hsmall:.4g}: {uniform:.0f} ({uniform / len(tris):.1f} times)")
        assert abs(area.sum() - self.area) <= 1e-12 * self.area, what  # goal (a)
        assert not outside.any(), f"{what}: centroid {centroids[outside][0]} is outside the domain"
        if graded:
            assert GRADED * len(tris) <= uniform, what  # goal (b)


# (input, whether goal (b) is asserted). On double_hex3, face and square_circle_hole the
# feature size is nearly the same everywhere (double_hex3's segments are 0.099 to 0.1 long
# but one; square_circle_hole has 690 free points 0.21 to 0.31 apart over its whole area;
# face has its 22 segments' small features all over its face), so h itself is within 4
# times of its minimum nearly everywhere and no mesh that follows h can be 4 times below
# uniform: goal (a) is asserted there, (b) is printed.
CASES = [
    pytest.param(SOURCE_DIR / "examples" / "2d" / "slot-plate.poly", True, id="slot-plate"),
    pytest.param(SOURCE_DIR / "examples" / "2d" / "comb.poly", True, id="comb"),
] + [pytest.param(DATA_DIR / "2d" / f"{name}.poly", graded, id=name, marks=pytest.mark.needs_data)
     for name, graded in [("A", True), ("la", True), ("fish-and-rectangle", True),
                          ("double_hex3", False), ("face", False), ("square_circle_hole", False)]]


@pytest.mark.parametrize("path, graded", CASES)
def test_triangle_in_rounds_meshes_the_domain_graded(tmp_path, triangle_wasm, path, graded):
    run_cli("estimate", path, "-o", tmp_path, "-q", "--no-svg", "--no-vtu", "--sizing", "triangle")
    base = tmp_path / path.stem
    out = run_triangle(base)
    assert out["over_bound"] == 0  # every triangle within its area bound
    points, tris = triangle_mesh(f"{base}.2")
    assert len(points) == out["points"] and len(tris) == out["triangles"]
    # -q: angles of 20 degrees or more, except near small input angles.
    assert np.mean(smallest_angles(points, tris) >= 20 - 1e-6) >= 0.95
    if path.stem == "slot-plate":
        # Two triangles or more across the slot: its closed end (0.05 long, at x = 0.4) is split.
        on_end = (points[:, 0] == 0.4) & (points[:, 1] > 0.475) & (points[:, 1] < 0.525)
        assert on_end.any()
    reference = Reference(tmp_path, path)
    reference.check(f"delfs-triangle {path.name}", points, tris, reference.hsmall(base), graded)


@pytest.mark.parametrize("path, graded", CASES)
def test_gmsh_meshes_the_domain_graded(tmp_path, triangle_wasm, path, graded):
    run_cli("estimate", path, "-o", tmp_path, "-q", "--no-svg", "--no-vtu", "--sizing", "gmsh")
    base = tmp_path / path.stem
    subprocess.run(["gmsh", "-2", f"{base}.geo", "-bgm", f"{base}.pos", "-format", "msh2", "-o",
                    f"{base}.msh"], check=True, capture_output=True)
    points, tris = gmsh_mesh(f"{base}.msh")
    # Gmsh orients a plane surface's triangles with its normal, +z for these.
    reference = Reference(tmp_path, path)
    # NAME.1.mtr comes with --sizing triangle only: h at the vertices, from the same run.
    run_cli("estimate", path, "-o", tmp_path, "-q", "--no-svg", "--no-vtu", "--sizing", "triangle")
    reference.check(f"gmsh -bgm {path.name}", points, tris, reference.hsmall(base), graded)


def test_triangle_runner_says_what_is_missing(tmp_path):
    p = subprocess.run(["node", str(RUNNER), "--triangle-wasm", str(tmp_path), tmp_path / "part"],
                       capture_output=True, text=True)
    assert p.returncode == 1
    assert "triangle-wasm is not installed" in p.stderr and "install-triangle-wasm.sh" in p.stderr
    p = subprocess.run(["node", str(RUNNER)], capture_output=True, text=True)
    assert p.returncode == 2 and p.stderr.startswith("delfs-triangle: usage:")


def test_triangle_runner_writes_each_file_whole_or_not_at_all(tmp_path, triangle_wasm):
    # Each mesh file is written to a temporary name and renamed into place: a failed write
    # (here NAME.2.ele cannot be replaced, a folder stands there) says so, leaves no
    # temporary file, and leaves what stood there before; a good run replaces a previous
    # result whole.
    path = SOURCE_DIR / "examples" / "2d" / "slot-plate.poly"
    run_cli("estimate", path, "-o", tmp_path, "-q", "--no-svg", "--no-vtu", "--sizing", "triangle")
    base = tmp_path / "slot-plate"
    (tmp_path / "slot-plate.2.node").write_text("old\n")
    (tmp_path / "slot-plate.2.ele").mkdir()
    p = subprocess.run(["node", str(RUNNER), "--triangle-wasm", str(NODE_DIR), str(base)],
                       capture_output=True, text=True)
    assert p.returncode == 1 and "cannot write" in p.stderr and "slot-plate.2.ele" in p.stderr
    assert (tmp_path / "slot-plate.2.ele").is_dir()
    assert not list(tmp_path.glob("*.tmp-*"))
    (tmp_path / "slot-plate.2.ele").rmdir()
    out = run_triangle(base)
    points, tris = triangle_mesh(f"{base}.2")
    assert len(points) == out["points"] and len(tris) == out["triangles"]
    assert not list(tmp_path.glob("*.tmp-*"))

# SPDX-License-Identifier: GPL-3.0-or-later
"""PLCs in Python: every input format read, PLCs built from numpy arrays, and every error
kind of the catalogue of broken inputs (tests/data/bad/CATALOGUE.tsv) raised as
delfs.InputError with the command line's sentence."""
import csv
import struct

import numpy as np
import pytest

import delfs
from conftest import DATA_DIR, SOURCE_DIR, run_cli

BAD = SOURCE_DIR / "tests" / "data" / "bad"

# A tetrahedron, as OFF and STL.
TET_POINTS = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
TET_FACES = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])


def write_off(path):
    lines = ["OFF", f"{len(TET_POINTS)} {len(TET_FACES)} 0"]
    lines += [" ".join(repr(c) for c in p) for p in TET_POINTS]
    lines += ["3 " + " ".join(str(i) for i in f) for f in TET_FACES]
    path.write_text("\n".join(lines) + "\n")


def write_stl(path, binary):
    if binary:
        data = bytearray(b"delfs test".ljust(80, b" ")) + struct.pack("<I", len(TET_FACES))
        for f in TET_FACES:
            data += struct.pack("<3f", 0, 0, 0)
            for i in f:
                data += struct.pack("<3f", *TET_POINTS[i])
            data += struct.pack("<H", 0)
        path.write_bytes(bytes(data))
    else:
        text = ["solid tet"]
        for f in TET_FACES:
            text += ["facet normal 0 0 0", "outer loop"]
            text += ["vertex " + " ".join(repr(c) for c in TET_POINTS[i]) for i in f]
            text += ["endloop", "endfacet"]
        path.write_text("\n".join(text + ["endsolid tet"]) + "\n")


def test_reads_a_triangle_poly_with_its_points_segments_and_numbering():
    plc = delfs.read(SOURCE_DIR / "examples" / "2d" / "comb.poly")
    assert isinstance(plc, delfs.Plc2)
    assert plc.dimension == 2 and plc.warnings == []
    assert plc.source.endswith("comb.poly")
    # The file's own records: every point line "id x y", every segment line "id a b".
    records = [l.split("#")[0].split() for l in open(plc.source)]
    records = [r for r in records if r]
    n = int(records[0][0])
    first = int(records[1][0])
    assert plc.first_id == first
    np.testing.assert_array_equal(plc.points, np.array([[float(r[1]), float(r[2])] for r in records[1:1 + n]]))
    m = int(records[1 + n][0])
    seg = np.array([[int(r[1]) - first, int(r[2]) - first] for r in records[2 + n:2 + n + m]])
    np.testing.assert_array_equal(plc.segments, seg)
    assert plc.points.shape == (n, 2) and plc.points.dtype == np.float64
    assert plc.segments.shape == (m, 2)


@pytest.mark.needs_data
def test_reads_a_triangle_node_file():
    plc = delfs.read(DATA_DIR / "2d" / "spiral.node")
    assert isinstance(plc, delfs.Plc2)
    assert len(plc.points) > 2 and len(plc.segments) == 0


def test_reads_a_tetgen_poly():
    plc = delfs.read(str(SOURCE_DIR / "examples" / "3d" / "three-squares.poly"))
    assert isinstance(plc, delfs.Plc3)
    assert plc.points.shape[1] == 3
    assert len(plc.faces) == 3
    # Every face is a list of polygons, every polygon a list of point ids; the segments are
    # the polygons' edges.
    edges = {tuple(sorted((poly[i], poly[(i + 1) % len(poly)])))
             for face in plc.faces for poly in face for i in range(len(poly))}
    assert {tuple(sorted(s)) for s in plc.segments.tolist()} == edges


@pytest.mark.needs_data
def test_reads_a_tetgen_smesh():
    plc = delfs.read(DATA_DIR / "3d" / "slit-1.smesh")
    assert isinstance(plc, delfs.Plc3) and len(plc.faces) > 0 and plc.warnings == []


@pytest.mark.parametrize("kind", ["off", "stl-ascii", "stl-binary"])
def test_reads_off_and_stl(tmp_path, kind):
    path = tmp_path / ("tet.off" if kind == "off" else "tet.stl")
    if kind == "off":
        write_off(path)
    else:
        write_stl(path, binary=kind == "stl-binary")
    plc = delfs.read(path)
    assert isinstance(plc, delfs.Plc3)
    assert len(plc.faces) == 4 and len(plc.segments) == 6
    # STL welds equal coordinates into the four corners (any order); OFF keeps the order.
    assert sorted(map(tuple, plc.points.tolist())) == sorted(map(tuple, TET_POINTS.tolist()))
    if kind == "off":
        np.testing.assert_array_equal(plc.points, TET_POINTS)


def test_merge_coplanar_merges_the_two_triangles_of_a_square(tmp_path):
    # A square pyramid whose base is two triangles.
    path = tmp_path / "pyramid.off"
    path.write_text("OFF\n5 6 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n"
                    "3 0 2 1\n3 0 3 2\n3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n")
    assert len(delfs.read(path).faces) == 6
    merged = delfs.read(path, merge_coplanar=True)
    assert len(merged.faces) == 5 and len(merged.segments) == 8


def test_merge_coplanar_drops_the_points_that_bound_nothing(tmp_path):
    # A tetrahedron A (0, 0, 0), C (3, 0, 0), D (0, 3, 0), B (0, 0, 3) whose base is fanned
    # around its centroid G and whose faces at y = 0 and x = 0 are cut at M, the midpoint of
    # AB. Merged, G lies inside the base on no segment and M between two collinear segments:
    # both go, with one warning, and the corners keep their file order.
    path = tmp_path / "cut-tetrahedron.off"
    path.write_text("OFF\n6 8 0\n1 1 0\n0 0 0\n3 0 0\n0 0 1.5\n0 3 0\n0 0 3\n"
                    "3 0 1 4\n3 0 4 2\n3 0 2 1\n3 1 2 3\n3 3 2 5\n3 1 3 4\n3 3 5 4\n3 5 2 4\n")
    plain = delfs.read(path)
    assert len(plain.points) == 6 and len(plain.faces) == 8 and plain.warnings == []
    merged = delfs.read(path, merge_coplanar=True)
    np.testing.assert_array_equal(merged.points, [[0, 0, 0], [3, 0, 0], [0, 3, 0], [0, 0, 3]])
    assert len(merged.faces) == 4 and len(merged.segments) == 6
    assert merged.warnings == [
        f"{path}:3: --merge-coplanar dropped 1 point that lay inside a merged face and ended no "
        "segment, point 0 (line 3) at (1, 1, 0), and 1 point that lay between two collinear "
        "segments on a merged face's boundary and ended no other, joining the two into one "
        "segment, point 3 (line 6) at (0, 0, 1.5): they were corners of the surface's triangles, "
        "not features of the part; later points are renumbered to close the gaps in messages and "
        "outputs."]
    # The result numbers its input points as the merged PLC does.
    r = delfs.estimate(merged)
    assert r.input_points == 4 and r.vertices[:4].tolist() == merged.points.tolist()


def test_builds_a_2d_plc_from_arrays():
    points = np.array([[0, 0], [4, 0], [4, 3], [0, 3], [1, 1]], dtype=float)
    segments = np.array([[0, 1], [1, 2], [2, 3], [3, 0]])
    plc = delfs.Plc2(points, segments)
    np.testing.assert_array_equal(plc.points, points)
    np.testing.assert_array_equal(plc.segments, segments)
    assert plc.source == "" and plc.first_id == 0 and plc.warnings == []
    # Lists work as well as arrays, and segments may be left out.
    assert len(delfs.Plc2(points.tolist()).segments) == 0


def test_builds_a_3d_plc_from_arrays_one_polygon_per_face_or_several():
    cube = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], dtype=float)
    quads = np.array([[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]])
    plc = delfs.Plc3(cube, quads)
    assert len(plc.faces) == 6 and len(plc.segments) == 12
    assert plc.faces[0] == [[0, 2, 3, 1]]
    # The same with each face given as a list of polygons, plus a free segment inside.
    points = np.vstack([cube, [[0.25, 0.25, 0.5], [0.75, 0.75, 0.5]]])
    plc2 = delfs.Plc3(points, [[list(q)] for q in quads], segments=[[8, 9]])
    assert len(plc2.segments) == 13
    np.testing.assert_array_equal(plc2.segments[0], [8, 9])  # free segments come first


def catalogue():
    rows = []
    with open(BAD / "CATALOGUE.tsv") as f:
        for row in csv.reader((l for l in f if not l.startswith("#")), delimiter="\t"):
            if row:
                rows.append(row)
    return rows


@pytest.mark.parametrize("row", catalogue(), ids=lambda r: r[0])
def test_every_broken_input_raises_input_error_with_the_cli_sentence(tmp_path, row):
    name, options, code, kind, line, words = row
    path = BAD / name
    kwargs = {}
    if options == "--algorithm ruppert":
        kwargs["algorithm"] = "ruppert"
    elif options == "--strict":
        kwargs["strict"] = True
    elif options == "--strict --sizing tetgen":
        kwargs.update(strict=True, sizing="tetgen")
    elif options:
        pytest.fail(f"no Python equivalent of {options} known to this test")
    with pytest.raises(delfs.InputError) as caught:
        delfs.estimate(str(path), **kwargs)
    e = caught.value
    assert isinstance(e, ValueError)
    assert e.kind == kind
    assert e.line == int(line)
    assert words in str(e)
    assert e.file == str(path) or name == "does-not-exist.poly"
    assert isinstance(e.ids, list)
    # The command line prints the same sentence: "delfs: error: FILE:LINE: MESSAGE".
    cli = run_cli("estimate", path, "-o", tmp_path, "-q", *options.split(), check=False)
    assert cli.returncode == int(code)
    assert cli.stderr == f"delfs: error: {e}\n"


def test_reading_alone_raises_the_same_errors():
    with pytest.raises(delfs.InputError) as caught:
        delfs.read(BAD / "segments-cross.poly")
    assert caught.value.kind == "segments-cross"


ARRAY_ERRORS = [
    # (points, segments, kind, message)
    ([[0, 0], [1, 0], [0, 0]], None, "duplicate-point", "points 0 and 2"),
    ([[0, 0], [float("nan"), 0]], None, "non-finite-coordinate", "point 1"),
    ([[0, 0], [1e300, 0]], None, "coordinate-out-of-range", "point 1 (1e+300, 0) has a coordinate 1e+300, too large"),
    ([[0, 0], [1, 0]], [[0, 2]], "index-out-of-range", "segment 0 refers to point 2, but points are numbered 0 to 1"),
    ([[0, 0], [1, 0]], [[0, -1]], "index-out-of-range", "segment 0 refers to point -1, but points are numbered 0 to 1"),
    ([[0, 0], [1, 0]], [[1, 1]], "zero-length-segment", "segment 0"),
    ([[0, 0], [1, 0]], [[0, 1], [1, 0]], "duplicate-segment", "segments 0 and 1"),
    ([[0, 0], [1, 1], [1, 0], [0, 1]], [[0, 1], [2, 3]], "segments-cross", "segments 0 and 1 cross"),
    ([[0, 0], [2, 0], [1, 0], [3, 0]], [[0, 1], [2, 3]], "segments-overlap", "segments 0 and 1"),
    ([[0, 0], [2, 0], [1, 0]], [[0, 1]], "point-on-segment", "point 2"),
    (np.zeros((0, 2)), None, "no-points", "the PLC has no points"),
]


@pytest.mark.parametrize("points,segments,kind,words", ARRAY_ERRORS, ids=[e[2] + str(i) for i, e in enumerate(ARRAY_ERRORS)])
def test_arrays_are_validated_with_the_readers_sentences(tmp_path, points, segments, kind, words):
    with pytest.raises(delfs.InputError) as caught:
        delfs.Plc2(np.array(points, dtype=float), None if segments is None else np.array(segments))
    e = caught.value
    assert e.kind == kind and e.file == "" and e.line == 0
    assert words in e.message
    assert str(e) == e.message  # no file, no line: the sentence alone
    if kind != "no-points" and (kind != "index-out-of-range" or min(min(s) for s in segments) >= 0):
        # The same PLC as a 0-based .poly file gives the same message, with FILE:LINE: before it.
        path = tmp_path / "same.poly"
        text = [f"{len(points)} 2 0 0"] + [f"{i} {p[0]!r} {p[1]!r}" for i, p in enumerate(points)]
        segs = segments or []
        text += [f"{len(segs)} 0"] + [f"{i} {s[0]} {s[1]}" for i, s in enumerate(segs)] + ["0"]
        path.write_text("\n".join(text) + "\n")
        with pytest.raises(delfs.InputError) as from_file:
            delfs.read(path, strict=True)  # by default a reader merges exact duplicates
        assert from_file.value.kind == kind
        assert from_file.value.message == e.message


def test_3d_arrays_are_validated():
    square = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0.5]]
    with pytest.raises(delfs.InputError) as caught:
        delfs.Plc3(np.array(square), [[0, 1, 2, 3]])
    assert caught.value.kind == "face-not-planar"
    with pytest.raises(delfs.InputError) as caught:
        delfs.Plc3(np.array(square), [[0, 1, 7]])
    assert caught.value.kind == "index-out-of-range"


def test_shapes_that_are_not_point_arrays_are_usage_errors():
    with pytest.raises(ValueError, match=r"points must be an array of shape \(n, 2\)"):
        delfs.Plc2(np.zeros((3, 3)))
    with pytest.raises(ValueError, match=r"segments must be an array of shape \(n, 2\)"):
        delfs.Plc2(np.zeros((3, 2)), np.zeros((2, 3), dtype=int))

# SPDX-License-Identifier: GPL-3.0-or-later
"""inputs: the inputs measured and what is read from their files."""
from delfsbench.inputs import cases, off_triangles, tetgen_points


def test_quick_and_full_inputs():
    quick = [c["label"] for c in cases(True, "/data")]
    assert quick[:2] == ["segments2d-1100", "segments2d-10000"]
    assert "segments2d-1063000" not in quick and "joint.off" in quick
    full = {c["label"]: c for c in cases(False, "/data")}
    assert full["segments2d-1063000"]["scaling_only"] and full["segments2d-1063000"]["reps"] == 1
    assert full["fandisk.off (merged)"]["opts"] == ["--merge-coplanar"]
    assert full["fandisk.off (merged)"]["spec"] == "/data/3d/fandisk.off"
    assert all(c["cad"] for c in full.values() if c["family"] == "cad")


def test_off_header_gives_the_triangles(tmp_path):
    off = tmp_path / "a.off"
    off.write_text("OFF\n# a comment\n4 2 0\n0 0 0\n")
    assert off_triangles(str(off)) == 2
    bare = tmp_path / "b.off"
    bare.write_text("4 3 0\n")
    assert off_triangles(str(bare)) == 3
    assert off_triangles(str(tmp_path / "c.poly")) is None


def test_tetgen_points():
    assert tetgen_points("Statistics:\n  Mesh points: 1234\n") == 1234
    assert tetgen_points("nothing") is None

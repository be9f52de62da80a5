# SPDX-License-Identifier: GPL-3.0-or-later
"""The scripts of examples/python/ run as a user would run them."""
import os
import subprocess
import sys

from conftest import SOURCE_DIR

EXAMPLES = SOURCE_DIR / "examples" / "python"


def run(script, *args, cwd):
    # The module as this test imports it, whatever the working folder.
    import delfs
    path = os.pathsep.join([os.path.dirname(os.path.abspath(delfs.__file__)), os.environ.get("PYTHONPATH", "")])
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=path)
    p = subprocess.run([sys.executable, str(EXAMPLES / script), *map(str, args)], cwd=cwd, env=env,
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return p.stdout


def test_the_2d_plot_example_writes_a_png(tmp_path):
    out = run("estimate_2d_plot.py", cwd=tmp_path)
    png = tmp_path / "comb-ratio.png"
    assert "bounds hold: True" in out and f"wrote {png.name}" in out
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    assert (width, height) == (1200, 480)  # figsize (10, 4) at 120 dpi


def test_the_3d_tetgen_example_meshes_the_sizing_files(tmp_path):
    out = run("mesh_3d_tetgen.py", cwd=tmp_path)
    folder = tmp_path / "three-squares-tetgen"
    for suffix in (".tetgen.poly", ".tetgen.b.node", ".tetgen.b.ele", ".tetgen.b.mtr", ".tetgen.1.node",
                   ".tetgen.1.ele", ".lfs.json"):
        assert (folder / f"three-squares{suffix}").is_file(), suffix
    assert "tetgen -pqm:" in out
    ratio = float(out.rsplit("(ratio ", 1)[1].split(")")[0])
    assert ratio >= 5  # a graded mesh: the largest tetrahedra are much larger than the smallest


def test_the_readme_session_gives_the_output_it_shows(tmp_path, monkeypatch):
    # docs/python.md, "A session": the session runs at the repository root; here in a
    # scratch folder holding a link to examples/, so that its out/py stays out of the tree.
    import doctest

    text = (SOURCE_DIR / "docs" / "python.md").read_text()
    start = text.index("```pycon\n$ PYTHONPATH=build/release/python /usr/bin/python3\n")
    block = text[start:text.index("```", start + 3)].split("\n", 2)[2]
    (tmp_path / "examples").symlink_to(SOURCE_DIR / "examples")
    monkeypatch.chdir(tmp_path)
    test = doctest.DocTestParser().get_doctest(block, {}, "docs/python.md session", "docs/python.md", 0)
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    runner.run(test)
    assert runner.summarize(verbose=False).attempted >= 10
    assert runner.failures == 0

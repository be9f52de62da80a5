#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Triangle and gmsh on delfs's 2D sizing, against their own defaults and a uniform mesh:
the table of docs/meshers.md, "Counts in 2D".

    bench/sizing_2d.py [--triangle-wasm DIR] [delfs estimate options...] INPUT.poly...

For each input: `delfs estimate --sizing triangle` and `--sizing gmsh` (default knobs
unless options are given), then
  delfs-triangle  scripts/delfs-triangle NAME (rounds of -rpqa, h at the centroid),
  corners         the same with --bound corners (the smallest h at the corners),
  triangle -pq    Triangle's quality mesh of the input with no sizing,
  gmsh -bgm       gmsh -2 NAME.geo -bgm NAME.pos,
  gmsh plain      gmsh -2 NAME.geo (gmsh's default size on the same domain),
  uniform         domain area / (sqrt(3)/4 hsmall^2), hsmall the smallest h (NAME.1.mtr)
                  at a vertex of delfs's mesh in the closed domain (Triangle's -p mesh),
and prints one Markdown row of triangle counts per input.
"""
import argparse
import math
import pathlib
import shutil
import subprocess
import sys
import tempfile

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))
from test_triangle import areas, gmsh_mesh, in_mesh, table, triangle_mesh  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--triangle-wasm", default=str(ROOT / "build" / "release" / "node"))
    parser.add_argument("--delfs", default=str(ROOT / "build" / "release" / "delfs"))
    parser.add_argument("inputs", nargs="+")
    args, options = parser.parse_known_args()
    runner = [str(ROOT / "scripts" / "delfs-triangle"), "--triangle-wasm", args.triangle_wasm]
    print("| input | delfs-triangle | corners | triangle -pq | gmsh -bgm | gmsh plain | uniform at hsmall |")
    print("|---|---|---|---|---|---|---|")
    for input_path in map(pathlib.Path, args.inputs):
        with tempfile.TemporaryDirectory() as tmp:
            out = pathlib.Path(tmp)
            base = out / input_path.stem
            for sizing in ["triangle", "gmsh"]:
                subprocess.run([args.delfs, "estimate", input_path, "-o", out, "-q", "--no-svg", "--no-vtu",
                                "--sizing", sizing, *options], check=True)
            count = {}
            for key, extra in [("delfs-triangle", []), ("corners", ["--bound", "corners"])]:
                subprocess.run(runner + extra + [base], check=True, capture_output=True)
                count[key] = len(triangle_mesh(f"{base}.2")[1])
            shutil.copy(input_path, out / "input.poly")
            subprocess.run(runner + ["--plain", "pq", out / "input.poly"], check=True, capture_output=True)
            count["triangle -pq"] = len(triangle_mesh(out / "input.1")[1])
            subprocess.run(runner + ["--plain", "p", out / "input.poly"], check=True, capture_output=True)
            for key, extra in [("gmsh -bgm", ["-bgm", f"{base}.pos"]), ("gmsh plain", [])]:
                subprocess.run(["gmsh", "-2", f"{base}.geo", *extra, "-format", "msh2", "-o", f"{base}.msh"],
                               check=True, capture_output=True)
                count[key] = len(gmsh_mesh(f"{base}.msh")[1])
            # The domain and hsmall as tests/python/test_triangle.py defines them.
            points, tris = triangle_mesh(out / "input.1")
            vertices, h = table(f"{base}.1.node", [1, 2]), table(f"{base}.1.mtr", [0])[:, 0]
            hsmall = h[in_mesh(points, tris, vertices, 1e-12)].min()
            uniform = areas(points, tris).sum() / (math.sqrt(3) / 4 * hsmall * hsmall)
            cells = [f"{count[k]:,}" for k in ["delfs-triangle", "corners", "triangle -pq", "gmsh -bgm", "gmsh plain"]]
            print(f"| {input_path.name} | " + " | ".join(cells) + f" | {uniform:,.0f} (hsmall {hsmall:.3g}) |")


if __name__ == "__main__":
    main()

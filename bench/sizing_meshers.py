#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Meshes real 3D parts with delfs's sizing and with the meshers' own defaults, and prints
a Markdown table (docs/meshers.md, "What the meshes cost").

For each part it runs the commands a user runs:
  delfs estimate PART --sizing tetgen [--size-scale S]   (timed: "delfs s")
  tetgen -pqm NAME.tetgen.poly                           ("tets delfs")
  tetgen -pq  plain.poly  (NAME.tetgen.poly copied: the same PLC, no sizes)  ("tets plain")
and with --gmsh also
  delfs estimate PART --sizing gmsh [--size-scale S]
  gmsh -3 NAME.geo -bgm NAME.pos                         ("gmsh delfs")
  gmsh -3 plain.geo  (NAME.geo without the points' sizes: gmsh's default)  ("gmsh plain")

The thin-spot check ("edges/lfs"): `delfs report --top 20` names the thinnest spots by
delfs's estimate, each with the exact lfs at its point (the brute-force oracle of `delfs
check`) and the pair of input features realising it. Of these, the 5 of smallest lfs
(closer than lfs to an already chosen spot: skipped) are the spots. At each, every edge of
the mesher's tetrahedra whose both ends lie within lfs of the spot's point is measured; the
column gives max over the 5 spots of (longest such edge) / lfs: at most 0.5 means a thin
wall or gap gets two elements across (the issue's goal). A spot with no edge near enough is
counted as passing only if the mesh has a vertex within lfs/2 of it; otherwise "none".
TetGen also prints "Failed to locate point" when a mesh point lies outside the background
mesh: the "bg misses" column counts those lines.

Usage: bench/sizing_meshers.py [--delfs PATH] [--data DIR] [--scale S] [--gmsh]
                               [--parts joint,anchor,...] [--work DIR]
"""
import argparse
import json
import pathlib
import re
import shutil
import subprocess
import sys
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
PARTS = {  # name: extra options of delfs estimate (the triangulated parts merged, as the
    # README tells users of faceted parts to do; --no-merge leaves them as triangles)
    "fandisk": ["--merge-coplanar"],
    "joint": ["--merge-coplanar"],
    "casting": ["--merge-coplanar"],
    "anchor": ["--merge-coplanar"],
    "mpi": ["--planarity-tolerance", "1e-5"],
    "step": [],
}


def run(cmd, cwd=None, timeout=None):
    t = time.perf_counter()
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, cmd))} failed ({p.returncode}): {p.stderr[-2000:]}")
    return p, time.perf_counter() - t


def table(path):
    rows = [line.split("#")[0].split() for line in open(path)]
    rows = [r for r in rows if r]
    return rows[1:1 + int(rows[0][0])]


def read_tetgen(node, ele):
    nodes = table(node)
    first = int(nodes[0][0])
    points = np.array([[float(x) for x in r[1:4]] for r in nodes])
    tets = np.array([[int(x) - first for x in r[1:5]] for r in table(ele)], dtype=np.int64)
    return points, tets


def read_msh2(path):
    lines = open(path).read().split("\n")
    i = lines.index("$Nodes")
    n = int(lines[i + 1])
    tags, points = {}, []
    for k in range(n):
        f = lines[i + 2 + k].split()
        tags[int(f[0])] = k
        points.append([float(x) for x in f[1:4]])
    i = lines.index("$Elements")
    m = int(lines[i + 1])
    tets = []
    for k in range(m):
        f = lines[i + 2 + k].split()
        if int(f[1]) != 4:
            continue
        ntags = int(f[2])
        tets.append([tags[int(x)] for x in f[3 + ntags:7 + ntags]])
    return np.array(points), np.array(tets, dtype=np.int64)


def unique_edges(tets):
    e = tets[:, [0, 0, 0, 1, 1, 2, 1, 2, 3, 2, 3, 3]].reshape(-1, 2, 6).transpose(0, 2, 1).reshape(-1, 2)
    e.sort(axis=1)
    return np.unique(e, axis=0)


def thin_spots(lfs_json, count=5):
    """The `count` spots of smallest exact lfs among `delfs report --top 20`."""
    report = lfs_json.with_name(lfs_json.name.replace(".lfs.json", ".report.json"))
    run([ARGS.delfs, "report", str(lfs_json), "--top", "20", "-q", "--json", str(report)])
    spots = sorted(json.load(open(report))["spots"], key=lambda s: s["lfs"])
    chosen = []
    for s in spots:
        x = np.array(s["where"])
        if any(np.linalg.norm(x - c[0]) < c[1] for c in chosen):
            continue
        chosen.append((x, s["lfs"], s["sentence"]))
        if len(chosen) == count:
            break
    return chosen


def spot_check(points, tets, spots):
    """max over spots of (longest edge with both ends within lfs of the spot) / lfs."""
    edges = unique_edges(tets)
    worst = 0.0
    for x, lfs, _ in spots:
        d = np.linalg.norm(points - x, axis=1)
        near = d <= lfs
        sel = near[edges[:, 0]] & near[edges[:, 1]]
        if not sel.any():
            if d.min() > lfs / 2:
                return float("nan")
            continue
        e = edges[sel]
        length = np.linalg.norm(points[e[:, 0]] - points[e[:, 1]], axis=1).max()
        worst = max(worst, length / lfs)
    return worst


def expected_count(stdout):
    m = re.search(r"expected mesh with these sizes: about (\d+)", stdout)
    return int(m.group(1)) if m else None


def part_row(name, options, work):
    src = ARGS.data / f"{name}.off"
    folder = work / name
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    shutil.copy(src, folder / src.name)
    scale = ["--size-scale", str(ARGS.scale)] if ARGS.scale else []
    common = [ARGS.delfs, "estimate", src.name, "--no-svg", "--no-vtu", *options, *scale]
    p, seconds = run([*common, "--sizing", "tetgen"], cwd=folder)
    row = {"part": name + (" (merged)" if "--merge-coplanar" in options else ""),
           "delfs_s": seconds, "expected": expected_count(p.stdout)}
    spots = thin_spots(folder / f"{name}.lfs.json")
    row["lfs"] = min(s[1] for s in spots)
    tg, row["tetgen_s"] = run(["tetgen", "-pqm", f"{name}.tetgen.poly"], cwd=folder,
                              timeout=ARGS.tetgen_timeout)
    row["bg_misses"] = (tg.stdout + tg.stderr).count("Failed to locate")
    points, tets = read_tetgen(folder / f"{name}.tetgen.1.node", folder / f"{name}.tetgen.1.ele")
    row["tets"] = len(tets)
    row["tetgen_spot"] = spot_check(points, tets, spots)
    shutil.copy(folder / f"{name}.tetgen.poly", folder / "plain.poly")
    _, row["plain_s"] = run(["tetgen", "-pqQ", "plain.poly"], cwd=folder)
    row["plain"] = len(table(folder / "plain.1.ele"))
    if ARGS.gmsh:
        run([*common, "--sizing", "gmsh"], cwd=folder)
        geo = (folder / f"{name}.geo").read_text()
        (folder / "plain.geo").write_text(
            re.sub(r"^(Point\(\d+\) = \{[^,]+, [^,]+, [^,]+), [^}]+\};", r"\1};", geo, flags=re.M))
        run(["gmsh", "-3", f"{name}.geo", "-bgm", f"{name}.pos", "-format", "msh2", "-o",
             f"{name}.msh"], cwd=folder, timeout=ARGS.gmsh_timeout)
        points, tets = read_msh2(folder / f"{name}.msh")
        row["gmsh"] = len(tets)
        row["gmsh_spot"] = spot_check(points, tets, spots)
        run(["gmsh", "-3", "plain.geo", "-format", "msh2", "-o", "plain.msh"], cwd=folder,
            timeout=ARGS.gmsh_timeout)
        row["gmsh_plain"] = len(read_msh2(folder / "plain.msh")[1])
    return row


def main():
    global ARGS
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--delfs", default=str(HERE.parent / "build" / "release" / "delfs"))
    ap.add_argument("--data", type=pathlib.Path, default=HERE.parent.parent / "shared" / "data" / "3d")
    ap.add_argument("--scale", type=float, default=None, help="--size-scale (default: delfs's)")
    ap.add_argument("--gmsh", action="store_true", help="also the gmsh route")
    ap.add_argument("--gmsh-timeout", type=float, default=600)
    ap.add_argument("--tetgen-timeout", type=float, default=600)
    ap.add_argument("--parts", default=",".join(PARTS))
    ap.add_argument("--no-merge", action="store_true", help="the parts without --merge-coplanar")
    ap.add_argument("--work", type=pathlib.Path, default=pathlib.Path("sizing-meshers"))
    ARGS = ap.parse_args()
    rows = []
    print("| part | delfs s | lfs min | expected | tets delfs | tets plain | ratio | edges/lfs | "
          "gmsh delfs | gmsh plain | ratio | edges/lfs |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name in ARGS.parts.split(","):
        options = [o for o in PARTS[name] if not (ARGS.no_merge and o == "--merge-coplanar")]
        try:
            r = part_row(name, options, ARGS.work)
        except (RuntimeError, subprocess.TimeoutExpired) as e:
            print(f"| {name} | failed: {str(e)[:200]} |")
            continue
        rows.append(r)
        g = (f"{r['gmsh']} | {r['gmsh_plain']} | {r['gmsh'] / r['gmsh_plain']:.2f} | {r['gmsh_spot']:.2f}"
             if "gmsh" in r else "- | - | - | -")
        print(f"| {r['part']} | {r['delfs_s']:.1f} | {r['lfs']:.3g} | {r['expected']} | {r['tets']} | "
              f"{r['plain']} | {r['tets'] / r['plain']:.2f} | {r['tetgen_spot']:.2f} | {g} |"
              + (f" ({r['bg_misses']} bg misses)" if r["bg_misses"] else ""), flush=True)
    json.dump(rows, open(ARGS.work / "sizing_meshers.json", "w"), indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())

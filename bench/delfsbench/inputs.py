# SPDX-License-Identifier: GPL-3.0-or-later
"""The inputs measured (generated deterministically by delfs-bench or taken from
../shared/data/), and what the driver reads from their files."""

import os
import re
import subprocess

# Pairs of segments whose final mesh has about 10 million vertices: 400,000 pairs give
# 3,762,768, and the count grows linearly with the pairs.
SEGMENTS2D_10M = 1_063_000

# The triangulated mechanical parts of ../shared/data/3d (SOURCES.md), with their options.
CAD_PARTS = [("fandisk.off", ["--merge-coplanar"]), ("joint.off", []), ("casting.off", []),
             ("anchor.off", []), ("step.off", [])]
CAD_PARTS_QUICK = [("joint.off", []), ("step.off", [])]

# The 2D goals' input (delfs / floor, 2D); without it (--quick), the largest segments2d
# input of the goals.
GOALS_INPUT_2D = "segments2d-400000"


def cases(quick, data):
    """Dicts: family, label, spec (input path or generator spec), opts (delfs options),
    dim, and optionally reps (overrides --reps), scaling_only (delfs and the floor only:
    no oracle, no peers) and cad (a CAD part: run under --cad-time-limit). `data` is the
    folder of the real input files."""
    if quick:
        seg2d = [1100, 10000]
        wheels = [1, 4]
        tri3d = [125, 1000]
    else:
        seg2d = [1100, 10000, 100000, 400000]
        wheels = [1, 4, 16, 64]
        tri3d = [125, 1000, 4096, 14300]
    out = []

    def add(family, label, spec, opts, dim, **extra):
        out.append(dict(family=family, label=label, spec=spec, opts=opts, dim=dim, **extra))

    for n in seg2d:
        add("segments2d", f"segments2d-{n}", ("segments2d", n), [], 2)
    if not quick:
        add("segments2d", f"segments2d-{SEGMENTS2D_10M}", ("segments2d", SEGMENTS2D_10M), [], 2,
            reps=1, scaling_only=True)
    for f in ["la.poly", "square_circle_hole.poly", "fish-and-rectangle.poly", "A.poly"]:
        add("real2d", f, os.path.join(data, "2d", f), [], 2)
    for n in wheels:
        add("wheels3d", f"wheels3d-{n}", ("wheels3d", n), [], 3)
    for n in tri3d:
        add("triangles3d", f"triangles3d-{n}", ("triangles3d", n), [], 3)
    for f in ["spike-1-10.smesh", "wedge-1.smesh"]:
        add("real3d", f, os.path.join(data, "3d", f), [], 3)
    for f, opts in CAD_PARTS_QUICK if quick else CAD_PARTS:
        add("cad", f + (" (merged)" if opts else ""), os.path.join(data, "3d", f), opts, 3,
            reps=1, cad=True)
    return out


def input_path(config, spec):
    """The file of an input: a path as given, or a generated input (made once, in the
    work folder, by delfs-bench generate)."""
    if isinstance(spec, str):
        return spec
    kind, n = spec
    path = os.path.join(config.work, "inputs", f"{kind}-{n}.poly")
    if not os.path.exists(path):
        os.makedirs(os.path.dirname(path), exist_ok=True)
        subprocess.run([config.bench, "generate", kind, str(n), path], check=True,
                       stdout=subprocess.DEVNULL)
    return path


def off_triangles(path):
    """The face count in an OFF file's header (the part's triangles), None otherwise."""
    if not path.endswith(".off"):
        return None
    with open(path) as f:
        words = []
        for line in f:
            line = line.split("#", 1)[0].strip()
            if line:
                words += line.split()
            if len(words) >= 4:
                break
    return int(words[2]) if words and words[0] == "OFF" else int(words[1])


def tetgen_points(stdout):
    """The point count TetGen prints ("Mesh points: N"), None if it printed none."""
    m = re.search(r"Mesh points:\s*(\d+)", stdout)
    return int(m.group(1)) if m else None

#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""delfs benchmarks: runs every measurement of BENCHMARKS.md and writes that file and
bench/scaling.svg (`make bench`; see BENCHMARKS.md for what each figure means).

Every command runs in its own process, several times; the figures are medians. Times
are the in-process seconds each program reports for the part named (delfs-bench prints
them), or the whole process's wall-clock seconds for programs that report none
(TetGen); peak memory is each process's maximum resident set (wait4). The inputs are
generated deterministically by delfs-bench or taken from ../shared/data/.
"""

import argparse
import datetime
import json
import math
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.normpath(os.path.join(ROOT, "..", "shared", "data"))


def log(message):
    print(message, file=sys.stderr, flush=True)


class Timeout(RuntimeError):
    pass


def measure(cmd, cwd=None, timeout=None):
    """Runs cmd once; returns (stdout, wall seconds, peak RSS KiB) from wait4. Raises
    Timeout (after killing it) past `timeout` seconds, RuntimeError on a failure."""
    start = time.perf_counter()
    out_path = os.path.join(WORK, "stdout.tmp")
    err_path = os.path.join(WORK, "stderr.tmp")
    with open(out_path, "w") as out_f, open(err_path, "w") as err_f:
        pid = os.fork()
        if pid == 0:
            try:
                if cwd:
                    os.chdir(cwd)
                os.dup2(out_f.fileno(), 1)
                os.dup2(err_f.fileno(), 2)
                os.execvp(cmd[0], cmd)
            finally:
                os._exit(127)
        while True:
            done, status, usage = os.wait4(pid, os.WNOHANG if timeout else 0)
            if done:
                break
            if time.perf_counter() - start > timeout:
                os.kill(pid, 9)
                os.wait4(pid, 0)
                raise Timeout(f"did not finish in {timeout:.0f} s")
            time.sleep(0.0005 if time.perf_counter() - start < 0.5 else 0.01)
    wall = time.perf_counter() - start
    with open(out_path) as f:
        out = f.read()
    code = os.waitstatus_to_exitcode(status)
    if code != 0:
        with open(err_path) as f:
            err = f.read()
        how = f"killed by signal {-code}" if code < 0 else f"exit code {code}"
        raise RuntimeError(f"{os.path.basename(cmd[0])} failed ({how}): {err.strip()[-300:]}")
    return out, wall, usage.ru_maxrss


def median(values):
    return statistics.median(values)


def repeat(cmd, reps, cwd=None, parse_json=True, timeout=None):
    """Runs cmd reps times; returns (the JSONs or stdouts, median wall, median peak KiB)."""
    results, walls, peaks = [], [], []
    for _ in range(reps):
        out, wall, peak = measure(cmd, cwd, timeout)
        walls.append(wall)
        peaks.append(peak)
        results.append(json.loads(out.strip().splitlines()[-1]) if parse_json else out)
    return results, median(walls), median(peaks)


def med(results, key):
    return median([r[key] for r in results])


# --- cases ---------------------------------------------------------------------------

def cases(quick):
    """(family, label, input path or generator spec, delfs options, dimension)."""
    if quick:
        seg2d = [1000, 10000]
        wheels = [1, 4]
        tri3d = [125, 1000]
    else:
        seg2d = [1000, 10000, 100000, 400000]
        wheels = [1, 4, 16, 64]
        tri3d = [125, 1000, 4096, 14300]
    out = []
    for n in seg2d:
        out.append(("segments2d", f"segments2d-{n}", ("segments2d", n), [], 2))
    for f in ["la.poly", "square_circle_hole.poly", "fish-and-rectangle.poly", "A.poly"]:
        out.append(("real2d", f, os.path.join(DATA, "2d", f), [], 2))
    for n in wheels:
        out.append(("wheels3d", f"wheels3d-{n}", ("wheels3d", n), [], 3))
    for n in tri3d:
        out.append(("triangles3d", f"triangles3d-{n}", ("triangles3d", n), [], 3))
    real3d = [("spike-1-10.smesh", []), ("wedge-1.smesh", [])]
    if not quick:
        real3d.append(("fandisk.off", ["--merge-coplanar"]))
    for f, opts in real3d:
        out.append(("real3d", f + (" (merged)" if opts else ""), os.path.join(DATA, "3d", f), opts, 3))
    return out


def input_path(spec):
    if isinstance(spec, str):
        return spec
    kind, n = spec
    path = os.path.join(WORK, "inputs", f"{kind}-{n}.poly")
    if not os.path.exists(path):
        os.makedirs(os.path.dirname(path), exist_ok=True)
        subprocess.run([BENCH, "generate", kind, str(n), path], check=True, stdout=subprocess.DEVNULL)
    return path


def tetgen_points(stdout):
    m = re.search(r"Mesh points:\s*(\d+)", stdout)
    return int(m.group(1)) if m else None


def run_case(case, reps, oracle_budget):
    family, label, spec, opts, dim = case
    path = input_path(spec)
    log(f"[bench] {label}")
    row = {"family": family, "label": label, "dimension": dim, "input": os.path.relpath(path, ROOT)}
    dump = os.path.join(WORK, "dump.bin")
    results, _, peak = repeat([BENCH, "estimate", path, *opts, "--dump", dump], reps)
    last = results[-1]
    row.update(points=last["points"], segments=last["segments"], faces=last.get("faces", 0),
               vertices=last["vertices"], status=last["status"],
               seconds=med(results, "seconds"), seconds_read=med(results, "seconds_read"),
               peak_kib=peak, runs=[r["seconds"] for r in results])
    row["features"] = row["points"] + row["segments"] + row["faces"]
    if dim == 3:
        row["steps"] = {k: median([r["steps"][k]["seconds"] for r in results]) for k in last["steps"]}
    floor, _, floor_peak = repeat([BENCH, "floor", dump], reps)
    row.update(floor_seconds=med(floor, "seconds"), floor_peak_kib=floor_peak)
    oracle, _, _ = repeat([BENCH, "oracle", path, *opts, "--budget", str(oracle_budget)], 1)
    row["oracle"] = oracle[0]
    if dim == 2:
        a1 = None
        try:
            a1, _, _ = repeat([BENCH, "estimate", path, "--algorithm", "ruppert"], reps)
        except RuntimeError as e:  # Algorithm 1 refuses acute input
            row["algorithm1_refused"] = str(e).split(": ", 2)[-1][:200]
        if a1:
            row.update(a1_seconds=med(a1, "seconds"), a1_vertices=a1[-1]["vertices"])
        conf, _, _ = repeat([BENCH, "conforming", path], reps)
        row.update(cgal_seconds=med(conf, "seconds"), cgal_vertices=conf[-1]["vertices"])
    else:
        tg_dir = os.path.join(WORK, "tetgen")
        shutil.rmtree(tg_dir, ignore_errors=True)
        os.makedirs(tg_dir)
        local = os.path.join(tg_dir, os.path.basename(path))
        shutil.copy(path, local)
        # An input that encloses no volume keeps its convex hull (-c): without it TetGen
        # removes every tetrahedron as exterior.
        hull = "" if last["closed"] else "c"
        for key, switches in (("tetgen_p", f"-p{hull}NEF"), ("tetgen_pq", f"-pq{hull}NEF")):
            row[key] = {"switches": switches[:-3]}
            try:
                outs, wall, tpeak = repeat([TETGEN, switches, os.path.basename(local)], reps, cwd=tg_dir,
                                           parse_json=False, timeout=TETGEN_TIMEOUT)
                row[key].update(seconds=wall, points=tetgen_points(outs[-1]), peak_kib=tpeak)
            except RuntimeError as e:
                row[key]["error"] = str(e).split(": ")[0] if not isinstance(e, Timeout) else str(e)
    return row


# --- analysis ------------------------------------------------------------------------

def fit_exponent(rows):
    """Least-squares slope of log(seconds) against log(final vertices)."""
    pts = [(math.log(r["vertices"]), math.log(r["seconds"])) for r in rows if r["seconds"] > 0]
    if len(pts) < 2:
        return None
    mx = sum(x for x, _ in pts) / len(pts)
    my = sum(y for _, y in pts) / len(pts)
    sxx = sum((x - mx) ** 2 for x, _ in pts)
    sxy = sum((x - mx) * (y - my) for x, y in pts)
    return sxy / sxx if sxx > 0 else None


def oracle_ratio_at(rows, family, features):
    """Brute-force oracle / delfs at `features` input features in `family`: the case with
    that many, or the log-log interpolation between the two cases around it."""
    fam = sorted((r for r in rows if r["family"] == family), key=lambda r: r["features"])
    ratio = {id(r): r["oracle"]["seconds"] / r["seconds"] for r in fam}
    below = [r for r in fam if r["features"] <= features]
    above = [r for r in fam if r["features"] >= features]
    star = lambda r: "*" if r["oracle"]["extrapolated"] else ""
    if below and above and below[-1] is not above[0]:
        lo, hi = below[-1], above[0]
        t = math.log(features / lo["features"]) / math.log(hi["features"] / lo["features"])
        value = math.exp((1 - t) * math.log(ratio[id(lo)]) + t * math.log(ratio[id(hi)]))
        return value, (f"interpolated between {lo['label']}, {fmt_n(lo['features'])} features: "
                       f"{ratio[id(lo)]:,.0f}{star(lo)}, and {hi['label']}, {fmt_n(hi['features'])}: "
                       f"{ratio[id(hi)]:,.0f}{star(hi)}")
    r = (above or below)[0] if above else below[-1]
    return ratio[id(r)], f"{r['label']}, {fmt_n(r['features'])} features{star(r)}"


def fmt_s(x):
    if x is None:
        return "-"
    if x >= 100:
        return f"{x:.0f}"
    if x >= 1:
        return f"{x:.2f}"
    if x >= 0.01:
        return f"{x:.3f}"
    return f"{x:.2g}"


def fmt_n(n):
    return f"{n:,}" if isinstance(n, int) else "-"


# --- the picture ---------------------------------------------------------------------

def scaling_svg(rows):
    """Two log-log panels: time and peak memory against final vertices, delfs (filled)
    and the floor (hollow), one colour per family."""
    colours = {"segments2d": "#1f77b4", "real2d": "#17becf", "wheels3d": "#d62728",
               "triangles3d": "#ff7f0e", "real3d": "#9467bd"}
    W, H, M = 460, 360, 60
    xs = [r["vertices"] for r in rows]
    panels = [("seconds", "floor_seconds", "time (s)"),
              ("peak_kib", "floor_peak_kib", "peak resident memory (MiB)")]
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{2 * W}" height="{H + 40}" '
             f'font-family="sans-serif" font-size="11">',
             '<rect width="100%" height="100%" fill="white"/>']
    for k, (key, floor_key, title) in enumerate(panels):
        scale = (1 / 1024) if key == "peak_kib" else 1
        ys = [r[key] * scale for r in rows] + [r[floor_key] * scale for r in rows]
        ys = [y for y in ys if y > 0]
        lx0, lx1 = math.floor(math.log10(min(xs))), math.ceil(math.log10(max(xs)))
        ly0, ly1 = math.floor(math.log10(min(ys))), math.ceil(math.log10(max(ys)))
        ox = k * W

        def px(v):
            return ox + M + (math.log10(v) - lx0) / (lx1 - lx0) * (W - M - 20)

        def py(v):
            return H - M + 20 - (math.log10(v) - ly0) / max(ly1 - ly0, 1) * (H - M - 10)

        parts.append(f'<text x="{ox + W / 2}" y="16" text-anchor="middle" font-size="13">{title} '
                     f'against final vertices</text>')
        for e in range(lx0, lx1 + 1):
            x = px(10 ** e)
            parts.append(f'<line x1="{x:.1f}" y1="{py(10 ** ly0):.1f}" x2="{x:.1f}" y2="{py(10 ** ly1):.1f}" '
                         f'stroke="#ddd"/><text x="{x:.1f}" y="{py(10 ** ly0) + 14:.1f}" '
                         f'text-anchor="middle">1e{e}</text>')
        for e in range(ly0, ly1 + 1):
            y = py(10 ** e)
            parts.append(f'<line x1="{px(10 ** lx0):.1f}" y1="{y:.1f}" x2="{px(10 ** lx1):.1f}" y2="{y:.1f}" '
                         f'stroke="#ddd"/><text x="{px(10 ** lx0) - 4:.1f}" y="{y + 4:.1f}" '
                         f'text-anchor="end">1e{e}</text>')
        parts.append(f'<text x="{ox + W / 2}" y="{H + 10}" text-anchor="middle">final vertices</text>')
        for fam in colours:
            fam_rows = sorted((r for r in rows if r["family"] == fam), key=lambda r: r["vertices"])
            for which, hollow in ((key, False), (floor_key, True)):
                pts = [(px(r["vertices"]), py(r[which] * scale)) for r in fam_rows if r[which] > 0]
                if len(pts) > 1:
                    d = " ".join(f"{x:.1f},{y:.1f}" for x, y in pts)
                    dash = ' stroke-dasharray="4,3"' if hollow else ""
                    parts.append(f'<polyline points="{d}" fill="none" stroke="{colours[fam]}"{dash}/>')
                for x, y in pts:
                    fill = "white" if hollow else colours[fam]
                    parts.append(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="3.5" fill="{fill}" '
                                 f'stroke="{colours[fam]}"/>')
    ly = 34
    for fam, c in colours.items():
        parts.append(f'<circle cx="{M + 10}" cy="{ly}" r="3.5" fill="{c}"/><text x="{M + 18}" y="{ly + 4}">'
                     f'{fam}: delfs (filled), floor (hollow, dashed)</text>')
        ly += 14
    parts.append("</svg>")
    return "\n".join(parts) + "\n"


# --- the report ----------------------------------------------------------------------

def machine():
    cpu = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    mem = 0
    try:
        with open("/proc/meminfo") as f:
            mem = int(f.readline().split()[1]) / 1024 / 1024
    except (OSError, ValueError, IndexError):
        pass
    return f"{os.cpu_count()} cores ({cpu}), {mem:.0f} GiB memory, {platform.system()} {platform.release()}"


def version_of(cmd):
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=20)
        text = (out.stdout + out.stderr).strip().splitlines()
        return text[0] if text else "unknown"
    except (OSError, subprocess.TimeoutExpired):
        return "not found"


def report(rows, args, profile_text, started):
    lines = []
    add = lines.append
    two = [r for r in rows if r["dimension"] == 2]
    three = [r for r in rows if r["dimension"] == 3]
    largest2 = max(two, key=lambda r: r["vertices"])
    largest3 = max(three, key=lambda r: r["vertices"])
    exps = {fam: fit_exponent([r for r in rows if r["family"] == fam and r["vertices"] >= 10000])
            for fam in ("segments2d", "wheels3d", "triangles3d")}

    add("# delfs benchmarks")
    add("")
    add(f"Written by `{args.command}` (bench/run.py) on {started}, on {machine()}; "
        f"{args.reps} runs per measurement, medians. CGAL {CGAL_VERSION}, {TETGEN_VERSION}. "
        "Release build (-O2). The machine is shared and noisy: compare figures of one run "
        "with each other (every ratio below is of two figures measured in the same run), "
        "not with another run's.")
    add("")
    add("What is measured:")
    add("- **delfs**: `delfs-bench estimate` (bench/delfs_bench.cpp): Algorithm 3 (2D) or 4 (3D) "
        "on a read and validated input, in-process seconds of the estimate alone; peak resident "
        "memory of the whole process (reading included).")
    add("- **floor**: CGAL's Delaunay triangulation (`Delaunay_triangulation_2/3`, Epick, range "
        "insertion with spatial sort) of delfs's own final vertex set, built from scratch in a "
        "process of its own. No Delaunay refinement can cost less than building its output.")
    add("- **brute-force oracle**: delfs's exact lfs oracle (`oracle.h`) with `OracleIndex::kNone`: "
        "every feature measured at every query, which is what a user without delfs does (the "
        "O(n^2) scan). Queries: lfs at every input point (2D), lfs on every input segment (3D), "
        f"in a seeded random order; where a full run would take over {args.oracle_budget:.0f} s "
        "it is timed on a prefix of that order and extrapolated (marked *). The same oracle with "
        "its bounding-volume hierarchy (`kBvh`, the tests' oracle) is shown too.")
    add("- **peers**: CGAL's `make_conforming_Delaunay_2` (2D, from the constrained Delaunay "
        "triangulation of the input) and Algorithm 1 (Ruppert's rule, non-acute inputs only); "
        "Debian's `tetgen -p` (constrained Delaunay tetrahedralization) and `tetgen -pq` "
        "(quality mesh) on the same files, whole-process wall time, no output files written "
        "(`-NEF`).")
    add("")

    add("## Goals")
    add("")
    add("| goal | target | measured | met |")
    add("| --- | --- | --- | --- |")
    r2 = largest2["seconds"] / largest2["floor_seconds"]
    r3 = largest3["seconds"] / largest3["floor_seconds"]
    add(f"| delfs / floor, largest 2D input ({largest2['label']}, {fmt_n(largest2['vertices'])} vertices) "
        f"| <= 1.5 | {r2:.2f} | {'yes' if r2 <= 1.5 else 'no'} |")
    add(f"| delfs / floor, largest 3D input ({largest3['label']}, {fmt_n(largest3['vertices'])} vertices) "
        f"| <= 2.0 | {r3:.2f} | {'yes' if r3 <= 2.0 else 'no'} |")
    for fam, e in exps.items():
        if e is not None:
            add(f"| exponent of time against final vertices, {fam} (inputs with >= 10,000 vertices) "
                f"| <= 1.1 | {e:.2f} | {'yes' if e <= 1.1 else 'no'} |")
    for d, fam in ((2, "segments2d"), (3, "triangles3d")):
        ratio, how = oracle_ratio_at(rows, fam, 1e5)
        add(f"| brute-force oracle / delfs at 100,000 features, {d}D ({how}) | >= 1000 | {ratio:,.0f} "
            f"| {'yes' if ratio >= 1000 else 'no'} |")
    m2 = largest2["peak_kib"] / largest2["floor_peak_kib"]
    m3 = largest3["peak_kib"] / largest3["floor_peak_kib"]
    add(f"| peak memory / floor's, largest 2D input | <= 1.5 | {m2:.2f} | {'yes' if m2 <= 1.5 else 'no'} |")
    add(f"| peak memory / floor's, largest 3D input | <= 1.5 | {m3:.2f} | {'yes' if m3 <= 1.5 else 'no'} |")
    add("")
    add("Where a goal is missed, the section \"Where time goes\" says why.")
    add("")
    add(READING)
    add("")

    add("## Cost against the floor, memory")
    add("")
    add("| input | features | final vertices | delfs s | floor s | delfs / floor | µs per vertex "
        "| peak MiB | floor peak MiB | memory / floor | bytes per vertex | floor bytes per vertex |")
    add("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for r in rows:
        add(f"| {r['label']} | {fmt_n(r['features'])} | {fmt_n(r['vertices'])} | {fmt_s(r['seconds'])} "
            f"| {fmt_s(r['floor_seconds'])} | {r['seconds'] / r['floor_seconds']:.2f} "
            f"| {1e6 * r['seconds'] / r['vertices']:.2f} | {r['peak_kib'] / 1024:.1f} "
            f"| {r['floor_peak_kib'] / 1024:.1f} | {r['peak_kib'] / r['floor_peak_kib']:.2f} "
            f"| {1024 * r['peak_kib'] / r['vertices']:.0f} | {1024 * r['floor_peak_kib'] / r['vertices']:.0f} |")
    add("")
    add("Peak memory includes the process's fixed start-up share (a few MiB), which dominates "
        "the small inputs' ratios.")
    add("")

    add("## Against the brute-force oracle")
    add("")
    add("| input | features | queries | brute-force oracle s | oracle / delfs | oracle with BVH s |")
    add("| --- | ---: | ---: | ---: | ---: | ---: |")
    for r in rows:
        o = r["oracle"]
        bvh = r.get("oracle_bvh")
        add(f"| {r['label']} | {fmt_n(r['features'])} | {fmt_n(o['queries'])} "
            f"| {fmt_s(o['seconds'])}{'*' if o['extrapolated'] else ''} "
            f"| {o['seconds'] / r['seconds']:,.1f} | {fmt_s(bvh['seconds']) if bvh else '-'} |")
    add("")
    add("(*) extrapolated from the queries timed within the budget. The oracle answers one "
        "question per input point or segment; delfs answers it for every subsegment of a "
        "refined mesh, with the theorems' bounds, in one pass. The BVH oracle is exact and "
        "fast on these queries but is not what delfs replaces in a mesher: it needs the whole "
        "PLC in one index and gives no mesh.")
    add("")

    add("## Peers")
    add("")
    add("2D: same input, vertex count and seconds.")
    add("")
    add("| input | Algorithm 3 vertices | s | Algorithm 1 vertices | s | CGAL conforming vertices | s |")
    add("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    for r in two:
        a1 = (f"{fmt_n(r['a1_vertices'])} | {fmt_s(r['a1_seconds'])}" if "a1_vertices" in r
              else "refused (acute input) | -")
        add(f"| {r['label']} | {fmt_n(r['vertices'])} | {fmt_s(r['seconds'])} | {a1} "
            f"| {fmt_n(r['cgal_vertices'])} | {fmt_s(r['cgal_seconds'])} |")
    add("")
    add("3D: same input file; delfs in-process seconds, TetGen whole-process wall seconds "
        f"(stopped after {TETGEN_TIMEOUT} s; `c` keeps the convex hull of an input that encloses no volume).")
    add("")
    add("| input | Algorithm 4 vertices | s | tetgen | points | s | tetgen | points | s |")
    add("| --- | ---: | ---: | --- | ---: | ---: | --- | ---: | ---: |")
    for r in three:
        cells = []
        for key in ("tetgen_p", "tetgen_pq"):
            t = r.get(key, {})
            cells.append(f"`{t.get('switches', '')}` | {fmt_n(t.get('points'))} | {fmt_s(t.get('seconds'))}"
                         if "seconds" in t else f"`{t.get('switches', '')}` | {t.get('error', 'failed')} | -")
        add(f"| {r['label']} | {fmt_n(r['vertices'])} | {fmt_s(r['seconds'])} | {cells[0]} | {cells[1]} |")
    add("")
    add("TetGen solves a different problem (a tetrahedral mesh, conforming and, with -q, of "
        "bounded radius-edge ratio) and gives no lfs estimate; it is here as the cost of the "
        "mesher delfs's output feeds.")
    add("")

    add("## Scaling")
    add("")
    add("![time and memory against final vertices](bench/scaling.svg)")
    add("")
    add("| family | exponent of time against final vertices (>= 10,000 vertices) |")
    add("| --- | ---: |")
    for fam, e in exps.items():
        add(f"| {fam} | {'-' if e is None else f'{e:.2f}'} |")
    add("")
    add("3D seconds per step (medians):")
    add("")
    add("| input | 0 | 1a | 1b | 2a | 2b |")
    add("| --- | ---: | ---: | ---: | ---: | ---: |")
    for r in three:
        s = r["steps"]
        add(f"| {r['label']} | " + " | ".join(fmt_s(s.get(k)) for k in ("0", "1a", "1b", "2a", "2b")) + " |")
    add("")

    add("## Where time goes")
    add("")
    add(profile_text)
    add("")
    return "\n".join(lines) + "\n"


# What the figures mean and why the goals that are missed are missed. Kept by hand with
# the code (it describes the algorithms, not one run); the figures it quotes are the
# tables' own.
READING = """**Reading the goals.**

- *delfs / floor.* The floor builds one Delaunay triangulation of points it gets all at
  once, sorted along a space-filling curve. delfs builds the same final triangulation one
  point at a time, each point chosen by a test on the current mesh, and for each
  insertion does the paper's local work: in 2D it re-tests the subsegments at the new
  vertex's Delaunay neighbours against it (one exact predicate each) and tests each
  subsegment in full when it leaves the queue; in 3D Step 2b, which inserts nine in ten
  of the vertices, it tests every new face triangle against the Delaunay neighbours of
  its three corners, finds the circumcentre's future Delaunay neighbours (its conflict
  zone in the tetrahedralization) for the safety rule before inserting it, keeps a
  constrained triangulation per face in step, and throws away the triangles the safety
  rule rejects (on the wheels about two for every vertex inserted). None of this is a
  rescan; it is a constant amount of work per vertex, several times what inserting the
  vertex costs, which is why the ratio is flat in the input size rather than near 1. The
  profile below shows the split (on the largest input, a soup of triangles: neighbour
  walks around the corners of new face triangles and their tests lead). The goals of 2.0
  in 3D and 1.5 in 2D are missed by these factors. What the profiles showed out of
  proportion was fixed while writing this benchmark: the 2D re-queue re-tested every
  subsegment near a new vertex in full (now against the new vertex alone, 2.2 times
  faster), the diametral tests had no floating-point filter of their own, and 3D Step 2b
  searched each circumcentre's conflict zone twice (once for the safety rule, once to
  insert) and walked around the same vertices again and again between two insertions
  (the zone is now reused and the walks cached: about 20% off Step 2b; outputs unchanged,
  byte for byte).
- *Exponent.* In 3D time per final vertex stays nearly constant from ten thousand to a
  million vertices (the work is local). In 2D it grows slowly (about 2 µs per vertex at
  100,000 vertices, 5 at 3.8 million): the refinement inserts its vertices longest
  subsegment first over the whole input, so consecutive insertions land far apart in
  memory once the mesh outgrows the caches, where the floor inserts in spatial order.
  (That is our reading; this machine's perf gives no hardware cache counters to confirm
  it.) Processing in spatial order within a length class would keep the work local in
  memory too, but the proofs use strict longest-first order, so we have not changed it.
- *Brute-force oracle.* In 2D the oracle measures every feature at every input point:
  quadratic, so the ratio grows with the input: short of 1,000 at 100,000 features (by
  interpolation), past it at 600,000. In 3D the oracle is asked for lfs on the input segments only (one query per
  input segment), while delfs refines the whole PLC (segments and faces, to the theorems'
  bounds, with 10 to 100 vertices per input feature on these inputs): at 100,000 features
  the quadratic oracle is still cheaper than the whole 3D refinement.
- *Memory.* delfs keeps, besides the triangulation the floor builds, a label per vertex,
  the subsegment chains, one constrained triangulation per face (3D; its share is small
  on the triangle soups, large on the wheels and CAD parts, which have many vertices on
  faces) and its queues.
- *Peers.* CGAL's `make_conforming_Delaunay_2` inserts fewer vertices than Algorithms 1
  and 3 because it only needs every segment to become a union of Delaunay edges, while
  both of delfs's rules empty diametral disks (Gabriel edges) and Algorithm 3 resolves the
  local feature size. TetGen's `-p` inserts no vertex at all (a constrained Delaunay
  tetrahedralization of the input) and `-pq` only what its quality bound needs; neither
  resolves lfs, which is why they are two orders of magnitude faster. `-pqc` on the open
  `wedge-1.smesh` (not run here: the closed file takes `-pq`) ran past 60 s, and on
  `spike-1-10.smesh` aborted, in a check made while writing this benchmark: small input
  angles, the inputs delfs is for."""


# --- the profile ---------------------------------------------------------------------

PROFILE_GROUPS = [
    ("Step 0 (Mesh3d constructor)", r"Mesh3d::Mesh3d"),
    ("Step 1a", r"refine3d::step1a\b"),
    ("Step 1b", r"refine3d::step1b\b"),
    ("Step 2a", r"refine3d::step2a\b"),
    ("Step 2b", r"refine3d::step2b\b(?!_)"),
    ("  point location (3D locate, face locate_visible)", r"Mesh3d::locate\b|FaceMesh::locate_visible"),
    ("  conflict zones for the safety rule (future_neighbours)", r"Mesh3d::future_neighbours"),
    ("  insertion (3D and face meshes)", r"Mesh3d::insert_on_segment|Mesh3d::insert_in_face"),
    ("  Delaunay neighbour queries (Mesh3d::neighbours)", r"Mesh3d::neighbours"),
    ("  Step 2b triangle test (step2b_triangle_unacceptable)", r"step2b_triangle_unacceptable"),
    ("  witness tests (spindle_sees_witness)", r"spindle_sees_witness"),
    ("  queue work (hash set of queued triangles, heaps)", r"_Hashtable|__adjust_heap|__push_heap"),
    ("  exact arithmetic fallbacks (Mpzf, GMP)", r"Mpzf|__gmp|Gmpq"),
]


def profile(case_path, opts):
    if not shutil.which("perf"):
        return "perf is not installed (Debian's linux-perf): no profile in this run."
    data = os.path.join(WORK, "perf.data")
    cmd = ["perf", "record", "-F", "49", "--call-graph", "dwarf,16384", "-o", data, "--",
           BENCH, "estimate", case_path, *opts]
    try:
        if not REPORT_ONLY:
            subprocess.run(cmd, check=True, capture_output=True, text=True)
        rep = subprocess.run(["perf", "report", "-i", data, "--children", "--stdio", "-g", "none",
                              "--percent-limit", "0.2"], check=True, capture_output=True, text=True).stdout
    except (subprocess.CalledProcessError, OSError) as e:
        return f"perf failed here ({e}); no profile in this run."
    # Lines: children% self% command object [.] symbol; keep the largest share per symbol.
    # Template arguments are dropped before matching: CGAL's kernel types name Mpzf, say,
    # in every filtered predicate's signature.
    entries = []
    for line in rep.splitlines():
        m = re.match(r"\s*([\d.]+)%\s+([\d.]+)%\s+\S+\s+\S+\s+\[\.\]\s+(.*)", line)
        if m:
            entries.append((float(m.group(1)), float(m.group(2)), strip_templates(m.group(3))))
    out = [f"`{' '.join(['perf', 'record', '-F', '49', '--call-graph', 'dwarf,16384', '--', 'delfs-bench', 'estimate', os.path.relpath(case_path, ROOT), *opts])}`, "
           "then `perf report --children`: the share of all samples spent in each part, callees "
           "included (the indented parts are inside the steps, and may overlap each other).",
           "", "| part | share of samples |", "| --- | ---: |"]
    for name, pattern in PROFILE_GROUPS:
        share = max((c for c, _, sym in entries if re.search(pattern, sym)), default=0.0)
        out.append(f"| {name} | {share:.1f}% |")
    out.append("")
    out.append("The ten functions with the most samples of their own:")
    out.append("")
    out.append("| self | function |")
    out.append("| ---: | --- |")
    for c, s, sym in sorted(entries, key=lambda e: -e[1])[:10]:
        out.append(f"| {s:.1f}% | `{sym[:110]}` |")
    return "\n".join(out)


def strip_templates(symbol):
    while re.search(r"<[^<>]*>", symbol):
        symbol = re.sub(r"<[^<>]*>", "", symbol)
    return symbol


def main():
    global WORK, BENCH, TETGEN, CGAL_VERSION, TETGEN_VERSION, TETGEN_TIMEOUT, REPORT_ONLY
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    p.add_argument("--reps", type=int, default=3)
    p.add_argument("--oracle-budget", type=float, default=30.0)
    p.add_argument("--quick", action="store_true", help="small inputs only (a smoke run)")
    p.add_argument("--tetgen-timeout", type=int, default=120)
    p.add_argument("--report-only", action="store_true",
                   help="rewrite the report from the last run's results.json and perf.data")
    p.add_argument("--no-profile", action="store_true")
    p.add_argument("--out", default=os.path.join(ROOT, "BENCHMARKS.md"))
    p.add_argument("--svg", default=os.path.join(ROOT, "bench", "scaling.svg"))
    args = p.parse_args()
    args.command = "make bench" if not args.quick else "bench/run.py --quick"
    BENCH = os.path.join(args.build, "delfs-bench")
    TETGEN_TIMEOUT = args.tetgen_timeout
    TETGEN = shutil.which("tetgen") or "tetgen"
    WORK = os.path.join(args.build, "bench-work")
    os.makedirs(WORK, exist_ok=True)
    CGAL_VERSION = "unknown"
    try:
        with open("/usr/include/CGAL/version.h") as f:
            m = re.search(r'#define CGAL_VERSION\s+(\S+)', f.read())
            CGAL_VERSION = m.group(1) if m else "unknown"
    except OSError:
        pass
    TETGEN_VERSION = "TetGen (Debian package " + version_of(["dpkg-query", "-W", "-f=${Version}", "tetgen"]) + ")"
    REPORT_ONLY = args.report_only
    started = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    results_path = os.path.join(WORK, "results.json")
    rows = []
    if REPORT_ONLY:
        with open(results_path) as f:
            saved = json.load(f)
        rows, started = saved["rows"], saved["started"]
    for case in [] if REPORT_ONLY else cases(args.quick):
        row = run_case(case, args.reps, args.oracle_budget)
        bvh, _, _ = repeat([BENCH, "oracle", input_path(case[2]), *case[3], "--index", "bvh",
                            "--budget", str(args.oracle_budget)], 1)
        row["oracle_bvh"] = bvh[0]
        rows.append(row)
        log(f"[bench]   {row['vertices']} vertices, {row['seconds']:.3f} s, floor {row['floor_seconds']:.3f} s")
    if not REPORT_ONLY:
        with open(results_path, "w") as f:
            json.dump({"started": started, "rows": rows}, f, indent=1)
    largest3 = max((c for c in cases(args.quick) if c[4] == 3),
                   key=lambda c: next(r["vertices"] for r in rows if r["label"] == c[1]))
    profile_text = ("No profile in this run (--no-profile)." if args.no_profile
                    else profile(input_path(largest3[2]), largest3[3]))
    with open(args.svg, "w") as f:
        f.write(scaling_svg(rows))
    with open(args.out, "w") as f:
        f.write(report(rows, args, profile_text, started))
    log(f"[bench] wrote {os.path.relpath(args.out, ROOT)} and {os.path.relpath(args.svg, ROOT)}")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""delfs benchmarks: runs every measurement of BENCHMARKS.md and writes that file and
bench/scaling.svg (`make bench`; see BENCHMARKS.md for what each figure means).

Every command runs in its own process, several times; the figures are medians. Times
are the in-process seconds each program reports for the part named (delfs-bench prints
them), or the whole process's wall-clock seconds for programs that report none
(TetGen); peak memory is each process's maximum resident set (wait4). The inputs are
generated deterministically by delfs-bench or taken from ../shared/data/.

With --before REV, REV's delfs-bench is built in a git worktree under build/ and every
delfs figure (time, vertices, memory, Step 2b rate, output-size measure) is measured with
both binaries in the same run, interleaved per input (before, after, before, after, ...).
"""

import argparse
import datetime
import hashlib
import json
import math
import os
import platform
import re
import resource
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
    Timeout (after killing it) past `timeout` seconds, RuntimeError on a failure. The
    process's address space is limited to MEM_LIMIT bytes (a shared machine: a run that
    would take all its memory fails instead)."""
    start = time.perf_counter()
    out_path = os.path.join(WORK, "stdout.tmp")
    err_path = os.path.join(WORK, "stderr.tmp")
    with open(out_path, "w") as out_f, open(err_path, "w") as err_f:
        pid = os.fork()
        if pid == 0:
            try:
                if cwd:
                    os.chdir(cwd)
                if MEM_LIMIT:
                    resource.setrlimit(resource.RLIMIT_AS, (MEM_LIMIT, MEM_LIMIT))
                os.dup2(out_f.fileno(), 1)
                os.dup2(err_f.fileno(), 2)
                os.execvp(cmd[0], cmd)
            finally:
                os._exit(127)
        while True:
            done, status, usage = os.wait4(pid, os.WNOHANG if timeout else 0)
            if done:
                break
            if timeout and time.perf_counter() - start > timeout:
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

# Pairs of segments whose final mesh has about 10 million vertices: 400,000 pairs give
# 3,762,768, and the count grows linearly with the pairs.
SEGMENTS2D_10M = 1_063_000

# The triangulated mechanical parts of ../shared/data/3d (SOURCES.md), with their options.
CAD_PARTS = [("fandisk.off", ["--merge-coplanar"]), ("joint.off", []), ("casting.off", []),
             ("anchor.off", []), ("step.off", [])]
CAD_PARTS_QUICK = [("joint.off", []), ("step.off", [])]


def cases(quick):
    """Dicts: family, label, spec (input path or generator spec), opts (delfs options),
    dim, and optionally reps (overrides --reps), scaling_only (delfs and the floor only:
    no oracle, no peers) and cad (a CAD part: run under --cad-time-limit)."""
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
        add("real2d", f, os.path.join(DATA, "2d", f), [], 2)
    for n in wheels:
        add("wheels3d", f"wheels3d-{n}", ("wheels3d", n), [], 3)
    for n in tri3d:
        add("triangles3d", f"triangles3d-{n}", ("triangles3d", n), [], 3)
    for f in ["spike-1-10.smesh", "wedge-1.smesh"]:
        add("real3d", f, os.path.join(DATA, "3d", f), [], 3)
    for f, opts in CAD_PARTS_QUICK if quick else CAD_PARTS:
        add("cad", f + (" (merged)" if opts else ""), os.path.join(DATA, "3d", f), opts, 3,
            reps=1, cad=True)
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
    m = re.search(r"Mesh points:\s*(\d+)", stdout)
    return int(m.group(1)) if m else None


# --- the two binaries ----------------------------------------------------------------

class Binary:
    """One delfs-bench: its path, its name in the report, and what its usage text lists
    (verbs and options), so that an older one is only asked what it knows."""

    def __init__(self, name, path):
        self.name, self.path = name, path
        usage = subprocess.run([path], capture_output=True, text=True).stderr
        self.words = set(re.findall(r"--[a-z0-9-]+|(?<=delfs-bench )[a-z]+", usage))

    def knows(self, word):
        return word in self.words


def digest(path):
    """The SHA-256 of a file: which delfs-bench measured a row (--resume and --redo only
    mix rows of the same binary)."""
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def build_before(rev, build_root):
    """Builds REV's delfs-bench (Release, ccache if present) in a git worktree under
    build/ and returns its path and REV's short hash and subject."""
    wt = os.path.join(build_root, "bench-before")
    if os.path.isdir(os.path.join(wt, ".git")) or os.path.isfile(os.path.join(wt, ".git")):
        subprocess.run(["git", "-C", wt, "checkout", "--quiet", "--detach", "--force", rev], check=True)
    else:
        subprocess.run(["git", "-C", ROOT, "worktree", "add", "--detach", wt, rev], check=True,
                       stdout=subprocess.DEVNULL)
    bdir = os.path.join(wt, "build", "bench")
    config = ["cmake", "-S", wt, "-B", bdir, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
              "-DDELFS_BUILD_BENCH=ON", "-DDELFS_BUILD_TESTS=OFF", "-DDELFS_BUILD_PYTHON=OFF",
              "-DDELFS_INSTALL=OFF"]
    if shutil.which("ccache"):
        config.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
    log(f"[bench] building {rev}'s delfs-bench in {os.path.relpath(wt, ROOT)}")
    subprocess.run(config, check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", bdir, "-j2", "--target", "delfs-bench"], check=True,
                   stdout=subprocess.DEVNULL)
    described = subprocess.run(["git", "-C", wt, "log", "-1", "--format=%h%n%s"], check=True,
                               capture_output=True, text=True).stdout.strip().split("\n", 1)
    return os.path.join(bdir, "delfs-bench"), described[0], described[-1]


def limit_options(case, binary, args):
    """The stop options a CAD part runs with, as far as `binary` knows them, and the
    driver's own timeout (the only limit for a binary without --time-limit)."""
    if not case.get("cad"):
        return [], None
    opts = []
    if binary.knows("--time-limit"):
        opts += ["--time-limit", str(args.cad_time_limit)]
    if binary.knows("--max-vertices"):
        opts += ["--max-vertices", str(args.cad_max_vertices)]
    timeout = args.cad_time_limit * 1.5 + 120 if binary.knows("--time-limit") else args.cad_time_limit
    return opts, timeout


def delfs_figures(results, peaks, dim):
    """The delfs figures of one binary's runs of one input (medians)."""
    last = results[-1]
    fig = dict(points=last["points"], segments=last["segments"], faces=last.get("faces", 0),
               vertices=last["vertices"], status=last["status"],
               seconds=med(results, "seconds"), seconds_read=med(results, "seconds_read"),
               peak_kib=median(peaks), runs=[r["seconds"] for r in results])
    fig["features"] = fig["points"] + fig["segments"] + fig["faces"]
    for key in ("on_segments", "on_faces", "subsegments", "stopped_in_step", "closed"):
        if key in last:
            fig[key] = last[key]
    if dim == 3:
        fig["steps"] = {k: median([r["steps"][k]["seconds"] for r in results]) for k in last["steps"]}
        two_b = last["steps"].get("2b")
        if two_b:
            # Older binaries give no "inserted": the vertex counts after Steps 2a and 2b.
            inserted = two_b.get("inserted", two_b["vertices"] - last["steps"].get("2a", {}).get("vertices", 0))
            seconds = fig["steps"]["2b"]
            fig["step2b_inserted"] = inserted
            fig["step2b_seconds"] = seconds
            fig["step2b_rate"] = inserted / seconds if seconds > 0 else None
    return fig


def run_delfs(case, path, binaries, reps, args):
    """Runs `delfs-bench estimate` with each binary, interleaved (A, B, A, B, ...);
    returns one dict of figures per binary (or {"error": ...})."""
    runs = {b.name: ([], []) for b in binaries}
    errors = {}
    for _ in range(reps):
        for b in binaries:
            if b.name in errors:
                continue
            opts, timeout = limit_options(case, b, args)
            dump = os.path.join(WORK, f"dump-{b.name}.bin")
            try:
                out, _, peak = measure([b.path, "estimate", path, *case["opts"], *opts, "--dump", dump],
                                       timeout=timeout)
                runs[b.name][0].append(json.loads(out.strip().splitlines()[-1]))
                runs[b.name][1].append(peak)
            except Timeout as e:
                errors[b.name] = {"error": f"stopped by the driver ({e}; no --time-limit in this binary)",
                                  "status": "killed"}
            except RuntimeError as e:
                errors[b.name] = {"error": str(e)[:300], "status": "failed"}
    figs = {}
    for b in binaries:
        results, peaks = runs[b.name]
        figs[b.name] = delfs_figures(results, peaks, case["dim"]) if results else errors[b.name]
    return figs


def run_measure(case, path, binaries, row, args):
    """The output-size measure (delfs-bench measure) with each binary that has the verb,
    once each, interleaved; a stopped run is not measured."""
    out = {}
    for b in binaries:
        fig = row if b.name == "after" else row.get("before", {})
        if not b.knows("measure"):
            out[b.name] = {"measured": False, "missing": True,
                           "reason": f"{b.name}'s delfs-bench has no measure verb"}
            continue
        if fig.get("status") != "complete":
            out[b.name] = {"measured": False, "reason": f"the run did not complete ({fig.get('status', 'failed')})"}
            continue
        opts, _ = limit_options(case, b, args)
        timeout = 3 * fig["seconds"] + 2 * args.measure_budget + 120
        try:
            res, _, _ = repeat([b.path, "measure", path, *case["opts"], *opts,
                                "--measure-budget", str(args.measure_budget)], 1, timeout=timeout)
            out[b.name] = res[0]
        except RuntimeError as e:
            out[b.name] = {"measured": False, "reason": str(e)[:200]}
    return out


def run_case(case, binaries, args):
    family, label, opts, dim = case["family"], case["label"], case["opts"], case["dim"]
    reps = case.get("reps", args.reps)
    path = input_path(case["spec"])
    log(f"[bench] {label}")
    row = {"family": family, "label": label, "dimension": dim, "input": os.path.relpath(path, ROOT),
           "reps": reps, "cad": bool(case.get("cad")), "scaling_only": bool(case.get("scaling_only")),
           "triangles": off_triangles(path)}
    figs = run_delfs(case, path, binaries, reps, args)
    if "error" in figs["after"]:
        raise RuntimeError(f"{label}: {figs['after']['error']}")
    row.update(figs["after"])
    dump = os.path.join(WORK, "dump-after.bin")
    floor, _, floor_peak = repeat([BENCH, "floor", dump], reps)
    row.update(floor_seconds=med(floor, "seconds"), floor_peak_kib=floor_peak)
    if "before" in figs:
        before = row["before"] = figs["before"]
        if "error" not in before:
            if before["vertices"] == row["vertices"]:
                before.update(floor_seconds=row["floor_seconds"], floor_peak_kib=row["floor_peak_kib"])
            else:  # a different output: its own floor
                fl, _, fl_peak = repeat([BENCH, "floor", os.path.join(WORK, "dump-before.bin")], reps)
                before.update(floor_seconds=med(fl, "seconds"), floor_peak_kib=fl_peak)
    if dim == 3:
        measures = run_measure(case, path, binaries, row, args)
        row["measure"] = measures["after"]
        if "before" in row and "before" in measures:
            row["before"]["measure"] = measures["before"]
    if row["scaling_only"]:
        return row
    oracle, _, _ = repeat([BENCH, "oracle", path, *opts, "--budget", str(args.oracle_budget)], 1)
    row["oracle"] = oracle[0]
    bvh, _, _ = repeat([BENCH, "oracle", path, *opts, "--index", "bvh", "--budget", str(args.oracle_budget)], 1)
    row["oracle_bvh"] = bvh[0]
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
        hull = "" if row.get("closed") else "c"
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
    fam = sorted((r for r in rows if r["family"] == family and "oracle" in r), key=lambda r: r["features"])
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
               "triangles3d": "#ff7f0e", "real3d": "#9467bd", "cad": "#2ca02c"}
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


def ratio(a, b):
    return a / b if a is not None and b else None


def fmt_r(x, digits=2):
    return "-" if x is None else f"{x:.{digits}f}"


def yes(value, target, lower=False):
    if value is None:
        return "-"
    return "yes" if (value >= target if lower else value <= target) else "no"


def complete(fig):
    return fig is not None and fig.get("status") == "complete"


def side(row, which):
    """A row's figures for `which` ("after": the row itself; "before": row["before"]),
    None where that binary gave none."""
    if which == "after":
        return row
    fig = row.get("before")
    return fig if fig and "error" not in fig else None


def floor_ratio(fig):
    return ratio(fig.get("seconds"), fig.get("floor_seconds")) if fig else None


def memory_ratio(fig):
    return ratio(fig.get("peak_kib"), fig.get("floor_peak_kib")) if fig else None


def goal_figures(rows, which):
    """Issue 11's goal figures for one binary: {name: (value, detail)}."""
    g = {}
    figs = [(r, side(r, which)) for r in rows]
    seg = [(r, f) for r, f in figs if r["family"] == "segments2d" and f]
    pairs = [(r, f) for r, f in seg if r["label"] == "segments2d-400000"] or \
        sorted((x for x in seg if not x[0]["scaling_only"]), key=lambda x: x[0]["vertices"])[-1:]
    if pairs:
        r, f = pairs[0]
        g["floor2d"] = (floor_ratio(f), f"{r['label']}, {fmt_n(f['vertices'])} vertices")
    three = [(r, f) for r, f in figs if r["family"] in ("wheels3d", "triangles3d", "cad")
             or r["label"].startswith("fandisk")]
    # A run stopped by the vertex budget did all its work at the rate measured (the
    # theorems ask for more vertices than the budget allows: step.off's needles); its
    # partial ratio counts. A run stopped by the clock, or killed, counts against the goal.
    capped = [r["label"] for r, f in three if f and f.get("status") == "vertex-budget"]
    done3 = [(r, f) for r, f in three if f and (complete(f) or r["label"] in capped) and floor_ratio(f)]
    unfinished = [r["label"] for r, f in three if not complete(f) and r["label"] not in capped]
    if done3:
        r, f = max(done3, key=lambda x: floor_ratio(x[1]))
        detail = f"worst: {r['label']}, {fmt_n(f['vertices'])} vertices, of {len(done3)} runs"
        if capped:
            detail += "; " + ", ".join(capped) + " stopped at the vertex budget (its partial run counts)"
        if unfinished:
            detail += f"; did not finish: {', '.join(unfinished)}"
        g["floor3d"] = (floor_ratio(f), detail, not unfinished)
    for fam in ("segments2d", "wheels3d", "triangles3d"):
        fam_figs = [f for r, f in figs if r["family"] == fam and f and complete(f) and f["vertices"] >= 10000]
        e = fit_exponent(fam_figs)
        if e is not None:
            lo, hi = min(f["vertices"] for f in fam_figs), max(f["vertices"] for f in fam_figs)
            g["exp_" + fam] = (e, f"{len(fam_figs)} inputs, {fmt_n(lo)} to {fmt_n(hi)} vertices")
    for d in (2, 3):
        done = [(r, f) for r, f in figs if r["dimension"] == d and f and complete(f) and f.get("floor_peak_kib")]
        if done:
            r, f = max(done, key=lambda x: x[1]["vertices"])
            g[f"mem{d}d"] = (memory_ratio(f), f"largest finished {d}D input, {r['label']}")
    measured = [(r, (f.get("measure") or {})) for r, f in figs if r["dimension"] == 3 and f]
    ok = [(r, m) for r, m in measured if m.get("measured")]
    missing = [r["label"] for r, m in measured if not m.get("measured")]
    if ok:
        r, m = max(ok, key=lambda x: x[1]["measure"])
        detail = f"worst: {r['label']}, of {len(ok)} measured"
        if missing:
            detail += f"; not measured: {len(missing)}"
        g["measure"] = (m["measure"], detail)
    rates = [(r, f["step2b_rate"]) for r, f in figs
             if r["dimension"] == 3 and f and f.get("step2b_rate") is not None]
    if len(rates) >= 2:
        mid = median([x for _, x in rates])
        r, low = min(rates, key=lambda x: x[1])
        g["rate"] = (low / mid, f"lowest: {r['label']}, {low:,.0f} vertices/s; median {mid:,.0f}, "
                                f"of {len(rates)} inputs")
    return g


GOALS = [  # key, description, target text, target, is_lower, our goal (or None)
    ("floor2d", "delfs / floor, 2D", "<= 2 (our goal 1.5)", 2.0, False, 1.5),
    ("floor3d", "delfs / floor, 3D: triangle soups, wheels, fandisk, CAD parts", "<= 3 (our goal 2)",
     3.0, False, 2.0),
    ("exp_segments2d", "exponent of time against final vertices, segments2d (issue 11: 10^4 to 10^7 vertices)",
     "<= 1.1", 1.1, False, None),
    ("exp_wheels3d", "exponent of time against final vertices, wheels3d (>= 10^4 vertices)", "<= 1.1",
     1.1, False, None),
    ("exp_triangles3d", "exponent of time against final vertices, triangles3d (>= 10^4 vertices)",
     "<= 1.1", 1.1, False, None),
    ("mem2d", "peak memory / floor's, 2D", "<= 1.5", 1.5, False, None),
    ("mem3d", "peak memory / floor's, 3D", "<= 1.5", 1.5, False, None),
    ("measure", "output-size measure (issue 11), 3D", "<= 2", 2.0, False, None),
    ("rate", "lowest Step 2b rate / median rate, 3D", ">= 1/3", 1 / 3, True, None),
]


def goals_table(rows, have_before, before_name):
    after = goal_figures(rows, "after")
    before = goal_figures(rows, "before") if have_before else {}
    lines = []
    if have_before:
        lines += [f"| goal | target | before ({before_name}) | after | after / before | met (after) |",
                  "| --- | --- | ---: | ---: | ---: | --- |"]
    else:
        lines += ["| goal | target | measured | met |", "| --- | --- | ---: | --- |"]
    for key, desc, target_text, target, lower, ours in GOALS:
        if key not in after:
            lines.append(f"| {desc} | {target_text} | " + ("- | " if have_before else "")
                         + ("not measured in this run | - | -" if have_before else "not measured in this run | -")
                         + " |")
            continue
        value, detail = after[key][0], after[key][1]
        met = yes(value, target, lower)
        if len(after[key]) > 2 and not after[key][2]:
            met = "no (a run did not finish)"
        elif ours is not None and value is not None:
            met += f" (our goal: {yes(value, ours, lower)})"
        cell = f"{value:.2f}" if value is not None else "-"
        if have_before:
            b = before.get(key, (None,))[0]
            lines.append(f"| {desc} ({detail}) | {target_text} | {fmt_r(b)} | {cell} "
                         f"| {fmt_r(ratio(value, b))} | {met} |")
        else:
            lines.append(f"| {desc} ({detail}) | {target_text} | {cell} | {met} |")
    for d, fam in ((2, "segments2d"), (3, "triangles3d")):
        fam_rows = [r for r in rows if r["family"] == fam and "oracle" in r]
        if not fam_rows:
            continue
        value, how = oracle_ratio_at(rows, fam, 1e5)
        desc = f"brute-force oracle / delfs at 100,000 features, {d}D ({how})"
        if have_before:
            lines.append(f"| {desc} | >= 1000 | - | {value:,.0f} | - | {yes(value, 1000, True)} |")
        else:
            lines.append(f"| {desc} | >= 1000 | {value:,.0f} | {yes(value, 1000, True)} |")
    return lines


def label_of(r):
    return r["label"] + ("" if complete(r) else f" ({r['status']})")


def measure_cell(m):
    if not m:
        return "-"
    if m.get("measured"):
        return f"{m['measure']:.2f}"
    return "-" if m.get("missing") else "not measured"


def redone_sentence(redone):
    """One sentence naming the rows measured again with --redo, and when."""
    if not redone:
        return ""
    labels = ", ".join(r["label"] for r in redone)
    times = sorted(r["at"] for r in redone)
    when = times[0] if times[0] == times[-1] else f"{times[0]} to {times[-1][-9:]}"
    return (f" The rows of {labels} were measured again ({when}, `bench/run.py --redo`): "
            "their first measurement had shared the machine with another job of ours.")


def report(rows, args, profile_text, heap_text, started, before_name=None, before_subject=""):
    lines = []
    add = lines.append
    have_before = any("before" in r for r in rows)
    two = [r for r in rows if r["dimension"] == 2]
    three = [r for r in rows if r["dimension"] == 3]
    full = [r for r in rows if not r["scaling_only"]]

    add("# delfs benchmarks")
    add("")
    reps_note = sorted({r["label"] for r in rows if r["reps"] != args.reps})
    add(f"Written by `{args.command}` (bench/run.py) on {started}, on {machine()}; "
        f"{args.reps} runs per measurement, medians"
        + (f" (one run for {', '.join(reps_note)})" if reps_note else "")
        + f". CGAL {CGAL_VERSION}, {TETGEN_VERSION}. "
        "Release build (-O2). The machine is shared and noisy: compare figures of one run "
        "with each other (every ratio below is of two figures measured in the same run), "
        "not with another run's."
        + redone_sentence(getattr(args, "redone", [])))
    add("")
    if have_before:
        add(f"**Before and after.** *After* is this tree ({AFTER_NAME}); *before* is `{before_name}` "
            f"({before_subject}), "
            "its `delfs-bench` built in a git worktree under build/ (Release, -O2). Every delfs "
            "figure was measured with both binaries in this run, interleaved per input (before, "
            "after, before, after, ...); the floor, the oracle and the peers with after's only. A "
            "\"-\" is a figure the before binary does not report (a verb or JSON field it lacks).")
        add("")
    add("What is measured:")
    add("- **delfs**: `delfs-bench estimate` (bench/delfs_bench.cpp): Algorithm 3 (2D) or 4 (3D) "
        "on a read and validated input, in-process seconds of the estimate alone; peak resident "
        "memory of the whole process (reading included). In 3D also the final vertices by "
        "label (on segments, on faces) and Step 2b's inserted vertices and seconds.")
    add("- **floor**: CGAL's Delaunay triangulation (`Delaunay_triangulation_2/3`, Epick, range "
        "insertion with spatial sort) of delfs's own final vertex set, built from scratch in a "
        "process of its own. No Delaunay refinement can cost less than building its output.")
    add("- **output-size measure** (issue 11): `delfs-bench measure` runs the estimate again and "
        "checks every subsegment s with the oracle and its BVH (`check_3d`): the number of "
        "subsegments over the sum of |s| / min(sqrt(2) fs_1(s), 5/3 lfs(s)); 1 if every "
        "subsegment sat at Theorem 5's upper bound. Skipped where the check would take over "
        f"{args.measure_budget:.0f} s (predicted from a random sample of the subsegments).")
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
    big = [r for r in rows if r["scaling_only"]]
    if big:
        add(f"- **{', '.join(r['label'] for r in big)}** (about 10^7 final vertices) is timed "
            "against the floor only (no oracle, no peers), one run, for the 2D exponent.")
    cad = [r for r in rows if r["cad"]]
    if cad:
        add(f"- **CAD parts** run with `--time-limit {args.cad_time_limit:g}` and `--max-vertices "
            f"{args.cad_max_vertices}` (a stopped run is reported as stopped, with its vertex "
            "count), one run each.")
    add("")

    add("## Goals")
    add("")
    lines += goals_table(rows, have_before, before_name)
    add("")
    add("Goals and targets are issue 11's. A run stopped by the clock, or killed, counts against "
        "the 3D goal; one stopped by the vertex budget counts with its partial ratio; the other "
        "ratios are of finished runs. Where a goal is missed, the section "
        "\"Where time goes\" and the reading below say what is known.")
    add("")
    add(READING)
    add("")

    if have_before:
        add("## Before and after")
        add("")
        add("| input | vertices before | after | s before | after | after / before | peak MiB before "
            "| after | after / before | delfs / floor before | after | Step 2b rate before | after |")
        add("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
        for r in rows:
            b = side(r, "before") or {}
            err = r.get("before", {}).get("error")
            bv = fmt_n(b.get("vertices")) + ("" if not b or complete(b) else f" ({b['status']})")
            if err:
                bv = r["before"]["status"]
            add(f"| {label_of(r)} | {bv} | {fmt_n(r['vertices'])} | {fmt_s(b.get('seconds'))} "
                f"| {fmt_s(r['seconds'])} | {fmt_r(ratio(r['seconds'], b.get('seconds')))} "
                f"| {fmt_mib(b.get('peak_kib'))} | {r['peak_kib'] / 1024:.1f} "
                f"| {fmt_r(ratio(r['peak_kib'], b.get('peak_kib')))} | {fmt_r(floor_ratio(b))} "
                f"| {fmt_r(floor_ratio(r))} | {fmt_rate(b.get('step2b_rate'))} | {fmt_rate(r.get('step2b_rate'))} |")
        add("")
        errs = [(r["label"], r["before"]["error"]) for r in rows if "error" in r.get("before", {})]
        for label, e in errs:
            add(f"- before on {label}: {e}")
        if errs:
            add("")

    add("## Cost against the floor, memory")
    add("")
    add("| input | features | final vertices | delfs s | floor s | delfs / floor | µs per vertex "
        "| peak MiB | floor peak MiB | memory / floor | bytes per vertex | floor bytes per vertex |")
    add("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for r in rows:
        add(f"| {label_of(r)} | {fmt_n(r['features'])} | {fmt_n(r['vertices'])} | {fmt_s(r['seconds'])} "
            f"| {fmt_s(r['floor_seconds'])} | {r['seconds'] / r['floor_seconds']:.2f} "
            f"| {1e6 * r['seconds'] / r['vertices']:.2f} | {r['peak_kib'] / 1024:.1f} "
            f"| {r['floor_peak_kib'] / 1024:.1f} | {r['peak_kib'] / r['floor_peak_kib']:.2f} "
            f"| {1024 * r['peak_kib'] / r['vertices']:.0f} | {1024 * r['floor_peak_kib'] / r['vertices']:.0f} |")
    add("")
    add("Peak memory includes the process's fixed start-up share (a few MiB), which dominates "
        "the small inputs' ratios. A stopped run's floor is that of its partial vertex set.")
    add("")

    add("## Step 2b throughput")
    add("")
    rates = [r["step2b_rate"] for r in three if r.get("step2b_rate") is not None]
    mid = median(rates) if rates else None
    add("Vertices Step 2b inserted over the seconds it took (in-process; a stopped run's partial "
        "Step 2b included), and each input's rate over the median of the 3D inputs"
        + (f" ({mid:,.0f} vertices per second)." if mid else "."))
    add("")
    add("The last two columns say where a low rate comes from: the share of the final "
        "vertices that Step 2b inserts, and Step 2b's seconds per final vertex (its work also "
        "includes testing every face triangle it finds, inserted or not).")
    add("")
    add("| input | Step 2b vertices | Step 2b s | vertices per s | rate / median "
        "| Step 2b's share of the vertices | Step 2b µs per final vertex |"
        + (" before: vertices per s |" if have_before else ""))
    add("| --- | ---: | ---: | ---: | ---: | ---: | ---: |" + (" ---: |" if have_before else ""))
    for r in three:
        rate = r.get("step2b_rate")
        share = ratio(r.get("step2b_inserted"), r["vertices"])
        per_vertex = ratio(r.get("step2b_seconds"), r["vertices"])
        cells = (f"| {label_of(r)} | {fmt_n(r.get('step2b_inserted'))} | {fmt_s(r.get('step2b_seconds'))} "
                 f"| {fmt_rate(rate)} | {fmt_r(ratio(rate, mid))} "
                 f"| {'-' if share is None else f'{100 * share:.0f}%'} "
                 f"| {'-' if per_vertex is None else f'{1e6 * per_vertex:.1f}'} |")
        if "step2b_inserted" not in r:
            cells = f"| {label_of(r)} | Step 2b not reached | - | - | - | - | - |"
        if have_before:
            cells += f" {fmt_rate((side(r, 'before') or {}).get('step2b_rate'))} |"
        add(cells)
    add("")

    add("## Output size")
    add("")
    add("Per 3D input: the final vertices inside segments and inside faces (their labels), the "
        "subsegments per input segment, the final vertices per input feature (points + "
        "segments + faces), and the output-size measure (1 = every subsegment at Theorem 5's "
        "upper bound; issue 11's goal 2) with the median |s| over its upper bound and whether "
        "the check found every bound of Theorems 4 and 5 holding.")
    add("")
    add("| input | features | final vertices | on segments | on faces | subsegments per input segment "
        "| vertices per feature | measure | median |s| / upper bound | bounds hold |"
        + (" before: measure |" if have_before else ""))
    add("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |" + (" ---: |" if have_before else ""))
    notes = []
    for r in three:
        m = r.get("measure") or {}
        if not m.get("measured"):
            notes.append(f"- {r['label']}: not measured: {m.get('reason', 'no measure')}.")
        hold = ("yes" if m.get("bounds_hold") else "no") if m.get("measured") else "-"
        med_ratio = fmt_r(m.get("median_ratio_to_upper_bound"), 3) if m.get("measured") else "-"
        cells = (f"| {label_of(r)} | {fmt_n(r['features'])} | {fmt_n(r['vertices'])} "
                 f"| {fmt_n(r.get('on_segments'))} | {fmt_n(r.get('on_faces'))} "
                 f"| {fmt_r(ratio(r.get('subsegments'), r['segments']), 1)} "
                 f"| {fmt_r(ratio(r['vertices'], r['features']), 1)} | {measure_cell(m)} | {med_ratio} | {hold} |")
        if have_before:
            cells += f" {measure_cell((side(r, 'before') or {}).get('measure'))} |"
        add(cells)
    add("")
    lines += notes
    if notes:
        add("")

    if cad:
        add("## CAD parts")
        add("")
        add("The triangulated mechanical parts of `../shared/data/3d` (OFF; sources in "
            f"`../shared/data/SOURCES.md`), each with `--time-limit {args.cad_time_limit:g}` and "
            f"`--max-vertices {args.cad_max_vertices}`, one run. `fandisk.off` with `--merge-coplanar`.")
        add("")
        add("| input | triangles | s | final vertices | on segments / on faces | Step 2b vertices per s "
            "| delfs / floor | status |" + (" before: s | before: vertices | before: status |" if have_before else ""))
        add("| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |" + (" ---: | ---: | --- |" if have_before else ""))
        for r in cad:
            status = r["status"] + (f" in Step {r['stopped_in_step']}" if r.get("stopped_in_step") else "")
            cells = (f"| {r['label']} | {fmt_n(r.get('triangles'))} | {fmt_s(r['seconds'])} | {fmt_n(r['vertices'])} "
                     f"| {fmt_n(r.get('on_segments'))} / {fmt_n(r.get('on_faces'))} | {fmt_rate(r.get('step2b_rate'))} "
                     f"| {fmt_r(floor_ratio(r))} | {status} |")
            if have_before:
                b = r.get("before", {})
                cells += (f" {fmt_s(b.get('seconds'))} | {fmt_n(b.get('vertices'))} "
                          f"| {b.get('status', '-')} |")
            add(cells)
        add("")

    add("## Against the brute-force oracle")
    add("")
    add("| input | features | queries | brute-force oracle s | oracle / delfs | oracle with BVH s |")
    add("| --- | ---: | ---: | ---: | ---: | ---: |")
    for r in full:
        o = r["oracle"]
        bvh = r.get("oracle_bvh")
        add(f"| {label_of(r)} | {fmt_n(r['features'])} | {fmt_n(o['queries'])} "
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
    for r in (r for r in two if not r["scaling_only"]):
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
        add(f"| {label_of(r)} | {fmt_n(r['vertices'])} | {fmt_s(r['seconds'])} | {cells[0]} | {cells[1]} |")
    add("")
    add("TetGen solves a different problem (a tetrahedral mesh, conforming and, with -q, of "
        "bounded radius-edge ratio) and gives no lfs estimate; it is here as the cost of the "
        "mesher delfs's output feeds.")
    add("")

    add("## Scaling")
    add("")
    add("![time and memory against final vertices](bench/scaling.svg)")
    add("")
    add("Finished runs only. Exponents fitted to the inputs with at least 10,000 final vertices:")
    add("")
    add("| family | inputs | final vertices | exponent of time against final vertices |")
    add("| --- | ---: | --- | ---: |")
    for fam in ("segments2d", "wheels3d", "triangles3d"):
        fam_rows = [r for r in rows if r["family"] == fam and complete(r) and r["vertices"] >= 10000]
        e = fit_exponent(fam_rows)
        span = (f"{fmt_n(min(r['vertices'] for r in fam_rows))} to {fmt_n(max(r['vertices'] for r in fam_rows))}"
                if fam_rows else "-")
        add(f"| {fam} | {len(fam_rows)} | {span} | {'-' if e is None else f'{e:.2f}'} |")
    add("")
    add("3D seconds per step (medians):")
    add("")
    add("| input | 0 | 1a | 1b | 2a | 2b |")
    add("| --- | ---: | ---: | ---: | ---: | ---: |")
    for r in three:
        s = r["steps"]
        add(f"| {label_of(r)} | " + " | ".join(fmt_s(s.get(k)) for k in ("0", "1a", "1b", "2a", "2b")) + " |")
    add("")

    add("## Where time goes")
    add("")
    add(profile_text)
    add("")
    add("## Where memory goes")
    add("")
    add(heap_text)
    add("")
    add("## Measured by hand")
    add("")
    add("- [Step 2b safety test: before and after](bench/step2b-safety-test.md) (2026-12-15): "
        "what made `anchor.off` stall in Step 2b, what changed, and the CPU seconds before and after.")
    add("- [How much of the output the proofs use](docs/ALGORITHMS.md#9-how-much-of-the-output-the-proofs-use) "
        "(2026-12-15): face vertices by their distance from the subsegments (`bench/face_vertices.py`).")
    add("")
    return "\n".join(lines) + "\n"


def fmt_mib(kib):
    return "-" if not kib else f"{kib / 1024:.1f}"


def fmt_rate(x):
    return "-" if x is None else f"{x:,.0f}"


# What the figures mean and why the goals that are missed are missed. Kept by hand with
# the code (it describes the algorithms, not one run). Sentences whose figures come from
# an earlier run, not from the run that writes the report, are marked as such.
READING = """**Reading the goals.** Figures in the tables are this run's. Sentences marked
*(by hand)* quote measurements made outside `make bench` on 2026-12-15 or on the date
they give (the command is named with them); no other sentence here quotes a figure, so
that this text stays true when the tables change.

- *delfs / floor, 3D.* The ratio follows where the vertices are. A triangle soup's
  vertices are nearly all on segments, inserted by Steps 1b and 2a with one Delaunay
  insertion and a few witness tests each: there the ratio is lowest, near the goal's 3
  (on which side of it depends on the machine: the floor's sorted insertion gains more
  from a fast memory system than delfs's scattered one does). The wheels', the small
  real files' and the CAD parts' are mostly inside faces, inserted by Step 2b, and each of
  those costs, besides the floor's one insertion, an insertion into its face's
  constrained triangulation, the triangle test on every new face triangle (the Delaunay
  neighbours of its three corners within 2 R_t, after the off-face bounds have ruled out
  the corners they can), the conflict zone of each circumcentre for the safety rule
  before it is inserted, and the triangles the safety rule rejects (popped, tested and
  dropped). *(By hand, with counters added for the purpose, `fandisk.off
  --merge-coplanar`, 814,831 final vertices: more than 1.57 million safety tests, nine in
  ten of them on a triangle tested for the first time; of the re-tests of a triangle
  dropped before, 99.99% were answered by its witness.)* A dropped triangle keeps the
  vertex that made it unsafe, and a re-test first checks that this vertex is still in
  the circumcentre's conflict zone (from its own tetrahedra) with its subsegment still
  too close: the same answer without a walk or a conflict-zone search, so a dropped
  triangle is tested in full again only when what decided its safety has changed (README,
  "Performance"). What remains is the first test of each new triangle. The second
  profile below (the input with the most face vertices) shows that split: the safety
  rule's conflict zones lead. It is a constant amount of work per vertex (the 3D
  exponents are near 1), several times one insertion. What is left to try, each of which
  changes the order of insertions and so needs the bounds re-checked on every family and
  real file: insert Step 2a's points (all known in advance, a third of the soup's
  profile) in bulk, spatially sorted; batch each face's circumcentres, so that one
  conflict-zone search serves several.
- *delfs / floor, 2D.* The floor inserts all points at once, sorted along a
  space-filling curve. Algorithm 3 inserts nine in ten of them one at a time, longest
  subsegment first, each with a point location from a hint and a re-test of the
  subsegments at the new vertex's Delaunay neighbours (one exact predicate each), and
  tests each subsegment in full when it leaves the queue. None of this is a rescan, but
  it is several times one sorted insertion. The third profile below (the 2D goals'
  input) gives the split between the insertions, the full test of each subsegment
  leaving the queue, the re-tests at each new vertex's neighbours, validation and the
  result; the floor pays for none but the insertions, and
  for those sorted and in one batch. The tests are the paper's rule (a witness of `fs_1`
  or `lfs` near the subsegment, one exact predicate per Delaunay neighbour looked at);
  we know no cheaper test of the same rule.
- *Exponent, 2D.* Time per vertex grows with the size (the µs-per-vertex column): the
  longest-first order makes consecutive insertions land far apart in memory once the mesh
  outgrows the caches, where the floor's spatial sort keeps them close. *(By hand,
  2026-12-20: `valgrind --tool=cachegrind --cache-sim=yes --I1=32768,8,64 --D1=32768,8,64
  --LL=8388608,16,64` on `delfs-bench estimate` and `delfs-bench floor`, whole processes,
  `segments2d-10000` and `segments2d-100000`, 94,553 and 941,012 final vertices; simulated
  caches, so the counts do not depend on the machine's load. delfs: 8,803 and 9,574
  instructions per vertex, 20.5 and 52.6 last-level data misses per vertex; the floor:
  3,285 and 3,317 instructions, 5.1 and 6.9 misses.)* The work per vertex hardly grows;
  the misses per vertex grow 2.6 times over a tenfold size where the floor's grow 1.35
  times, and on a machine with a slower memory system the exponent is higher. Processing
  a class of equal lengths in spatial order would keep the work local, but the proofs use
  strict longest-first order, so we have not changed it.
- *Memory.* The heap profiles ("Where memory goes") split each peak by what holds it;
  heaptrack counts what was allocated, the tables the pages touched, so the two differ by
  the unused ends of growing vectors. Both `estimate_2d` and `estimate_3d` free the mesh
  while they build the result (README, "Performance"). In 2D the triangulation and the
  whole result still meet for a moment, since the points and triangles can only be read
  from it, but without the subsegment chains and the vertex handles. In 3D only the
  vertex list is made beside the whole mesh; a vertex's record is 24 bytes and a face
  triangle's flags 4. What is left beside the floor's tetrahedralization is mostly the face
  meshes: Algorithm 4 refines each face in a constrained triangulation of its own (Step
  2b's triangles, their flags, the safety rule's walks), which the floor does not have.
  They are large where most vertices are inside faces (the wheels, the CAD parts) and
  small on the triangle soups; where the goal is missed, they are the reason.
- *Output-size measure.* docs/ALGORITHMS.md §9: Step 2a splits every subsegment into
  fourths after Step 1b has brought each within sqrt(2) fs_1, so every subsegment that
  Step 2b does not split again sits at a quarter of its fs_1 bound or less (the median
  |s| / upper bound column), and the measure is 4 or more wherever fs_1 sets the bound.
  The proof of Lemma 11 uses the fourths, and the paper leaves an adaptive Step 2a as
  future work: the goal of 2 is out of reach of the proven algorithm as it stands.
  Face vertices *(by hand, `bench/face_vertices.py` on five outputs, §9)*: the median one
  lies 1.5 to 2 subsegment lengths from the nearest subsegment end, where Lemma 11's
  triangles are; 28 to 51% lie farther than 2 lengths, placed by neither lemma's argument,
  which bounds what a rule restricted to the lemmas' needs could save.
- *Step 2b rate.* Inserted vertices per second of Step 2b. On the inputs with face work
  it is flat; on the triangle soups it is low because Step 2b inserts few vertices there
  and spends its time testing the face triangles Steps 1b and 2a left, rejecting nearly
  all of them: per final vertex (last column) the soups' Step 2b is the cheapest of all.
  That is not churn, but the goal as written does not tell the two apart. The lowest
  rate over the median sits near the goal's 1/3 and moves with the machine's noise and
  with the median, which the face-heavy inputs set: the faster their Step 2b (the
  safety rule's witness made the wheels' faster), the lower the soups' ratio, with no
  change in the soups. The lowest input is a soup in every run we made; no input with
  face work comes near a third of the median.
- *Brute-force oracle.* In 2D the oracle measures every feature at every input point:
  quadratic, so the ratio grows with the input. In 3D the oracle is asked for lfs on the
  input segments only (one query per input segment), while delfs refines the whole PLC
  (segments and faces, to the theorems' bounds, with many vertices per input feature: see
  "Output size"), so in 3D the quadratic oracle can be cheaper than the whole 3D
  refinement (the table says at which sizes).
- *Peers.* CGAL's `make_conforming_Delaunay_2` inserts fewer vertices than Algorithms 1
  and 3 because it only needs every segment to become a union of Delaunay edges, while
  both of delfs's rules empty diametral disks (Gabriel edges) and Algorithm 3 resolves the
  local feature size. TetGen's `-p` inserts no vertex at all (a constrained Delaunay
  tetrahedralization of the input) and `-pq` only what its quality bound needs; neither
  resolves lfs, which is why they are far faster."""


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
    ("  queue work (hash tables, heaps)", r"_Hashtable|__adjust_heap|__push_heap"),
    ("  exact arithmetic fallbacks (Mpzf, GMP)", r"Mpzf|__gmp|Gmpq"),
]

# 2D (Algorithm 3): the triangulation of the input points, the refinement loop and what
# each of its insertions costs, the result.
PROFILE_GROUPS_2D = [
    ("Validation (exact, before refinement)", r"delfs::validate\b|Box_intersection_d"),
    ("Step 0: Delaunay triangulation of the input points (Mesh2d constructor)", r"Mesh2d::Mesh2d"),
    ("Refinement (Refinement2d::run_next_step)", r"Refinement2d::run_next_step"),
    ("  insertion of a midpoint (Mesh2d::split: location and insertion)", r"Mesh2d::split"),
    ("  point location from the end's triangle (Triangulation_2::locate)", r"Triangulation_2::locate\b|Triangulation_2::march_locate|Triangulation_2::exact_locate"),
    ("  subsegment test on leaving the queue (Algorithm3Rule::is_unacceptable)", r"Algorithm3Rule::is_unacceptable"),
    ("  re-tests at the new vertex's neighbours (Algorithm3Rule::requeue)", r"Algorithm3Rule::requeue"),
    ("  queue work (heaps; where inlined, counted in the refinement's own samples)", r"__adjust_heap|__push_heap|__pop_heap"),
    ("Result (Mesh2d::export_result)", r"Mesh2d::export_result"),
    ("exact arithmetic fallbacks (Mpzf, GMP)", r"Mpzf|__gmp|Gmpq"),
]


def profile(case_path, opts, data_name="perf.data", record=True, groups=PROFILE_GROUPS):
    if not shutil.which("perf"):
        return "perf is not installed (Debian's linux-perf): no profile in this run."
    data = os.path.join(WORK, data_name)
    cmd = ["perf", "record", "-F", "49", "--call-graph", "dwarf,16384", "-o", data, "--",
           BENCH, "estimate", case_path, *opts]
    try:
        if record or not os.path.exists(data):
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
    for name, pattern in groups:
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


# Where the peak heap goes, by what holds it: heaptrack's peak consumers (each allocation
# site with the call stacks that reached it), each stack put in the first group whose
# pattern one of its frames matches.
HEAP_GROUPS_3D = [
    ("3D Delaunay tetrahedralization (CGAL; the floor holds one too)", r"Triangulation_data_structure_3|Triangulation_3|Delaunay_triangulation_3"),
    ("face meshes (one constrained Delaunay triangulation per face, CGAL)", r"Triangulation_data_structure_2|Constrained_triangulation_2|FaceMesh::"),
    ("the result (vertices, face triangles, subsegments)", r"export_|release_into|face_triangles|subsegments\(\)"),
    ("vertex records (Mesh3d::Record, 24 bytes a vertex)", r"Mesh3d::Record"),
    ("face handles (a vertex's handle in each face mesh it is in)", r"Mesh3d::insert_in_face|Mesh3d::insert_on_segment|Mesh3d::Mesh3d"),
    ("input (reading, validation, the PLC)", r"read_plc|read_tetgen|parse_|read_off|read_stl|validate|load_|build_topology"),
]
HEAP_GROUPS_2D = [
    ("2D Delaunay triangulation (CGAL; the floor holds one too)", r"Triangulation_data_structure_2|Triangulation_2|Delaunay_triangulation_2"),
    ("the result (vertices, triangles, subsegments)", r"export_|release_into"),
    ("vertex records and subsegment chains (grown at each split)", r"SegmentChains|Mesh2d::"),
    ("input (reading, validation, the PLC)", r"read_plc|read_triangle|parse_triangle|validate|load_"),
]


def heap_size(text):
    """heaptrack's sizes ("86.05M", "711.81K", "49B") in bytes (its K is 1000)."""
    m = re.match(r"([\d.]+)([KMGT]?)B?$", text)
    return float(m.group(1)) * {"": 1, "K": 1e3, "M": 1e6, "G": 1e9, "T": 1e12}[m.group(2)]


def heap_frame_name(line):
    """A stack frame's function name, without template or function arguments."""
    frame = strip_templates(line.strip()).replace("(anonymous namespace)", "anon")
    return frame.split("(", 1)[0]


def heap_group(groups, head, frames):
    """The first group matched by the allocating function or, failing that, by the
    innermost caller that matches one."""
    for text in [head] + frames:
        for name, pattern in groups:
            if re.search(pattern, text):
                return name
    return None


def heap_profile(case_path, opts, data_name, record, groups):
    if not shutil.which("heaptrack") or not shutil.which("heaptrack_print"):
        return "heaptrack is not installed (Debian's heaptrack): no heap profile in this run."
    data = os.path.join(WORK, data_name)
    try:
        if record or not os.path.exists(data + ".zst"):
            subprocess.run(["heaptrack", "-o", data, BENCH, "estimate", case_path, *opts], check=True,
                           capture_output=True, text=True)
        text = subprocess.run(["heaptrack_print", "-f", data + ".zst", "--print-peaks", "1",
                               "--print-allocators", "0", "--print-temporary", "0", "--print-leaks", "0",
                               "--peak-limit", "200"], check=True, capture_output=True, text=True).stdout
    except (subprocess.CalledProcessError, OSError) as e:
        return f"heaptrack failed here ({e}); no heap profile in this run."
    peak = re.search(r"peak heap memory consumption: (\S+)", text)
    if not peak:
        return "heaptrack printed no peak; no heap profile in this run."
    total = heap_size(peak.group(1))
    shares = {name: 0.0 for name, _ in groups}
    other = 0.0
    # A top-level block: "SIZE peak memory consumed over N calls from", the allocating
    # function, then stacks "SIZE consumed over N calls from:" with their frames, and
    # "and SIZE from N other places" for the rest.
    blocks = re.split(r"\n(?=\S+ peak memory consumed over)", text)
    for block in blocks:
        if " peak memory consumed over " not in block:
            continue
        stacks = re.split(r"\n(?=\S+ consumed over \d+ calls from:)", block)
        # The allocating function and its callers are matched by their names, innermost
        # first; a vector's own functions with their arguments (its element type is only
        # there).
        head = strip_templates(stacks[0].split("\n", 1)[1]).split("\n")[0]
        if not re.match(r"(void )?std::vector", head):
            head = heap_frame_name(head)
        for stack in stacks[1:]:
            size = heap_size(stack.split(" ", 1)[0])
            frames = [heap_frame_name(l) for l in stack.split("\n")[1:]
                      if l.startswith("    ") and not l.strip().startswith("in ")]
            name = heap_group(groups, head, frames)
            if name is None:
                other += size
            else:
                shares[name] += size
        rest = re.search(r"and (\S+) from \d+ other places", block)
        if rest:
            name = heap_group(groups, head, [])
            if name is None:
                other += heap_size(rest.group(1))
            else:
                shares[name] += heap_size(rest.group(1))
    counted = sum(shares.values()) + other
    out = [f"`heaptrack delfs-bench estimate {os.path.relpath(case_path, ROOT)} {' '.join(opts)}`".replace(" `", "`"),
           f"then `heaptrack_print --print-peaks`: peak heap {total / 1e6:,.1f} MB; the share of "
           "it held by each part at the peak (heaptrack's peak consumers, each call stack counted "
           "in the first part it reaches).",
           "", "| part | share of the peak heap |", "| --- | ---: |"]
    for name, _ in groups:
        out.append(f"| {name} | {100 * shares[name] / total:.1f}% |")
    out.append(f"| other (scratch, caches, queues) | {100 * max(other + total - counted, 0) / total:.1f}% |")
    return "\n".join(out)


def strip_templates(symbol):
    while re.search(r"<[^<>]*>", symbol):
        symbol = re.sub(r"<[^<>]*>", "", symbol)
    return symbol


def main():
    global WORK, BENCH, TETGEN, CGAL_VERSION, TETGEN_VERSION, TETGEN_TIMEOUT, REPORT_ONLY, MEM_LIMIT, AFTER_NAME
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    p.add_argument("--reps", type=int, default=3)
    p.add_argument("--oracle-budget", type=float, default=30.0)
    p.add_argument("--quick", action="store_true", help="small inputs only (a smoke run)")
    p.add_argument("--tetgen-timeout", type=int, default=120)
    p.add_argument("--before", metavar="REV",
                   help="also build REV's delfs-bench (git worktree build/bench-before) and measure "
                        "every delfs figure with both, interleaved per input")
    p.add_argument("--measure-budget", type=float, default=120.0,
                   help="seconds the output-size measure's oracle check may take per input")
    p.add_argument("--cad-time-limit", type=float, default=None,
                   help="--time-limit of the CAD parts' runs (default 400 s: anchor.off, the longest that finishes, takes about 260; 20 s with --quick)")
    p.add_argument("--cad-max-vertices", type=int, default=5_000_000,
                   help="--max-vertices of the CAD parts' runs (memory: about 1 to 2 KiB per vertex)")
    p.add_argument("--mem-limit-gib", type=float, default=16.0,
                   help="address-space limit of every measured process (0: none)")
    p.add_argument("--report-only", action="store_true",
                   help="rewrite the report from the last run's results.json and perf.data")
    p.add_argument("--resume", action="store_true",
                   help="keep the inputs already measured by an interrupted run of the same "
                        "options (results.partial.json) and measure only the rest")
    p.add_argument("--redo", metavar="LABEL", action="append", default=[],
                   help="measure these inputs again (repeatable; same options as the last run) "
                        "and rewrite the report from the last run's results.json with their new rows")
    p.add_argument("--profile-again", action="store_true",
                   help="with --report-only or --redo: record the profiles again (else the last run's perf data)")
    p.add_argument("--no-profile", action="store_true")
    p.add_argument("--out", default=os.path.join(ROOT, "BENCHMARKS.md"))
    p.add_argument("--svg", default=os.path.join(ROOT, "bench", "scaling.svg"))
    args = p.parse_args()
    if args.cad_time_limit is None:
        args.cad_time_limit = 20.0 if args.quick else 400.0
    args.command = ("make bench" if not args.quick else "bench/run.py --quick") + \
        (f" --before {args.before}" if args.before else "")
    wall_start = time.perf_counter()
    BENCH = os.path.join(args.build, "delfs-bench")
    MEM_LIMIT = int(args.mem_limit_gib * 2 ** 30)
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
    head = subprocess.run(["git", "-C", ROOT, "log", "-1", "--format=%h"], capture_output=True, text=True).stdout.strip()
    dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True).stdout.strip()
    AFTER_NAME = f"`{head}`" + (" with uncommitted changes" if dirty else "")
    REPORT_ONLY = args.report_only or bool(args.redo)
    started = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    results_path = os.path.join(WORK, "results.json")
    rows = []
    before_name, before_subject = None, ""
    args.redone = []
    if REPORT_ONLY:
        with open(results_path) as f:
            saved = json.load(f)
        rows, started, before_name = saved["rows"], saved["started"], saved.get("before")
        before_subject = saved.get("before_subject", "")
        args.command = saved.get("command", args.command)
        AFTER_NAME = saved.get("after", AFTER_NAME)
        redone = saved.get("redone", [])
        if args.redo:
            # Inputs whose runs were disturbed (another job on the machine): measured again
            # with the same binaries and options, their new rows replacing the old ones.
            by_label = {c["label"]: c for c in cases(args.quick)}
            unknown = [label for label in args.redo if label not in by_label]
            if unknown:
                sys.exit(f"bench: --redo: no input labelled {', '.join(unknown)}")
            if saved.get("after_binary") != digest(BENCH):
                sys.exit(f"bench: --redo: {os.path.relpath(BENCH, ROOT)} is not the binary that "
                         "measured the last run (rebuilt since?); run make bench again instead")
            binaries = [Binary("after", BENCH)]
            if before_name:
                path, _, _ = build_before(before_name, os.path.join(ROOT, "build"))
                binaries.insert(0, Binary("before", path))
            for label in args.redo:
                row = run_case(by_label[label], binaries, args)
                rows = [row if r["label"] == label else r for r in rows]
                redone.append({"label": label,
                               "at": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")})
            with open(results_path, "w") as f:
                json.dump(dict(saved, rows=rows, redone=redone), f, indent=1)
        args.redone = redone
    else:
        binaries = [Binary("after", BENCH)]
        if args.before:
            path, before_name, before_subject = build_before(args.before, os.path.join(ROOT, "build"))
            binaries.insert(0, Binary("before", path))  # before runs first in each pair
        # Each input's row is saved as soon as it is measured, so that a run stopped part
        # of the way (a crash, a killed session) can go on with --resume.
        partial_path = os.path.join(WORK, "results.partial.json")
        done = {}
        if args.resume and os.path.exists(partial_path):
            with open(partial_path) as f:
                saved = json.load(f)
            if saved.get("command") == args.command and saved.get("after_binary") == digest(BENCH):
                done = {r["label"]: r for r in saved["rows"]}
                started = saved["started"]
                log(f"[bench] resuming: {len(done)} inputs already measured")
            else:
                log("[bench] not resuming: the partial results are of other options or another binary")
        for case in cases(args.quick):
            if case["label"] in done:
                rows.append(done[case["label"]])
                continue
            row = run_case(case, binaries, args)
            rows.append(row)
            with open(partial_path, "w") as f:
                json.dump({"started": started, "rows": rows, "command": args.command,
                           "after": AFTER_NAME, "after_binary": digest(BENCH)}, f, indent=1)
            msg = f"[bench]   {row['vertices']} vertices ({row['status']}), {row['seconds']:.3f} s, " \
                  f"floor {row['floor_seconds']:.3f} s"
            if "before" in row:
                b = row["before"]
                msg += f"; before: {b.get('vertices', '-')} vertices, {b.get('seconds', b.get('error'))} s"
            log(msg)
        with open(results_path, "w") as f:
            json.dump({"started": started, "rows": rows, "before": before_name,
                       "before_subject": before_subject, "after": AFTER_NAME, "command": args.command,
                       "after_binary": digest(BENCH)},
                      f, indent=1)
    # The profile is of the largest generated or small real 3D input (not a CAD part,
    # whose runs take minutes; perf's call graphs of those would be gigabytes).
    # Two profiles: the largest such input, and the one with the most vertices inside
    # faces (Step 2b's face work, which the triangle soups hardly have).
    three_cases = [c for c in cases(args.quick) if c["dim"] == 3 and not c.get("cad")]
    row_of = {r["label"]: r for r in rows}
    largest = max(three_cases, key=lambda c: row_of[c["label"]]["vertices"])
    most_faces = max(three_cases, key=lambda c: row_of[c["label"]].get("on_faces") or 0)
    record = not REPORT_ONLY or args.profile_again
    if args.no_profile:
        profile_text = "No profile in this run (--no-profile)."
    else:
        parts = [f"**{largest['label']}** (the largest generated or small real 3D input):", "",
                 profile(input_path(largest["spec"]), largest["opts"], "perf.data", record)]
        if most_faces["label"] != largest["label"]:
            parts += ["", f"**{most_faces['label']}** (the most vertices inside faces):", "",
                      profile(input_path(most_faces["spec"]), most_faces["opts"], "perf-faces.data", record)]
        # The 2D goals' input: where Algorithm 3's time goes against the floor's.
        two_cases = [c for c in cases(args.quick) if c["dim"] == 2 and not c.get("scaling_only")
                     and c["family"] == "segments2d"]
        if two_cases:
            largest2 = max(two_cases, key=lambda c: row_of[c["label"]]["vertices"])
            parts += ["", f"**{largest2['label']}** (the 2D goals' input):", "",
                      profile(input_path(largest2["spec"]), largest2["opts"], "perf-2d.data", record,
                              PROFILE_GROUPS_2D)]
        profile_text = "\n".join(parts)
    if args.no_profile:
        heap_text = "No heap profile in this run (--no-profile)."
    else:
        heap_parts = [f"**{most_faces['label']}** (the most vertices inside faces):", "",
                      heap_profile(input_path(most_faces["spec"]), most_faces["opts"], "heap-faces",
                                   record, HEAP_GROUPS_3D)]
        if two_cases:
            heap_parts += ["", f"**{largest2['label']}** (the 2D goals' input):", "",
                           heap_profile(input_path(largest2["spec"]), largest2["opts"], "heap-2d",
                                        record, HEAP_GROUPS_2D)]
        heap_text = "\n".join(heap_parts)
    with open(args.svg, "w") as f:
        f.write(scaling_svg([r for r in rows if complete(r)]))
    with open(args.out, "w") as f:
        f.write(report(rows, args, profile_text, heap_text, started, before_name, before_subject))
    log(f"[bench] wrote {os.path.relpath(args.out, ROOT)} and {os.path.relpath(args.svg, ROOT)} "
        f"in {time.perf_counter() - wall_start:.0f} s")


if __name__ == "__main__":
    main()

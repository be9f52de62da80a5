# SPDX-License-Identifier: GPL-3.0-or-later
"""The command line of bench/run.py, the Config it makes, and the run's flow: measure
every input (or go on with --resume, or measure some again with --redo, or none with
--report-only), then the profiles, bench/scaling.svg and BENCHMARKS.md."""

import argparse
import datetime
import json
import os
import shutil
import sys
import time

from . import config as cfg
from .binaries import Binary, build_before, delfs_command, digest
from .figures import complete
from .inputs import cases, input_path
from .measure import run_case
from .process import log
from .profiles import HEAP_GROUPS_2D, HEAP_GROUPS_3D, PROFILE_GROUPS_2D, heap_profile, profile
from .report import report
from .svg import scaling_svg
from .template import Pieces


def parser(description):
    root = cfg.ROOT
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--build", default=os.path.join(root, "build", "release"))
    p.add_argument("--reps", type=int, default=3)
    p.add_argument("--oracle-budget", type=float, default=30.0)
    p.add_argument("--quick", action="store_true", help="small inputs only (a smoke run)")
    p.add_argument("--tetgen-timeout", type=int, default=120)
    p.add_argument("--before", metavar="REV",
                   help="also build REV's delfs-bench and delfs (git worktree build/bench-before) and "
                        "measure every delfs figure with both, interleaved per input")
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
    p.add_argument("--out", default=os.path.join(root, "BENCHMARKS.md"))
    p.add_argument("--svg", default=os.path.join(root, "bench", "scaling.svg"))
    return p


def make_config(args):
    """The Config of a run from its command line (and the machine: tool versions, this
    tree's name)."""
    cad_time_limit = args.cad_time_limit
    if cad_time_limit is None:
        cad_time_limit = 20.0 if args.quick else 400.0
    command = ("make bench" if not args.quick else "bench/run.py --quick") + \
        (f" --before {args.before}" if args.before else "")
    return cfg.Config(
        build=args.build, work=os.path.join(args.build, "bench-work"),
        bench=os.path.join(args.build, "delfs-bench"), delfs=os.path.join(args.build, "delfs"),
        tetgen=shutil.which("tetgen") or "tetgen", tetgen_timeout=args.tetgen_timeout,
        mem_limit=int(args.mem_limit_gib * 2 ** 30), reps=args.reps, oracle_budget=args.oracle_budget,
        measure_budget=args.measure_budget, cad_time_limit=cad_time_limit,
        cad_max_vertices=args.cad_max_vertices, quick=args.quick, command=command,
        after_name=cfg.after_name(), cgal_version=cfg.cgal_version(), tetgen_version=cfg.tetgen_version())


def now():
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")


def after_binaries(config):
    """After's delfs-bench, and its delfs by name ({} without one: a build without the
    command-line tool)."""
    clis = {"after": delfs_command("after", config.delfs)} if os.path.exists(config.delfs) else {}
    return [Binary("after", config.bench)], clis


def add_before(binaries, clis, rev, config):
    """Builds REV and puts its binaries first (before runs first in each pair); returns
    REV's short hash and subject."""
    bench, delfs, name, subject = build_before(rev, os.path.join(config.root, "build"), config.root)
    binaries.insert(0, Binary("before", bench))
    if delfs and clis:
        clis["before"] = delfs_command("before", delfs)
    return name, subject


def same_binaries(saved, config):
    """Whether saved results were measured by this build's binaries (delfs-bench, and
    delfs where the results name it)."""
    if saved.get("after_binary") != digest(config.bench):
        return False
    return "after_delfs" not in saved or not os.path.exists(config.delfs) or \
        saved["after_delfs"] == digest(config.delfs)


def binary_digests(config):
    out = {"after_binary": digest(config.bench)}
    if os.path.exists(config.delfs):
        out["after_delfs"] = digest(config.delfs)
    return out


def redo(config, args, saved, results_path):
    """--redo: the inputs named measured again with the last run's binaries, their new rows
    replacing the old ones in results.json; returns the rows."""
    rows, before_name = saved["rows"], saved.get("before")
    redone = saved.get("redone", [])
    # Inputs whose runs were disturbed (another job on the machine): measured again with
    # the same binaries and options.
    by_label = {c["label"]: c for c in cases(config.quick, config.data)}
    unknown = [label for label in args.redo if label not in by_label]
    if unknown:
        sys.exit(f"bench: --redo: no input labelled {', '.join(unknown)}")
    if not same_binaries(saved, config):
        sys.exit(f"bench: --redo: {config.relpath(config.build)} does not hold the binaries that "
                 "measured the last run (rebuilt since?); run make bench again instead")
    binaries, clis = after_binaries(config)
    if before_name:
        add_before(binaries, clis, before_name, config)
    for label in args.redo:
        row = run_case(by_label[label], binaries, clis, config)
        rows = [row if r["label"] == label else r for r in rows]
        redone.append({"label": label, "at": now()})
    with open(results_path, "w") as f:
        json.dump(dict(saved, rows=rows, redone=redone), f, indent=1)
    config.redone = redone
    return rows


def measure_all(config, args, results_path, started):
    """Measures every input (going on from results.partial.json with --resume); writes
    results.json; returns (rows, started, before's name, before's subject)."""
    binaries, clis = after_binaries(config)
    before_name, before_subject = None, ""
    if args.before:
        before_name, before_subject = add_before(binaries, clis, args.before, config)
    # Each input's row is saved as soon as it is measured, so that a run stopped part of
    # the way (a crash, a killed session) can go on with --resume.
    partial_path = os.path.join(config.work, "results.partial.json")
    done = {}
    if args.resume and os.path.exists(partial_path):
        with open(partial_path) as f:
            saved = json.load(f)
        if saved.get("command") == config.command and same_binaries(saved, config):
            done = {r["label"]: r for r in saved["rows"]}
            started = saved["started"]
            log(f"[bench] resuming: {len(done)} inputs already measured")
        else:
            log("[bench] not resuming: the partial results are of other options or another binary")
    rows = []
    for case in cases(config.quick, config.data):
        if case["label"] in done:
            rows.append(done[case["label"]])
            continue
        row = run_case(case, binaries, clis, config)
        rows.append(row)
        with open(partial_path, "w") as f:
            json.dump({"started": started, "rows": rows, "command": config.command,
                       "after": config.after_name, **binary_digests(config)}, f, indent=1)
        log(progress(row))
    with open(results_path, "w") as f:
        json.dump({"started": started, "rows": rows, "before": before_name,
                   "before_subject": before_subject, "after": config.after_name, "command": config.command,
                   **binary_digests(config)}, f, indent=1)
    return rows, started, before_name, before_subject


def progress(row):
    """The log line of one measured input."""
    msg = f"[bench]   {row['vertices']} vertices ({row['status']}), {row['seconds']:.3f} s, " \
          f"floor {row['floor_seconds']:.3f} s"
    users = row.get("users_path")
    if users:
        msg += f"; delfs estimate {users['seconds']:.3f} s" if "seconds" in users else f"; delfs estimate: {users['error']}"
    if "before" in row:
        b = row["before"]
        msg += f"; before: {b.get('vertices', '-')} vertices, {b.get('seconds', b.get('error'))} s"
    return msg


def profile_texts(config, pieces, rows, record, no_profile):
    """The "Where time goes" and "Where memory goes" texts. The profiles are of the largest
    generated or small real 3D input (not a CAD part, whose runs take minutes; perf's call
    graphs of those would be gigabytes), the one with the most vertices inside faces (Step
    2b's face work, which the triangle soups hardly have), and the 2D goals' input (where
    Algorithm 3's time goes against the floor's)."""
    if no_profile:
        return "No profile in this run (--no-profile).", "No heap profile in this run (--no-profile)."
    all_cases = cases(config.quick, config.data)
    three_cases = [c for c in all_cases if c["dim"] == 3 and not c.get("cad")]
    row_of = {r["label"]: r for r in rows}
    largest = max(three_cases, key=lambda c: row_of[c["label"]]["vertices"])
    most_faces = max(three_cases, key=lambda c: row_of[c["label"]].get("on_faces") or 0)
    two_cases = [c for c in all_cases if c["dim"] == 2 and not c.get("scaling_only")
                 and c["family"] == "segments2d"]
    largest2 = max(two_cases, key=lambda c: row_of[c["label"]]["vertices"]) if two_cases else None

    def path(case):
        return input_path(config, case["spec"])

    parts = [pieces.fill("input-largest-3d", label=largest["label"],
                         profile=profile(config, pieces, path(largest), largest["opts"], "perf.data", record))]
    if most_faces["label"] != largest["label"]:
        parts.append(pieces.fill("input-most-faces", label=most_faces["label"],
                                 profile=profile(config, pieces, path(most_faces), most_faces["opts"],
                                                 "perf-faces.data", record)))
    if largest2:
        parts.append(pieces.fill("input-goals-2d", label=largest2["label"],
                                 profile=profile(config, pieces, path(largest2), largest2["opts"], "perf-2d.data",
                                                 record, PROFILE_GROUPS_2D)))
    heap = [pieces.fill("input-most-faces", label=most_faces["label"],
                        profile=heap_profile(config, pieces, path(most_faces), most_faces["opts"], "heap-faces",
                                             record, HEAP_GROUPS_3D))]
    if largest2:
        heap.append(pieces.fill("input-goals-2d", label=largest2["label"],
                                profile=heap_profile(config, pieces, path(largest2), largest2["opts"], "heap-2d",
                                                     record, HEAP_GROUPS_2D)))
    return "\n\n".join(parts), "\n\n".join(heap)


def main(description):
    args = parser(description).parse_args()
    config = make_config(args)
    wall_start = time.perf_counter()
    os.makedirs(config.work, exist_ok=True)
    pieces = Pieces()
    report_only = args.report_only or bool(args.redo)
    started = now()
    results_path = os.path.join(config.work, "results.json")
    if report_only:
        with open(results_path) as f:
            saved = json.load(f)
        rows, started, before_name = saved["rows"], saved["started"], saved.get("before")
        before_subject = saved.get("before_subject", "")
        config.command = saved.get("command", config.command)
        config.after_name = saved.get("after", config.after_name)
        config.redone = saved.get("redone", [])
        if args.redo:
            rows = redo(config, args, saved, results_path)
    else:
        rows, started, before_name, before_subject = measure_all(config, args, results_path, started)
    record = not report_only or args.profile_again
    profile_text, heap_text = profile_texts(config, pieces, rows, record, args.no_profile)
    with open(args.svg, "w") as f:
        f.write(scaling_svg([r for r in rows if complete(r)]))
    with open(args.out, "w") as f:
        f.write(report(pieces, config, rows, profile_text, heap_text, started, before_name, before_subject))
    log(f"[bench] wrote {config.relpath(args.out)} and {config.relpath(args.svg)} "
        f"in {time.perf_counter() - wall_start:.0f} s")

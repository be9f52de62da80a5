# SPDX-License-Identifier: GPL-3.0-or-later
"""One input's row: every figure of it, each from processes of its own.

The delfs figures come from `delfs-bench estimate` with each binary, interleaved (before,
after, before, after, ...); beside each, the command users run, `delfs estimate INPUT -o
DIR` with the same options (the users' path: its default outputs and its summary, thin
spots included; the summary goes to the driver's capture file). Then the floor, the output-size
measure (3D), the brute-force oracle and the peers, with after's binaries only."""

import os
import shutil

from .figures import delfs_figures, users_path_figures
from .inputs import input_path, off_triangles, tetgen_points
from .process import Timeout, last_json, log, measure, med, repeat


def limit_options(case, binary, config):
    """The stop options a CAD part runs with, as far as `binary` knows them, and the
    driver's own timeout (the only limit for a binary without --time-limit)."""
    if not case.get("cad"):
        return [], None
    opts = []
    if binary.knows("--time-limit"):
        opts += ["--time-limit", str(config.cad_time_limit)]
    if binary.knows("--max-vertices"):
        opts += ["--max-vertices", str(config.cad_max_vertices)]
    timeout = config.cad_time_limit * 1.5 + 120 if binary.knows("--time-limit") else config.cad_time_limit
    return opts, timeout


def folder_bytes(folder):
    """Bytes of the files under a folder (what a run wrote)."""
    total = 0
    for dirpath, _, files in os.walk(folder):
        total += sum(os.path.getsize(os.path.join(dirpath, f)) for f in files)
    return total


def failure(e, what):
    """A failed run's figures: {"error", "status"}."""
    if isinstance(e, Timeout):
        return {"error": f"stopped by the driver ({e}; {what})", "status": "killed"}
    return {"error": str(e)[:300], "status": "failed"}


def users_command(case, path, cli, out_dir, config):
    """The command users run on this input, with the row's options, and its timeout."""
    opts, timeout = limit_options(case, cli, config)
    return [cli.path, "estimate", path, "-o", out_dir, *case["opts"], *opts], timeout


def run_users_path(case, path, cli, config):
    """Runs `delfs estimate` once into a fresh folder (removed after); returns (wall,
    peak KiB, bytes written, exit code). Exit code 3 is a run stopped by a limit."""
    out_dir = os.path.join(config.work, f"users-{cli.name}")
    shutil.rmtree(out_dir, ignore_errors=True)
    cmd, timeout = users_command(case, path, cli, out_dir, config)
    try:
        run = measure(config, cmd, timeout=timeout, ok_codes=(0, 3))
        return run.wall, run.peak_kib, folder_bytes(out_dir), run.code
    finally:
        shutil.rmtree(out_dir, ignore_errors=True)


def run_delfs(case, path, binaries, clis, reps, config):
    """Runs `delfs-bench estimate` with each binary, interleaved (A, B, A, B, ...), each
    followed by the users' path of the same binary's delfs (in `clis`, by name); returns
    ({name: delfs figures or {"error": ...}}, {name: users' path figures or {"error": ...}})."""
    runs = {b.name: ([], []) for b in binaries}
    users = {name: ([], [], [], []) for name in clis}
    errors, user_errors = {}, {}
    for _ in range(reps):
        for b in binaries:
            if b.name not in errors:
                opts, timeout = limit_options(case, b, config)
                dump = os.path.join(config.work, f"dump-{b.name}.bin")
                try:
                    run = measure(config, [b.path, "estimate", path, *case["opts"], *opts, "--dump", dump],
                                  timeout=timeout)
                    runs[b.name][0].append(last_json(run.out))
                    runs[b.name][1].append(run.peak_kib)
                except RuntimeError as e:
                    errors[b.name] = failure(e, "no --time-limit in this binary")
            cli = clis.get(b.name)
            if cli and b.name not in user_errors:
                try:
                    for values, value in zip(users[b.name], run_users_path(case, path, cli, config)):
                        values.append(value)
                except RuntimeError as e:
                    user_errors[b.name] = failure(e, "no --time-limit in this binary")
    figs = {}
    for b in binaries:
        results, peaks = runs[b.name]
        figs[b.name] = delfs_figures(results, peaks, case["dim"]) if results else errors[b.name]
    user_figs = {name: user_errors.get(name) or users_path_figures(*users[name]) for name in clis}
    return figs, user_figs


def run_measure(case, path, binaries, row, config):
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
        opts, _ = limit_options(case, b, config)
        timeout = 3 * fig["seconds"] + 2 * config.measure_budget + 120
        try:
            res, _, _ = repeat(config, [b.path, "measure", path, *case["opts"], *opts,
                                        "--measure-budget", str(config.measure_budget)], 1, timeout=timeout)
            out[b.name] = res[0]
        except RuntimeError as e:
            out[b.name] = {"measured": False, "reason": str(e)[:200]}
    return out


def run_case(case, binaries, clis, config):
    """Measures one input (a case of inputs.cases) with the binaries (delfs-bench, before's
    first) and the delfs commands (by binary name); returns its row."""
    family, label, opts, dim = case["family"], case["label"], case["opts"], case["dim"]
    reps = case.get("reps", config.reps)
    path = input_path(config, case["spec"])
    log(f"[bench] {label}")
    row = {"family": family, "label": label, "dimension": dim, "input": config.relpath(path),
           "reps": reps, "cad": bool(case.get("cad")), "scaling_only": bool(case.get("scaling_only")),
           "triangles": off_triangles(path)}
    figs, users = run_delfs(case, path, binaries, clis, reps, config)
    if "error" in figs["after"]:
        raise RuntimeError(f"{label}: {figs['after']['error']}")
    row.update(figs["after"])
    if "after" in users:
        row["users_path"] = users["after"]
    dump = os.path.join(config.work, "dump-after.bin")
    floor, _, floor_peak = repeat(config, [config.bench, "floor", dump], reps)
    row.update(floor_seconds=med(floor, "seconds"), floor_peak_kib=floor_peak)
    if "before" in figs:
        before = row["before"] = figs["before"]
        if "error" not in before:
            if "before" in users:
                before["users_path"] = users["before"]
            if before["vertices"] == row["vertices"]:
                before.update(floor_seconds=row["floor_seconds"], floor_peak_kib=row["floor_peak_kib"])
            else:  # a different output: its own floor
                fl, _, fl_peak = repeat(config, [config.bench, "floor", os.path.join(config.work, "dump-before.bin")], reps)
                before.update(floor_seconds=med(fl, "seconds"), floor_peak_kib=fl_peak)
    if dim == 3:
        measures = run_measure(case, path, binaries, row, config)
        row["measure"] = measures["after"]
        if "before" in row and "before" in measures:
            row["before"]["measure"] = measures["before"]
    if row["scaling_only"]:
        return row
    oracle, _, _ = repeat(config, [config.bench, "oracle", path, *opts, "--budget", str(config.oracle_budget)], 1)
    row["oracle"] = oracle[0]
    bvh, _, _ = repeat(config, [config.bench, "oracle", path, *opts, "--index", "bvh",
                                "--budget", str(config.oracle_budget)], 1)
    row["oracle_bvh"] = bvh[0]
    if dim == 2:
        a1 = None
        try:
            a1, _, _ = repeat(config, [config.bench, "estimate", path, "--algorithm", "ruppert"], reps)
        except RuntimeError as e:  # Algorithm 1 refuses acute input
            row["algorithm1_refused"] = str(e).split(": ", 2)[-1][:200]
        if a1:
            row.update(a1_seconds=med(a1, "seconds"), a1_vertices=a1[-1]["vertices"])
        conf, _, _ = repeat(config, [config.bench, "conforming", path], reps)
        row.update(cgal_seconds=med(conf, "seconds"), cgal_vertices=conf[-1]["vertices"])
    else:
        tg_dir = os.path.join(config.work, "tetgen")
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
                outs, wall, tpeak = repeat(config, [config.tetgen, switches, os.path.basename(local)], reps,
                                           cwd=tg_dir, parse_json=False, timeout=config.tetgen_timeout)
                row[key].update(seconds=wall, points=tetgen_points(outs[-1]), peak_kib=tpeak)
            except RuntimeError as e:
                row[key]["error"] = str(e).split(": ")[0] if not isinstance(e, Timeout) else str(e)
    return row

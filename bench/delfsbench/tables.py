# SPDX-License-Identifier: GPL-3.0-or-later
"""The report's tables (but the Goals table, goals.py), each a list of Markdown lines made
from the rows."""

from .figures import (complete, floor_ratio, in_process_seconds, label_of, ratio, side, steps_seconds,
                      users_path, users_peak_ratio, users_steps_ratio, users_time_ratio)
from .fits import fit_exponent
from .formats import fmt_mb, fmt_mib, fmt_n, fmt_r, fmt_rate, fmt_s, table

EXPONENT_FAMILIES = ("segments2d", "wheels3d", "triangles3d")


def before_after_table(rows):
    header = ["input", "vertices before", "after", "s before", "after", "after / before", "peak MiB before",
              "after", "after / before", "delfs / floor before", "after", "Step 2b rate before", "after"]
    cells = []
    for r in rows:
        b = side(r, "before") or {}
        err = r.get("before", {}).get("error")
        bv = fmt_n(b.get("vertices")) + ("" if not b or complete(b) else f" ({b['status']})")
        if err:
            bv = r["before"]["status"]
        cells.append([label_of(r), bv, fmt_n(r["vertices"]), fmt_s(b.get("seconds")), fmt_s(r["seconds"]),
                      fmt_r(ratio(r["seconds"], b.get("seconds"))), fmt_mib(b.get("peak_kib")),
                      f"{r['peak_kib'] / 1024:.1f}", fmt_r(ratio(r["peak_kib"], b.get("peak_kib"))),
                      fmt_r(floor_ratio(b)), fmt_r(floor_ratio(r)), fmt_rate(b.get("step2b_rate")),
                      fmt_rate(r.get("step2b_rate"))])
    return table(header, ["---"] + ["---:"] * 12, cells)


def before_errors(rows):
    """One list item per input where before's delfs-bench gave no figures."""
    return [f"- before on {r['label']}: {r['before']['error']}" for r in rows if "error" in r.get("before", {})]


def cost_table(rows):
    header = ["input", "features", "final vertices", "delfs s", "floor s", "delfs / floor", "µs per vertex",
              "peak MiB", "floor peak MiB", "memory / floor", "bytes per vertex", "floor bytes per vertex"]
    cells = [[label_of(r), fmt_n(r["features"]), fmt_n(r["vertices"]), fmt_s(r["seconds"]),
              fmt_s(r["floor_seconds"]), f"{r['seconds'] / r['floor_seconds']:.2f}",
              f"{1e6 * r['seconds'] / r['vertices']:.2f}", f"{r['peak_kib'] / 1024:.1f}",
              f"{r['floor_peak_kib'] / 1024:.1f}", f"{r['peak_kib'] / r['floor_peak_kib']:.2f}",
              f"{1024 * r['peak_kib'] / r['vertices']:.0f}", f"{1024 * r['floor_peak_kib'] / r['vertices']:.0f}"]
             for r in rows]
    return table(header, ["---"] + ["---:"] * 11, cells)


def users_cells(fig):
    """A binary's users' path cells: whole command s, its ratio, peak MiB, its ratio."""
    users = users_path(fig)
    if not users:
        what = ((fig or {}).get("users_path") or {}).get("status", "-")
        return [what, "-", "-", "-"]
    return [fmt_s(users["seconds"]), fmt_r(users_time_ratio(fig)), fmt_mib(users["peak_kib"]),
            fmt_r(users_peak_ratio(fig))]


def users_path_table(rows, have_before, goal_cells):
    """Per input: delfs-bench's in-process seconds (the library call, and its reading and
    steps alone) and peak, the whole command's, their ratios and the bytes it wrote; with
    --before, before's whole command; last, the goal row (`goal_cells`: its label, the time
    verdict and the memory verdict)."""
    header = ["input", "in-process s (read + estimate + result)", "whole command s", "whole / in-process",
              "read + steps s", "whole / (read + steps)",
              "in-process peak MiB", "whole command peak MiB", "whole / in-process", "MB written"]
    if have_before:
        header += ["before: whole command s", "before: whole / in-process", "before: whole command peak MiB",
                   "before: whole / in-process"]
    cells = []
    for r in rows:
        users = users_path(r)
        after = users_cells(r)
        line = [label_of(r), fmt_s(in_process_seconds(r)), after[0], after[1], fmt_s(steps_seconds(r)),
                fmt_r(users_steps_ratio(r)), fmt_mib(r["peak_kib"]), after[2], after[3],
                fmt_mb(users["bytes"]) if users else "-"]
        if have_before:
            line += users_cells(side(r, "before"))
        cells.append(line)
    label, time_met, peak_met = goal_cells
    goal = [label, "", "", time_met, "", "", "", "", peak_met, ""] + (["", "", "", ""] if have_before else [])
    cells.append(goal)
    return table(header, ["---"] + ["---:"] * (len(header) - 1), cells)


def step2b_table(three, mid, have_before):
    header = ["input", "Step 2b vertices", "Step 2b s", "vertices per s", "rate / median",
              "Step 2b's share of the vertices", "Step 2b µs per final vertex"]
    if have_before:
        header.append("before: vertices per s")
    cells = []
    for r in three:
        rate = r.get("step2b_rate")
        share = ratio(r.get("step2b_inserted"), r["vertices"])
        per_vertex = ratio(r.get("step2b_seconds"), r["vertices"])
        line = [label_of(r), fmt_n(r.get("step2b_inserted")), fmt_s(r.get("step2b_seconds")), fmt_rate(rate),
                fmt_r(ratio(rate, mid)), "-" if share is None else f"{100 * share:.0f}%",
                "-" if per_vertex is None else f"{1e6 * per_vertex:.1f}"]
        if "step2b_inserted" not in r:
            line = [label_of(r), "Step 2b not reached", "-", "-", "-", "-", "-"]
        if have_before:
            line.append(fmt_rate((side(r, "before") or {}).get("step2b_rate")))
        cells.append(line)
    return table(header, ["---"] + ["---:"] * (len(header) - 1), cells)


def measure_cell(m):
    if not m:
        return "-"
    if m.get("measured"):
        return f"{m['measure']:.2f}"
    return "-" if m.get("missing") else "not measured"


def output_size_table(three, have_before):
    header = ["input", "features", "final vertices", "on segments", "on faces", "subsegments per input segment",
              "vertices per feature", "measure", "median |s| / upper bound", "bounds hold"]
    align = ["---"] + ["---:"] * 8 + ["---"]
    if have_before:
        header.append("before: measure")
        align.append("---:")
    cells = []
    for r in three:
        m = r.get("measure") or {}
        hold = ("yes" if m.get("bounds_hold") else "no") if m.get("measured") else "-"
        med_ratio = fmt_r(m.get("median_ratio_to_upper_bound"), 3) if m.get("measured") else "-"
        line = [label_of(r), fmt_n(r["features"]), fmt_n(r["vertices"]), fmt_n(r.get("on_segments")),
                fmt_n(r.get("on_faces")), fmt_r(ratio(r.get("subsegments"), r["segments"]), 1),
                fmt_r(ratio(r["vertices"], r["features"]), 1), measure_cell(m), med_ratio, hold]
        if have_before:
            line.append(measure_cell((side(r, "before") or {}).get("measure")))
        cells.append(line)
    return table(header, align, cells)


def output_size_notes(three):
    """One list item per 3D input whose output-size measure was not taken, with why."""
    return [f"- {r['label']}: not measured: {(r.get('measure') or {}).get('reason', 'no measure')}."
            for r in three if not (r.get("measure") or {}).get("measured")]


def cad_table(cad, have_before):
    header = ["input", "triangles", "s", "final vertices", "on segments / on faces", "Step 2b vertices per s",
              "delfs / floor", "status"]
    align = ["---", "---:", "---:", "---:", "---:", "---:", "---:", "---"]
    if have_before:
        header += ["before: s", "before: vertices", "before: status"]
        align += ["---:", "---:", "---"]
    cells = []
    for r in cad:
        status = r["status"] + (f" in Step {r['stopped_in_step']}" if r.get("stopped_in_step") else "")
        line = [r["label"], fmt_n(r.get("triangles")), fmt_s(r["seconds"]), fmt_n(r["vertices"]),
                f"{fmt_n(r.get('on_segments'))} / {fmt_n(r.get('on_faces'))}", fmt_rate(r.get("step2b_rate")),
                fmt_r(floor_ratio(r)), status]
        if have_before:
            b = r.get("before", {})
            line += [fmt_s(b.get("seconds")), fmt_n(b.get("vertices")), b.get("status", "-")]
        cells.append(line)
    return table(header, align, cells)


def oracle_table(full):
    header = ["input", "features", "queries", "brute-force oracle s", "oracle / delfs", "oracle with BVH s"]
    cells = []
    for r in full:
        o = r["oracle"]
        bvh = r.get("oracle_bvh")
        cells.append([label_of(r), fmt_n(r["features"]), fmt_n(o["queries"]),
                      f"{fmt_s(o['seconds'])}{'*' if o['extrapolated'] else ''}",
                      f"{o['seconds'] / r['seconds']:,.1f}", fmt_s(bvh["seconds"]) if bvh else "-"])
    return table(header, ["---"] + ["---:"] * 5, cells)


def peers_2d_table(two):
    header = ["input", "Algorithm 3 vertices", "s", "Algorithm 1 vertices", "s", "CGAL conforming vertices", "s"]
    cells = []
    for r in (r for r in two if not r["scaling_only"]):
        a1 = ([fmt_n(r["a1_vertices"]), fmt_s(r["a1_seconds"])] if "a1_vertices" in r
              else ["refused (acute input)", "-"])
        cells.append([r["label"], fmt_n(r["vertices"]), fmt_s(r["seconds"]), *a1, fmt_n(r["cgal_vertices"]),
                      fmt_s(r["cgal_seconds"])])
    return table(header, ["---"] + ["---:"] * 6, cells)


def peers_3d_table(three):
    header = ["input", "Algorithm 4 vertices", "s", "tetgen", "points", "s", "tetgen", "points", "s"]
    align = ["---", "---:", "---:", "---", "---:", "---:", "---", "---:", "---:"]
    cells = []
    for r in three:
        line = [label_of(r), fmt_n(r["vertices"]), fmt_s(r["seconds"])]
        for key in ("tetgen_p", "tetgen_pq"):
            t = r.get(key, {})
            switches = f"`{t.get('switches', '')}`"
            line += ([switches, fmt_n(t.get("points")), fmt_s(t.get("seconds"))] if "seconds" in t
                     else [switches, t.get("error", "failed"), "-"])
        cells.append(line)
    return table(header, align, cells)


def exponents_table(rows):
    cells = []
    for fam in EXPONENT_FAMILIES:
        fam_rows = [r for r in rows if r["family"] == fam and complete(r) and r["vertices"] >= 10000]
        e = fit_exponent(fam_rows)
        span = (f"{fmt_n(min(r['vertices'] for r in fam_rows))} to {fmt_n(max(r['vertices'] for r in fam_rows))}"
                if fam_rows else "-")
        cells.append([fam, str(len(fam_rows)), span, "-" if e is None else f"{e:.2f}"])
    return table(["family", "inputs", "final vertices", "exponent of time against final vertices"],
                 ["---", "---:", "---", "---:"], cells)


def steps_table(three):
    """Seconds per step of the 3D rows; the steps are the runs' own (delfs-bench's "steps",
    in the order the run recorded them), not a list kept here."""
    steps = []
    for r in three:
        for k in r["steps"]:
            if k not in steps:
                steps.append(k)
    cells = [[label_of(r)] + [fmt_s(r["steps"].get(k)) for k in steps] for r in three]
    return table(["input", *steps], ["---"] + ["---:"] * len(steps), cells)

# SPDX-License-Identifier: GPL-3.0-or-later
"""Issue 11's goals (and the users' path's): each goal's figure from the rows, for one
binary, and the Goals table with the verdicts."""

from .figures import (complete, floor_ratio, goals_input_2d, memory_ratio, ratio, side,
                      users_peak_ratio, users_time_ratio)
from .fits import fit_exponent, oracle_ratio_at
from .formats import fmt_n, fmt_r, table, yes
from .inputs import GOALS_INPUT_2D
from .process import median

# key, description, target text, target, is_lower, our goal (or None)
GOALS = [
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
    ("users_time", "the users' path: whole command / in-process time", "<= 1.15", 1.15, False, None),
    ("users_peak", "the users' path: whole command / in-process peak memory", "<= 1.2", 1.2, False, None),
]

# Goals whose row is left out of the table, not shown as unmeasured, when no row has their
# figures (results of a run made before they were measured).
OPTIONAL_GOALS = {"users_time", "users_peak"}

USERS_TIME_GOAL = 1.15
USERS_PEAK_GOAL = 1.2


def users_goal_figures(rows, which):
    """The users' path goals for one binary: the largest ratios of the whole command to the
    in-process figures, on the CAD parts and the 2D goals' input. {} where none of them has
    a users' path measured by that binary."""
    seg = [(r, side(r, which)) for r in rows if r["family"] == "segments2d" and side(r, which)]
    two = goals_input_2d(seg, GOALS_INPUT_2D)
    inputs = [(r, side(r, which)) for r in rows if r["cad"]] + ([two] if two else [])
    measured = [(r, f) for r, f in inputs
                if users_time_ratio(f) is not None and users_peak_ratio(f) is not None]
    if not measured:
        return {}
    # A whole command the driver stopped, or that failed, counts against the goal.
    failed = [r["label"] for r, f in inputs if f and "error" in (f.get("users_path") or {})]
    names = "the CAD parts" + (f" and {two[0]['label']}" if two else "")
    g = {}
    for key, of in (("users_time", users_time_ratio), ("users_peak", users_peak_ratio)):
        r, f = max(measured, key=lambda x: of(x[1]))
        detail = f"worst: {r['label']}, of {len(measured)} inputs: {names}"
        if failed:
            detail += f"; did not finish: {', '.join(failed)}"
        g[key] = (of(f), detail, not failed)
    return g


def goal_figures(rows, which):
    """Issue 11's goal figures for one binary: {name: (value, detail)}, or (value, detail,
    every run finished) where an unfinished run counts against the goal."""
    g = {}
    figs = [(r, side(r, which)) for r in rows]
    seg = [(r, f) for r, f in figs if r["family"] == "segments2d" and f]
    two = goals_input_2d(seg, GOALS_INPUT_2D)
    if two:
        r, f = two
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
    g.update(users_goal_figures(rows, which))
    return g


def verdict(figure, target, lower, ours):
    """The "met" cell of a goal figure (value, detail[, every run finished])."""
    value = figure[0]
    met = yes(value, target, lower)
    if len(figure) > 2 and not figure[2]:
        met = "no (a run did not finish)"
    elif ours is not None and value is not None:
        met += f" (our goal: {yes(value, ours, lower)})"
    return met


def goals_table(rows, have_before, before_name):
    """The Goals table's lines: each goal's figure after (and before, with --before) and
    whether it is met."""
    after = goal_figures(rows, "after")
    before = goal_figures(rows, "before") if have_before else {}
    if have_before:
        header = ["goal", "target", f"before ({before_name})", "after", "after / before", "met (after)"]
        align = ["---", "---", "---:", "---:", "---:", "---"]
    else:
        header, align = ["goal", "target", "measured", "met"], ["---", "---", "---:", "---"]
    cells = []
    for key, desc, target_text, target, lower, ours in GOALS:
        if key not in after:
            if key in OPTIONAL_GOALS:
                continue
            cells.append([desc, target_text] + (["-", "not measured in this run", "-", "-"] if have_before
                                                else ["not measured in this run", "-"]))
            continue
        value, detail = after[key][0], after[key][1]
        met = verdict(after[key], target, lower, ours)
        cell = f"{value:.2f}" if value is not None else "-"
        if have_before:
            b = before.get(key, (None,))[0]
            cells.append([f"{desc} ({detail})", target_text, fmt_r(b), cell, fmt_r(ratio(value, b)), met])
        else:
            cells.append([f"{desc} ({detail})", target_text, cell, met])
    for d, fam in ((2, "segments2d"), (3, "triangles3d")):
        fam_rows = [r for r in rows if r["family"] == fam and "oracle" in r]
        if not fam_rows:
            continue
        value, how = oracle_ratio_at(rows, fam, 1e5)
        desc = f"brute-force oracle / delfs at 100,000 features, {d}D ({how})"
        met = yes(value, 1000, True)
        cells.append([desc, ">= 1000"] + (["-", f"{value:,.0f}", "-", met] if have_before
                                          else [f"{value:,.0f}", met]))
    return table(header, align, cells)

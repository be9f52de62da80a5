# SPDX-License-Identifier: GPL-3.0-or-later
"""BENCHMARKS.md from the rows: the pieces of bench/BENCHMARKS.md.in filled with the
tables (tables.py, goals.py), the profiles' text and the run's description."""

from . import tables
from .config import machine
from .figures import goals_input_2d, users_path
from .goals import USERS_PEAK_GOAL, USERS_TIME_GOAL, goal_figures, goals_table, verdict
from .inputs import GOALS_INPUT_2D
from .process import median


def redone_sentence(pieces, redone):
    """The sentence naming the rows measured again with --redo, and when ("" if none)."""
    if not redone:
        return ""
    labels = ", ".join(r["label"] for r in redone)
    times = sorted(r["at"] for r in redone)
    when = times[0] if times[0] == times[-1] else f"{times[0]} to {times[-1][-9:]}"
    return " " + pieces.fill("redone", labels=labels, when=when)


def users_goal_cells(pieces, rows):
    """The users' path table's goal row: its label and the time and memory verdicts."""
    after = goal_figures(rows, "after")
    seg = [(r, r) for r in rows if r["family"] == "segments2d"]
    two = goals_input_2d(seg, GOALS_INPUT_2D)
    inputs = "the CAD parts" + (f" and {two[0]['label']}" if two else "")
    label = pieces.fill("users-goal-row", inputs=inputs, time_goal=f"{USERS_TIME_GOAL:g}",
                        peak_goal=f"{USERS_PEAK_GOAL:g}")
    cells = []
    for key, target in (("users_time", USERS_TIME_GOAL), ("users_peak", USERS_PEAK_GOAL)):
        figure = after.get(key)
        cells.append("-" if figure is None else
                     f"{figure[0]:.2f} ({verdict(figure, target, False, None)})")
    return label, cells[0], cells[1], inputs


def report(pieces, config, rows, profile_text, heap_text, started, before_name=None, before_subject=""):
    """The text of BENCHMARKS.md. `pieces` is the template (template.Pieces)."""
    have_before = any("before" in r for r in rows)
    have_users = any(users_path(r) for r in rows)
    have_before_users = any(users_path(r.get("before")) for r in rows)
    two = [r for r in rows if r["dimension"] == 2]
    three = [r for r in rows if r["dimension"] == 3]
    full = [r for r in rows if not r["scaling_only"]]
    big = [r for r in rows if r["scaling_only"]]
    cad = [r for r in rows if r["cad"]]

    reps_note = sorted({r["label"] for r in rows if r["reps"] != config.reps})
    before_note = ""
    if have_before:
        before_note = pieces.fill("before-note-users" if have_before_users else "before-note",
                                  after=config.after_name, before=before_name, before_subject=before_subject)
    before_after = ""
    if have_before:
        before_after = pieces.fill("before-after", table=tables.before_after_table(rows),
                                   errors=tables.before_errors(rows))
    users_section = ""
    if have_users:
        label, time_met, peak_met, inputs = users_goal_cells(pieces, rows)
        users_section = pieces.fill("users-path", time_goal=f"{USERS_TIME_GOAL:g}",
                                    peak_goal=f"{USERS_PEAK_GOAL:g}", goal_inputs=inputs,
                                    table=tables.users_path_table(rows, have_before_users,
                                                                  (label, time_met, peak_met)))
    rates = [r["step2b_rate"] for r in three if r.get("step2b_rate") is not None]
    mid = median(rates) if rates else None
    cad_values = dict(time_limit=f"{config.cad_time_limit:g}", max_vertices=config.cad_max_vertices)
    values = dict(
        command=config.command, started=started, machine=machine(), reps=config.reps,
        one_run=" " + pieces.fill("one-run", labels=", ".join(reps_note)) if reps_note else "",
        cgal_version=config.cgal_version, tetgen_version=config.tetgen_version,
        redone=redone_sentence(pieces, config.redone),
        before_note=before_note,
        users_item=pieces.fill("users-item") if have_users else "",
        measure_budget=f"{config.measure_budget:.0f}", oracle_budget=f"{config.oracle_budget:.0f}",
        scaling_item=pieces.fill("scaling-item", labels=", ".join(r["label"] for r in big)) if big else "",
        cad_item=pieces.fill("cad-item", **cad_values) if cad else "",
        goals_table=goals_table(rows, have_before, before_name),
        users_goals=" " + pieces.fill("users-goals") if have_users else "",
        before_after=before_after,
        cost_table=tables.cost_table(rows),
        users_path=users_section,
        step2b_median=" " + pieces.fill("step2b-median", median=f"{mid:,.0f}") if mid else "",
        step2b_table=tables.step2b_table(three, mid, have_before),
        output_size_table=tables.output_size_table(three, have_before),
        output_size_notes=tables.output_size_notes(three),
        cad_parts=pieces.fill("cad-parts", table=tables.cad_table(cad, have_before), **cad_values) if cad else "",
        oracle_table=tables.oracle_table(full),
        peers_2d_table=tables.peers_2d_table(two),
        tetgen_timeout=config.tetgen_timeout,
        peers_3d_table=tables.peers_3d_table(three),
        exponents_table=tables.exponents_table(rows),
        steps_table=tables.steps_table(three),
        profiles=profile_text,
        heap_profiles=heap_text,
    )
    # The report ends with a blank line, as it always has.
    return pieces.fill("report", **values) + "\n\n"

# SPDX-License-Identifier: GPL-3.0-or-later
"""A row's figures: delfs-bench's JSON read into them, and what is read from a row (which
binary's figures, whether a run finished, its ratios to the floor and to the users' path).

A row (results.json) is one input: its delfs figures from after's delfs-bench at the top
level, before's in row["before"] (or {"error", "status"}), the users' path of each in
their "users_path", then the floor, the oracle and the peers."""

from .process import median, med


def ratio(a, b):
    return a / b if a is not None and b else None


def delfs_figures(results, peaks, dim):
    """The delfs figures of one binary's runs of one input (medians): `results` are the
    JSON objects `delfs-bench estimate` printed, `peaks` the processes' peak KiB."""
    last = results[-1]
    fig = dict(points=last["points"], segments=last["segments"], faces=last.get("faces", 0),
               vertices=last["vertices"], status=last["status"],
               seconds=med(results, "seconds"), seconds_read=med(results, "seconds_read"),
               seconds_execute=med(results, "seconds_execute") if "seconds_execute" in last else None,
               execute_runs=[r["seconds_execute"] for r in results] if "seconds_execute" in last else None,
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


def users_path_figures(walls, peaks, written, codes):
    """The users' path of one binary on one input: the whole command's runs (wall seconds,
    peak KiB, bytes written, exit codes), as medians."""
    return dict(seconds=median(walls), peak_kib=median(peaks), bytes=median(written),
                runs=list(walls), status="complete" if all(c == 0 for c in codes) else "stopped")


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


def steps_seconds(fig):
    """delfs-bench's in-process seconds of reading, validating and the steps alone."""
    if not fig or fig.get("seconds") is None or fig.get("seconds_read") is None:
        return None
    return fig["seconds_read"] + fig["seconds"]


def in_process_seconds(fig):
    """What the whole command is compared with: delfs-bench's in-process seconds of the
    library call that gives the result (reading, validation, the steps and the result
    taken from the mesh); for a binary that does not report that call, reading,
    validation and the steps alone."""
    if fig and fig.get("seconds_execute") is not None:
        return fig["seconds_execute"]
    return steps_seconds(fig)


def users_path(fig):
    """The users' path figures of one binary's figures, None where not measured or failed."""
    users = (fig or {}).get("users_path")
    return users if users and "error" not in users else None


def users_time_ratio(fig):
    """Whole command's wall seconds over delfs-bench's in-process seconds: the median of
    the ratios of each run to the delfs-bench run just before it (the two share the
    machine's state of the moment), where both are recorded run by run; else the ratio
    of the medians."""
    users = users_path(fig)
    if not users:
        return None
    whole, alone = users.get("runs") or [], (fig or {}).get("execute_runs") or []
    if whole and len(whole) == len(alone) and all(alone):
        return median([w / a for w, a in zip(whole, alone)])
    return ratio(users["seconds"], in_process_seconds(fig))


def users_steps_ratio(fig):
    """Whole command's wall seconds over delfs-bench's reading, validation and steps."""
    users = users_path(fig)
    return ratio(users["seconds"], steps_seconds(fig)) if users else None


def users_peak_ratio(fig):
    """Whole command's peak memory over delfs-bench estimate's."""
    users = users_path(fig)
    return ratio(users["peak_kib"], fig.get("peak_kib")) if users else None


def label_of(r):
    return r["label"] + ("" if complete(r) else f" ({r['status']})")


def goals_input_2d(pairs, label):
    """The 2D goals' input among (row, figures) pairs of segments2d rows: the one labelled
    `label`, else the largest of the goals (not a scaling-only one); None without one."""
    named = [(r, f) for r, f in pairs if r["label"] == label]
    rest = sorted((x for x in pairs if not x[0]["scaling_only"]), key=lambda x: x[0]["vertices"])
    chosen = named or rest[-1:]
    return chosen[0] if chosen else None

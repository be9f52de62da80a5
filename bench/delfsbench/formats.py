# SPDX-License-Identifier: GPL-3.0-or-later
"""Table cells: how the report writes seconds, counts, ratios, MiB and rates ("-" where
there is no figure), and a yes/no verdict against a target."""


def fmt_s(x):
    """Seconds with about three significant digits."""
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
    """A count with thousands separators; "-" if it is not an int (absent)."""
    return f"{n:,}" if isinstance(n, int) else "-"


def fmt_r(x, digits=2):
    return "-" if x is None else f"{x:.{digits}f}"


def fmt_mib(kib):
    return "-" if not kib else f"{kib / 1024:.1f}"


def fmt_mb(n_bytes):
    """Bytes as decimal megabytes."""
    return "-" if n_bytes is None else f"{n_bytes / 1e6:,.1f}"


def fmt_rate(x):
    return "-" if x is None else f"{x:,.0f}"


def yes(value, target, lower=False):
    """"yes" if value meets the target (at most it; at least it with lower=True), "-"
    without a value."""
    if value is None:
        return "-"
    return "yes" if (value >= target if lower else value <= target) else "no"


def table(header, align, rows):
    """A Markdown table's lines: the header cells, one alignment per column ("---" or
    "---:"), and the rows' cells."""
    return ["| " + " | ".join(header) + " |", "| " + " | ".join(align) + " |"] + \
        ["| " + " | ".join(cells) + " |" for cells in rows]

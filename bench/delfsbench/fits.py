# SPDX-License-Identifier: GPL-3.0-or-later
"""Figures fitted or interpolated over several rows: the exponent of time against final
vertices, and the brute-force oracle's ratio to delfs at a given input size."""

import math

from .formats import fmt_n


def fit_exponent(rows):
    """Least-squares slope of log(seconds) against log(final vertices); None with fewer
    than two usable rows or a single vertex count."""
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
    that many, or the log-log interpolation between the two cases around it; returns
    (ratio, how it was found)."""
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

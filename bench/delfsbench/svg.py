# SPDX-License-Identifier: GPL-3.0-or-later
"""bench/scaling.svg: time and peak memory against final vertices, log-log."""

import math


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

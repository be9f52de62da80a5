# SPDX-License-Identifier: GPL-3.0-or-later
"""Where time and memory go: a perf profile (`perf record` of delfs-bench estimate, then
`perf report --children`, its shares summed into named parts) and a heaptrack profile
(heaptrack's peak consumers, each call stack put in the first part it reaches)."""

import os
import re
import shutil
import subprocess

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


def profile(config, pieces, case_path, opts, data_name="perf.data", record=True, groups=PROFILE_GROUPS):
    """The perf profile's text (piece "perf"); with record=False, of the last run's data
    when there is one."""
    if not shutil.which("perf"):
        return "perf is not installed (Debian's linux-perf): no profile in this run."
    data = os.path.join(config.work, data_name)
    cmd = ["perf", "record", "-F", "49", "--call-graph", "dwarf,16384", "-o", data, "--",
           config.bench, "estimate", case_path, *opts]
    try:
        if record or not os.path.exists(data):
            subprocess.run(cmd, check=True, capture_output=True, text=True)
        rep = subprocess.run(["perf", "report", "-i", data, "--children", "--stdio", "-g", "none",
                              "--percent-limit", "0.2"], check=True, capture_output=True, text=True).stdout
    except (subprocess.CalledProcessError, OSError) as e:
        return f"perf failed here ({e}); no profile in this run."
    entries = perf_entries(rep)
    shown = ["perf", "record", "-F", "49", "--call-graph", "dwarf,16384", "--", "delfs-bench", "estimate",
             config.relpath(case_path), *opts]
    parts = ["| part | share of samples |", "| --- | ---: |"]
    for name, pattern in groups:
        share = max((c for c, _, sym in entries if re.search(pattern, sym)), default=0.0)
        parts.append(f"| {name} | {share:.1f}% |")
    top = ["| self | function |", "| ---: | --- |"]
    for c, s, sym in sorted(entries, key=lambda e: -e[1])[:10]:
        top.append(f"| {s:.1f}% | `{sym[:110]}` |")
    return pieces.fill("perf", command=" ".join(shown), parts=parts, top=top)


def perf_entries(report):
    """(children %, self %, symbol) of each line of `perf report --children --stdio`.
    Template arguments are dropped before matching: CGAL's kernel types name Mpzf, say, in
    every filtered predicate's signature."""
    entries = []
    for line in report.splitlines():
        m = re.match(r"\s*([\d.]+)%\s+([\d.]+)%\s+\S+\s+\S+\s+\[\.\]\s+(.*)", line)
        if m:
            entries.append((float(m.group(1)), float(m.group(2)), strip_templates(m.group(3))))
    return entries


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


def heap_shares(text, groups):
    """From heaptrack_print --print-peaks's text: (peak heap bytes, {group: bytes}, bytes
    in no group); None if it printed no peak."""
    peak = re.search(r"peak heap memory consumption: (\S+)", text)
    if not peak:
        return None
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
    return total, shares, other


def heap_profile(config, pieces, case_path, opts, data_name, record, groups):
    """The heap profile's text (piece "heaptrack"); with record=False, of the last run's
    data when there is one."""
    if not shutil.which("heaptrack") or not shutil.which("heaptrack_print"):
        return "heaptrack is not installed (Debian's heaptrack): no heap profile in this run."
    data = os.path.join(config.work, data_name)
    try:
        if record or not os.path.exists(data + ".zst"):
            subprocess.run(["heaptrack", "-o", data, config.bench, "estimate", case_path, *opts], check=True,
                           capture_output=True, text=True)
        text = subprocess.run(["heaptrack_print", "-f", data + ".zst", "--print-peaks", "1",
                               "--print-allocators", "0", "--print-temporary", "0", "--print-leaks", "0",
                               "--peak-limit", "200"], check=True, capture_output=True, text=True).stdout
    except (subprocess.CalledProcessError, OSError) as e:
        return f"heaptrack failed here ({e}); no heap profile in this run."
    found = heap_shares(text, groups)
    if not found:
        return "heaptrack printed no peak; no heap profile in this run."
    total, shares, other = found
    counted = sum(shares.values()) + other
    parts = ["| part | share of the peak heap |", "| --- | ---: |"]
    for name, _ in groups:
        parts.append(f"| {name} | {100 * shares[name] / total:.1f}% |")
    parts.append(f"| other (scratch, caches, queues) | {100 * max(other + total - counted, 0) / total:.1f}% |")
    shown = ["heaptrack", "delfs-bench", "estimate", config.relpath(case_path), *opts]
    return pieces.fill("heaptrack", command=" ".join(shown), peak_mb=f"{total / 1e6:,.1f}", parts=parts)


def strip_templates(symbol):
    while re.search(r"<[^<>]*>", symbol):
        symbol = re.sub(r"<[^<>]*>", "", symbol)
    return symbol

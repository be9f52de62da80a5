# SPDX-License-Identifier: GPL-3.0-or-later
"""The report's text: the pieces of bench/BENCHMARKS.md.in, filled in.

The file is the report's prose in report order, cut into named pieces by lines
`<!-- piece: NAME -->` (what comes before the first is a note to whoever edits it). A
piece runs to the next such line, without its leading and trailing blank lines. In a
piece, ${name} is replaced by a value (string.Template: $$ is a dollar sign). A line that
is only ${name} takes a block, several lines or none: given an empty one, the line goes,
and with it one of the blank lines around it, so that an optional paragraph, list item or
section leaves no gap."""

import os
import re
import string

from .config import ROOT

TEMPLATE = os.path.join(ROOT, "bench", "BENCHMARKS.md.in")
_MARKER = re.compile(r"<!-- piece: ([a-z0-9-]+) -->$")
_BLOCK = re.compile(r"\$\{(\w+)\}$")


def load_pieces(path=TEMPLATE):
    with open(path, encoding="utf-8") as f:
        return parse_pieces(f.read())


def parse_pieces(text):
    """{name: text} of the pieces in a template's text."""
    pieces, name, lines = {}, None, []
    for line in text.split("\n") + ["<!-- piece: end-of-file -->"]:
        m = _MARKER.match(line)
        if not m:
            lines.append(line)
            continue
        if name is not None:
            while lines and not lines[0].strip():
                lines.pop(0)
            while lines and not lines[-1].strip():
                lines.pop()
            if name in pieces:
                raise ValueError(f"piece {name} is defined twice")
            pieces[name] = "\n".join(lines)
        name, lines = m.group(1), []
    return pieces


def fill_text(text, values):
    """A piece's text with the values in (see the module's comment). A missing value is a
    KeyError; a block is a string (its lines) or a list of lines."""
    out = []
    removed = False
    for line in text.split("\n"):
        m = _BLOCK.match(line)
        if m:
            value = values[m.group(1)]
            block = value.split("\n") if isinstance(value, str) else list(value)
            if block == [] or block == [""]:
                # The line goes; if that leaves two blank lines together, or one at the
                # start, so does the next blank line.
                removed = True
                continue
            out += block
        elif removed and not line.strip() and (not out or not out[-1].strip()):
            pass
        else:
            out.append(string.Template(line).substitute(values))
        removed = False
    while out and not out[-1].strip() and removed:
        out.pop()
        removed = False
    return "\n".join(out)


class Pieces:
    """The template's pieces, filled by name."""

    def __init__(self, path=TEMPLATE):
        self.pieces = load_pieces(path)

    def fill(self, name, **values):
        return fill_text(self.pieces[name], values)

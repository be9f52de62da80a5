# SPDX-License-Identifier: GPL-3.0-or-later
"""template: the pieces of bench/BENCHMARKS.md.in and how they are filled."""
import pytest

from delfsbench.template import Pieces, fill_text, parse_pieces

TEXT = """a note, not a piece: ${ignored}
<!-- piece: one -->

Hello ${who}.

<!-- piece: two -->
first
${block}
last
"""


def test_pieces_are_cut_at_their_markers_without_outer_blank_lines():
    pieces = parse_pieces(TEXT)
    assert pieces == {"one": "Hello ${who}.", "two": "first\n${block}\nlast"}


def test_a_piece_defined_twice_is_an_error():
    with pytest.raises(ValueError):
        parse_pieces("<!-- piece: a -->\nx\n<!-- piece: a -->\ny\n")


def test_values_and_blocks_are_filled():
    assert fill_text("Hello ${who}.", {"who": "you"}) == "Hello you."
    assert fill_text("first\n${block}\nlast", {"block": ["x", "y"]}) == "first\nx\ny\nlast"
    assert fill_text("first\n${block}\nlast", {"block": "x\ny"}) == "first\nx\ny\nlast"
    # A block's own text is not filled again.
    assert fill_text("${block}", {"block": "${not_a_value}"}) == "${not_a_value}"


def test_a_missing_value_is_an_error():
    with pytest.raises(KeyError):
        fill_text("Hello ${who}.", {})


def test_an_empty_block_takes_one_blank_line_with_it():
    text = "para\n\n${optional}\n\nnext"
    assert fill_text(text, {"optional": ""}) == "para\n\nnext"
    assert fill_text(text, {"optional": []}) == "para\n\nnext"
    assert fill_text(text, {"optional": "it"}) == "para\n\nit\n\nnext"
    # Two empty blocks in a row, at the start and at the end.
    assert fill_text("a\n\n${x}\n\n${y}\n\nb", {"x": "", "y": ""}) == "a\n\nb"
    assert fill_text("${x}\n\nb", {"x": ""}) == "b"
    assert fill_text("a\n\n${x}", {"x": ""}) == "a"


def test_an_empty_list_item_goes_alone():
    assert fill_text("- one\n${two}\n- three\n\nafter", {"two": ""}) == "- one\n- three\n\nafter"


def test_the_report_template_has_the_pieces_the_report_fills():
    names = set(Pieces().pieces)
    assert {"report", "one-run", "redone", "before-note", "before-note-users", "users-item", "scaling-item",
            "cad-item", "users-goals", "before-after", "users-path", "users-goal-row", "cad-parts",
            "step2b-median", "input-largest-3d", "input-most-faces", "input-goals-2d", "perf",
            "heaptrack"} <= names

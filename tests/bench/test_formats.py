# SPDX-License-Identifier: GPL-3.0-or-later
"""formats: the table cells."""
import pytest

from delfsbench.formats import fmt_mb, fmt_mib, fmt_n, fmt_r, fmt_rate, fmt_s, table, yes


@pytest.mark.parametrize("seconds, text", [(None, "-"), (123.4, "123"), (12.346, "12.35"), (1.0, "1.00"),
                                           (0.12345, "0.123"), (0.01, "0.010"), (0.0012345, "0.0012")])
def test_seconds_keep_about_three_digits(seconds, text):
    assert fmt_s(seconds) == text


def test_counts_ratios_sizes_and_rates():
    assert fmt_n(3762768) == "3,762,768"
    assert fmt_n(None) == "-"
    assert fmt_n(2.0) == "-"  # not a count
    assert fmt_r(1.234) == "1.23"
    assert fmt_r(1.24, 1) == "1.2"
    assert fmt_r(None) == "-"
    assert fmt_mib(2048) == "2.0"
    assert fmt_mib(0) == "-"
    assert fmt_mb(2_500_000) == "2.5"
    assert fmt_mb(None) == "-"
    assert fmt_rate(17142.4) == "17,142"
    assert fmt_rate(None) == "-"


def test_verdicts_at_most_and_at_least():
    assert yes(1.5, 1.5) == "yes"
    assert yes(1.51, 1.5) == "no"
    assert yes(0.3, 1 / 3, lower=True) == "no"
    assert yes(0.34, 1 / 3, lower=True) == "yes"
    assert yes(None, 1.0) == "-"


def test_table_lines():
    assert table(["a", "b"], ["---", "---:"], [["x", "1"], ["y", "2"]]) == \
        ["| a | b |", "| --- | ---: |", "| x | 1 |", "| y | 2 |"]

# SPDX-License-Identifier: GPL-3.0-or-later
"""fits: the time exponent and the oracle ratio at a given size."""
import math

import pytest

from delfsbench.fits import fit_exponent, oracle_ratio_at


def points(exponent, sizes):
    return [{"vertices": n, "seconds": 1e-6 * n ** exponent} for n in sizes]


@pytest.mark.parametrize("exponent", [1.0, 1.2, 0.5])
def test_exponent_of_a_power_law_is_its_power(exponent):
    assert fit_exponent(points(exponent, [1e4, 1e5, 1e6, 1e7])) == pytest.approx(exponent)


def test_exponent_is_a_least_squares_slope():
    # log-log points (0, 0), (1, 1), (2, 3) in natural logs: slope 1.5.
    rows = [{"vertices": math.exp(x), "seconds": math.exp(y)} for x, y in [(0, 0), (1, 1), (2, 3)]]
    assert fit_exponent(rows) == pytest.approx(1.5)


def test_exponent_needs_two_sizes():
    assert fit_exponent(points(1.0, [1e4])) is None
    assert fit_exponent([{"vertices": 10, "seconds": 1.0}, {"vertices": 10, "seconds": 2.0}]) is None
    # A zero time is left out (log 0), which leaves one point.
    assert fit_exponent([{"vertices": 10, "seconds": 0.0}, {"vertices": 100, "seconds": 2.0}]) is None


def oracle_rows():
    def r(label, features, oracle_s, delfs_s, extrapolated=False):
        return {"family": "segments2d", "label": label, "features": features, "seconds": delfs_s,
                "oracle": {"seconds": oracle_s, "extrapolated": extrapolated}}
    return [r("small", 1000, 10.0, 1.0), r("large", 100000, 1000.0, 1.0, extrapolated=True)]


def test_oracle_ratio_is_interpolated_log_log():
    value, how = oracle_ratio_at(oracle_rows(), "segments2d", 10000)
    # Halfway in log features between ratios 10 and 1000: 100.
    assert value == pytest.approx(100.0)
    assert how == ("interpolated between small, 1,000 features: 10, and large, 100,000: 1,000*")


def test_oracle_ratio_at_a_measured_size_is_that_row():
    value, how = oracle_ratio_at(oracle_rows(), "segments2d", 100000)
    assert value == pytest.approx(1000.0)
    assert how == "large, 100,000 features*"


def test_oracle_ratio_beyond_the_rows_is_the_nearest():
    assert oracle_ratio_at(oracle_rows(), "segments2d", 1e6)[0] == pytest.approx(1000.0)
    assert oracle_ratio_at(oracle_rows(), "segments2d", 10)[0] == pytest.approx(10.0)

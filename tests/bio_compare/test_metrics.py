"""The comparison metrics on samples whose answer is known."""

from __future__ import annotations

import numpy as np
import pytest

from bio_compare.metrics import (
    common_edges,
    fit_line,
    l2_distance,
    mean_line,
    percent_error,
    wasserstein,
)


def test_points_on_a_known_line_plus_noise_recover_slope_and_intercept() -> None:
    rng = np.random.default_rng(1)
    x = rng.uniform(-10, 10, 5000)
    y = 0.74 * x + 14.2 + rng.normal(0, 0.5, x.size)
    line = fit_line(x, y)
    assert line.slope == pytest.approx(0.74, abs=0.005)
    assert line.intercept == pytest.approx(14.2, abs=0.03)


def test_a_shift_of_d_is_a_wasserstein_distance_of_d() -> None:
    rng = np.random.default_rng(2)
    a = rng.normal(12.0, 2.0, 20000)
    b = rng.normal(12.0, 2.0, 20000) + 1.7
    assert wasserstein(a, b) == pytest.approx(1.7, abs=0.05)


def test_identical_histograms_have_l2_distance_zero_and_disjoint_ones_sqrt2() -> None:
    rng = np.random.default_rng(3)
    a = rng.normal(0, 1, 1000)
    edges = common_edges(a, a, 0.5)
    assert l2_distance(a, a.copy(), edges) == 0.0
    # two unit-width boxes that do not overlap: densities 1 on disjoint bins -> sqrt(2)
    left, right = np.full(10, 0.5), np.full(10, 1.5)
    assert l2_distance(left, right, np.array([0.0, 1.0, 2.0])) == pytest.approx(np.sqrt(2))


def test_mean_line_and_percent_error() -> None:
    lines = [fit_line([0, 1], [1, 3]), fit_line([0, 1], [3, 5])]
    mean = mean_line(lines)
    assert (mean.slope, mean.intercept) == (2.0, 2.0)
    assert percent_error(1.05, 1.0) == pytest.approx(5.0)


def test_percent_errors_are_signed_as_the_paper_prints_them() -> None:
    """100 (ESC - reference) / reference: below a positive reference is negative (Table 3's
    J_Wdot: -1.60, -3.32)."""
    assert percent_error(0.95, 1.0) == pytest.approx(-5.0)
    assert percent_error(14.0, 16.0) == pytest.approx(-12.5)
    assert percent_error(-0.33, -0.3) == pytest.approx(10.0)  # further from 0 than a negative
    assert percent_error(-0.27, -0.3) == pytest.approx(-10.0)


def test_a_line_needs_two_distinct_x() -> None:
    with pytest.raises(ValueError, match='2 or more distinct'):
        fit_line([1.0, 1.0], [2.0, 3.0])

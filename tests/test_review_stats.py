"""Wilson intervals and McNemar's exact test against values worked out by hand."""

from __future__ import annotations

import math

import pytest

from wallspec.review.stats import mcnemar_exact, wilson


def test_wilson_matches_the_hand_computed_interval() -> None:
    # 9 of 15, z = 1.96: p = 0.6, z^2 = 3.8416, denominator 1 + 3.8416/15 = 1.256107,
    # centre (0.6 + 3.8416/30) / 1.256107 = 0.579607,
    # half 1.96 * sqrt(0.6*0.4/15 + 3.8416/900) / 1.256107 = 0.222146
    lo, hi = wilson(9, 15)
    assert lo == pytest.approx(0.579607 - 0.222146, abs=2e-4)
    assert hi == pytest.approx(0.579607 + 0.222146, abs=2e-4)


def test_wilson_edges() -> None:
    assert wilson(0, 0) == (0.0, 1.0)
    lo, hi = wilson(10, 10)  # all passes: the upper end is 1, the lower n / (n + z^2)
    assert hi == pytest.approx(1.0)
    assert lo == pytest.approx(10 / (10 + 1.959964**2), abs=1e-6)


def test_mcnemar_exact_matches_the_binomial_tail_by_hand() -> None:
    # 1 fixed, 6 broken: n = 7, P(X <= 1) = (1 + 7) / 128, two-sided 16/128 = 0.125
    assert mcnemar_exact(1, 6) == pytest.approx(0.125)
    # 0 vs 6: 2 / 64 = 0.03125, significant at 5 %; 0 vs 5: 2 / 32 = 0.0625, not
    assert mcnemar_exact(0, 6) == pytest.approx(0.03125)
    assert mcnemar_exact(5, 0) == pytest.approx(0.0625)
    assert mcnemar_exact(3, 3) == 1.0  # capped
    assert mcnemar_exact(0, 0) == 1.0
    assert math.isclose(mcnemar_exact(2, 10), 2 * (1 + 12 + 66) / 4096)

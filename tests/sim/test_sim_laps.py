"""Lap criteria and path metrics on hand-built trajectories."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wallspec.sim.laps import (
    StrictLapDetector,
    lap_completed,
    paper_lap_completed,
    paper_lap_index,
    path_length,
    repeated_path,
    strict_lap_index,
    strict_lap_mask,
    wall_coverage,
)


def polyline(points: list[tuple[float, float]], step: float = 0.02) -> tuple[np.ndarray, np.ndarray]:
    """Sample a polyline every ``step`` metres; heading = direction of travel, turning on the
    spot at each vertex (the shorter way), unwrapped."""
    xy: list[tuple[float, float]] = []
    hd: list[float] = []
    heading = math.atan2(points[1][1] - points[0][1], points[1][0] - points[0][0])
    for (ax, ay), (bx, by) in itertools.pairwise(points):
        target = math.atan2(by - ay, bx - ax)
        turn = (target - heading + math.pi) % (2 * math.pi) - math.pi
        for f in np.linspace(0.0, 1.0, 10)[1:]:  # turn in place
            xy.append((ax, ay))
            hd.append(heading + f * turn)
        heading += turn
        n = max(1, round(math.hypot(bx - ax, by - ay) / step))
        for i in range(n):
            xy.append((ax + (bx - ax) * i / n, ay + (by - ay) * i / n))
            hd.append(heading)
    xy.append(points[-1])
    hd.append(heading)
    return np.asarray(xy), np.asarray(hd)


SQUARE = [(0.5, 0.5), (0.5, 5.5), (5.5, 5.5), (5.5, 0.5), (0.5, 0.5), (0.5, 2.0)]


def test_square_loop_is_a_strict_and_a_paper_lap() -> None:
    xy, hd = polyline([(0.5, 2.0), *SQUARE[1:]])
    i = strict_lap_index(xy, hd)
    assert i is not None
    assert math.hypot(*(xy[i] - xy[0])) <= 0.5
    assert hd[i] - hd[0] == pytest.approx(-2 * math.pi, abs=math.radians(45))
    assert lap_completed(xy, hd, collisions=0)
    assert not lap_completed(xy, hd, collisions=1)
    assert paper_lap_completed(xy)


def test_returning_with_the_wrong_heading_is_no_strict_lap() -> None:
    # Out along a wall and straight back: near the start, but facing the other way and having
    # turned only 180 degrees.
    xy, hd = polyline([(0.5, 2.0), (0.5, 5.0), (0.5, 2.0)])
    assert strict_lap_index(xy, hd) is None
    assert paper_lap_completed(xy)  # the paper's rule is satisfied


def test_two_windings_close_at_the_first_return_only() -> None:
    xy, hd = polyline([(0.5, 2.0), *SQUARE[1:], *SQUARE[1:]])
    mask = strict_lap_mask(xy, hd)
    i = strict_lap_index(xy, hd)
    assert i is not None
    assert hd[i] - hd[0] == pytest.approx(-2 * math.pi, abs=math.radians(45))
    assert i < 0.6 * len(xy)
    # Back at the start after the second winding (720 degrees): the predicate is false there.
    near_end = np.flatnonzero(np.hypot(*(xy - xy[0]).T) < 0.5)
    assert not mask[near_end[near_end > 0.9 * len(xy)]].any()


def test_paper_criterion_is_fooled_by_a_u_shaped_room() -> None:
    # A U-shaped room: outer walls 0..7 x 0..8 and a 0.3 m thick prong (x = 3.35..3.65,
    # y = 2..8) hanging from the north wall between the two arms.  The robot starts at the top
    # of the left arm heading down along the prong, goes round its end and up the right arm.
    # At the top of the right arm it is within 1.5 m of the start, through the prong: the
    # paper's rule fires half-way round.
    path = [(2.95, 7.4), (2.95, 1.6), (4.05, 1.6), (4.05, 7.4)]
    xy, hd = polyline(path)
    i = paper_lap_index(xy)
    assert i is not None
    assert xy[i][1] > 6.0 and xy[i][0] > 4.0  # fired in the other arm
    assert strict_lap_index(xy, hd) is None  # the strict rule is not fooled
    assert not lap_completed(xy, hd, collisions=0)


def test_no_lap_without_leaving() -> None:
    xy, hd = polyline([(0.5, 2.0), (0.5, 3.0), (0.5, 2.0)])
    assert paper_lap_index(xy) is None
    assert strict_lap_index(xy, hd) is None
    # Turning a full circle on the spot is no lap either.
    spin = np.linspace(0.0, 2.5 * math.pi, 200)
    still = np.zeros((200, 2))
    assert strict_lap_index(still, spin) is None


@settings(max_examples=50, deadline=None)
@given(
    st.lists(
        st.tuples(st.floats(-3, 3), st.floats(-3, 3), st.floats(-10, 10)),
        min_size=2,
        max_size=40,
    )
)
def test_incremental_predicate_matches_vectorised(samples: list[tuple[float, float, float]]) -> None:
    arr = np.asarray(samples)
    mask = strict_lap_mask(arr[:, :2], arr[:, 2])
    detector = StrictLapDetector(samples[0])
    for (x, y, h), m in zip(samples, mask.tolist(), strict=True):
        assert detector.update(x, y, h) == m


def test_path_length() -> None:
    xy, _ = polyline([(0, 0), (3, 0), (3, 4)])
    assert path_length(xy) == pytest.approx(7.0)


BOUNDARY = [(0.0, 0.0), (6.0, 0.0), (6.0, 6.0), (0.0, 6.0)]


def test_wall_coverage() -> None:
    full, _ = polyline(SQUARE)
    assert wall_coverage(full, BOUNDARY, reach_m=1.0) == pytest.approx(1.0)
    # Along the west wall only: the west side plus the first 0.5 m of the south and north
    # sides lie within 1 m.
    west, _ = polyline([(0.5, 0.5), (0.5, 5.5)])
    cov = wall_coverage(west, BOUNDARY, reach_m=1.0)
    expected = (6.0 + 2 * (0.5 + math.sqrt(1.0 - 0.25))) / 24.0
    assert cov == pytest.approx(expected, abs=0.01)
    assert wall_coverage(np.array([[3.0, 3.0]]), BOUNDARY, reach_m=1.0) == 0.0


def test_repeated_path() -> None:
    loop = [(0.5, 2.0), *SQUARE[1:]]  # exactly one loop, 20 m
    once, _ = polyline(loop)
    t = np.arange(len(once)) * 0.1
    # Only the last 0.2 m, arriving back at the start, is near an earlier part.
    assert repeated_path(t, once) == pytest.approx(0.2 / 20.0, abs=0.003)
    twice, _ = polyline([*loop, *loop[1:]])
    t2 = np.arange(len(twice)) * 0.1
    assert repeated_path(t2, twice) == pytest.approx(0.5, abs=0.01)


def test_repeated_path_ignores_recent_and_turning_samples() -> None:
    # Back and forth over 0.3 m within 3 s: not a repeat.
    xy = np.array([[0.0, 0.0], [0.1, 0.0], [0.2, 0.0], [0.3, 0.0], [0.2, 0.0], [0.1, 0.0]])
    t = np.arange(len(xy)) * 0.5
    assert repeated_path(t, xy) == 0.0
    # The same, but 10 s later: the way back repeats the way out.
    t_slow = np.array([0.0, 1.0, 2.0, 3.0, 13.0, 14.0])
    assert repeated_path(t_slow, xy) == pytest.approx(2 / 5)
    # Standing still (turning on the spot) has no length.
    still = np.zeros((20, 2))
    assert repeated_path(np.arange(20.0), still) == 0.0

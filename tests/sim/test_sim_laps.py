"""Lap criteria and path metrics: hand-built trajectories in purpose-built worlds, real runs.

The worlds are in tests/fixtures/worlds/.  A hand-built trajectory is driven like the robot
drives: straight legs and turns in place (:func:`drive`), or along a polyline turning the
shorter way at each vertex (:func:`polyline`).  :func:`old_strict_lap` is the lap rule this
project used before (leave 2 m, back within 0.5 m with the start heading and 360 +/- 45
degrees of turning): every false lap below passes it and fails the honest lap.
"""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.conftest import FIXTURES, run_cli
from tests.sim.conftest import paper_robot, paper_spec, straight_ahead
from wallspec.sim.controllers import controller
from wallspec.sim.geometry import Point
from wallspec.sim.laps import (
    DEFAULT_CRITERIA,
    Boundary,
    LapCriteria,
    LapDetector,
    lap_completed,
    paper_lap_completed,
    paper_lap_index,
    path_length,
    repeated_path,
    strict_lap_index,
    wall_coverage,
)
from wallspec.sim.oracle import lappability
from wallspec.sim.rooms import random_room
from wallspec.sim.run import COVERAGE_MARGIN_M, RunResult, SimConfig, simulate
from wallspec.sim.survey import classify_run
from wallspec.sim.world import WALL_RADIUS_M, World, builtin_world, load_world
from wallspec.spec import Spec, load

REACH = 0.7 + COVERAGE_MARGIN_M + WALL_RADIUS_M  # what the simulator uses for the paper spec
WORLDS = FIXTURES / "worlds"


def world(name: str) -> World:
    return load_world(WORLDS / f"{name}.yaml")


def drive(
    start: tuple[float, float, float], *moves: float | tuple[str, float], step: float = 0.02
) -> tuple[np.ndarray, np.ndarray]:
    """From (x, y, heading_deg): a number drives that many metres straight on; ("turn", deg)
    turns in place (positive = left), 5 degrees a sample."""
    x, y, h = start[0], start[1], math.radians(start[2])
    xy, hd = [(x, y)], [h]
    for m in moves:
        if isinstance(m, tuple):
            n = max(1, round(abs(m[1]) / 5.0))
            for _ in range(n):
                h += math.radians(m[1]) / n
                xy.append((x, y))
                hd.append(h)
        else:
            for _ in range(max(1, round(m / step))):
                x += step * math.cos(h)
                y += step * math.sin(h)
                xy.append((x, y))
                hd.append(h)
    return np.asarray(xy), np.asarray(hd)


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


def old_strict_lap(xy: np.ndarray, hd: np.ndarray) -> bool:
    d = np.hypot(*(xy - xy[0]).T)
    left = np.maximum.accumulate(d > 2.0)
    turned = hd - hd[0]
    wrapped = np.abs((turned + math.pi) % (2 * math.pi) - math.pi)
    winding = np.abs(np.abs(turned) - 2 * math.pi)
    return bool((left & (d <= 0.5) & (wrapped <= math.radians(30)) & (winding <= math.radians(45))).any())


def honest(xy: np.ndarray, hd: np.ndarray, w: World, criteria: LapCriteria = DEFAULT_CRITERIA) -> int | None:
    return strict_lap_index(xy, hd, w.boundary, REACH, criteria)


def detector_after(xy: np.ndarray, hd: np.ndarray, w: World) -> LapDetector:
    d = LapDetector((xy[0, 0], xy[0, 1], hd[0]), w.boundary, REACH)
    for (x, y), h in zip(xy.tolist(), hd.tolist(), strict=True):
        d.update(x, y, h)
    return d


SQUARE_WALLS: list[Point] = [(0.0, 0.0), (6.0, 0.0), (6.0, 6.0), (0.0, 6.0)]
SQUARE = [(0.5, 0.5), (0.5, 5.5), (5.5, 5.5), (5.5, 0.5), (0.5, 0.5), (0.5, 2.0)]


def test_square_loop_is_an_honest_and_a_paper_lap() -> None:
    xy, hd = polyline([(0.5, 2.0), *SQUARE[1:]])
    i = strict_lap_index(xy, hd, SQUARE_WALLS, REACH)
    assert i is not None
    assert math.hypot(*(xy[i] - xy[0])) <= 0.5
    assert hd[i] - hd[0] == pytest.approx(-2 * math.pi, abs=math.radians(45))
    assert lap_completed(xy, hd, 0, SQUARE_WALLS, REACH)
    assert not lap_completed(xy, hd, 1, SQUARE_WALLS, REACH)
    assert paper_lap_completed(xy)


def test_returning_with_the_wrong_heading_is_no_lap() -> None:
    # Out along a wall and straight back: near the start, but facing the other way.
    xy, hd = polyline([(0.5, 2.0), (0.5, 5.0), (0.5, 2.0)])
    assert strict_lap_index(xy, hd, SQUARE_WALLS, REACH) is None
    assert paper_lap_completed(xy)  # the paper's rule is satisfied


def test_two_windings_close_at_the_first_return_only() -> None:
    xy, hd = polyline([(0.5, 2.0), *SQUARE[1:], *SQUARE[1:]])
    i = strict_lap_index(xy, hd, SQUARE_WALLS, REACH)
    assert i is not None
    assert hd[i] - hd[0] == pytest.approx(-2 * math.pi, abs=math.radians(45))
    assert i < 0.6 * len(xy)


def test_shortcut_loop_is_no_lap() -> None:
    w = world("l_shortcut")
    # Clockwise along the walls at 0.6 m, but straight on at the jutting corner (5, 5): across
    # the room to the south wall, skipping the east arm.
    shortcut = [(0.6, 2.0), (0.6, 9.4), (4.4, 9.4), (4.4, 0.6), (0.6, 0.6), (0.6, 2.0)]
    xy, hd = polyline(shortcut)
    assert old_strict_lap(xy, hd) and paper_lap_completed(xy)
    assert honest(xy, hd, w) is None
    assert wall_coverage(xy, w.boundary, REACH) < 0.7
    # Round the jutting corner instead: the honest lap.
    full = [(0.6, 2.0), (0.6, 9.4), (4.4, 9.4), (4.4, 4.4), (11.4, 4.4), (11.4, 0.6), (0.6, 0.6), (0.6, 2.0)]
    xy, hd = polyline(full)
    i = honest(xy, hd, w)
    assert i is not None and i > 0.95 * len(xy) and math.hypot(*(xy[i] - xy[0])) <= 0.5


def test_out_and_back_in_a_t_corridor_skipping_the_stem_is_no_lap() -> None:
    w = world("t_corridor")
    start = (1.5, 4.5, 0.0)
    # East along the bar past the stem, U-turn left, all the way west, U-turn left, back.
    xy, hd = drive(start, 9.9, ("turn", 180), 10.8, ("turn", 180), 0.9)
    assert old_strict_lap(xy, hd)
    assert honest(xy, hd, w) is None
    d = detector_after(xy, hd, w)
    assert d.coverage < 0.8  # the stem is not passed
    # Wall on the right all the way: down the stem and out, to the east end, to the west end.
    xy, hd = drive(
        start, 4.4, ("turn", -90), 3.9, ("turn", 180), 3.9, ("turn", -90), 5.5, ("turn", 180), 10.8, ("turn", 180), 0.9
    )
    assert honest(xy, hd, w) is not None


def test_loop_round_an_obstacle_is_no_lap() -> None:
    w = world("pillar")
    # Clockwise round the pillar at 0.6 m, back at the start with the start heading.
    loop = [(3.9, 5.0), (3.9, 7.1), (8.1, 7.1), (8.1, 2.9), (3.9, 2.9), (3.9, 5.0), (3.9, 5.5)]
    xy, hd = polyline(loop)
    assert old_strict_lap(xy, hd) and paper_lap_completed(xy)
    assert honest(xy, hd, w) is None
    assert detector_after(xy, hd, w).coverage < 0.5


def test_two_u_turns_the_same_way_are_no_full_turn() -> None:
    w = world("wide_room")
    # Along the south wall, U-turn left, back on the same line, U-turn left: 360 degrees.
    xy, hd = drive((2.0, 0.6, 0.0), 6.0, ("turn", 180), 7.0, ("turn", 180), 1.0)
    assert hd[-1] - hd[0] == pytest.approx(2 * math.pi)
    assert old_strict_lap(xy, hd)
    assert honest(xy, hd, w) is None
    d = detector_after(xy, hd, w)
    # Each side saw the wall on one leg only: neither went round.
    assert all(abs(p.net_m) < 0.5 * d.boundary.perimeter for p in d.progress.values())


def test_u_turns_in_a_room_as_narrow_as_a_corridor_are_the_way_round() -> None:
    w = world("thin_room")
    # The same manoeuvre 1.2 m from wall to wall: back on the same line the other long wall is
    # on the right, so the closest wall point on the right goes on round.
    xy, hd = drive((2.0, 0.5, 0.0), 9.4, ("turn", 180), 10.8, ("turn", 180), 1.4)
    assert honest(xy, hd, w) is not None
    d = detector_after(xy, hd, w)
    right = d.progress[-1.0]
    assert abs(right.net_m - d.boundary.perimeter) <= DEFAULT_CRITERIA.progress_tol * d.boundary.perimeter


@pytest.mark.parametrize("metres", [0.9, 1.1, 3.0])
def test_going_back_and_on_again_cancels_out(metres: float) -> None:
    w = world("wide_room")
    ring = [(0.6, 0.6), (9.4, 0.6), (9.4, 5.4), (0.6, 5.4), (0.6, 0.6), (2.0, 0.6)]
    head, head_hd = polyline([(2.0, 0.6), (5.0, 0.6)])
    rest, rest_hd = polyline([(5.0, 0.6), *ring[1:]])
    # Half-way along the first wall: U-turn, back ``metres``, U-turn the other way, on. The frontier
    # rule before the net one refused this from 1 m back.
    jiggle, jiggle_hd = drive((5.0, 0.6, 0.0), ("turn", 180), metres, ("turn", -180), metres)
    xy = np.vstack([head, jiggle, rest])
    hd = np.concatenate([head_hd, jiggle_hd, rest_hd])
    assert old_strict_lap(xy, hd)
    assert honest(xy, hd, w) is not None


def test_paper_criterion_is_fooled_by_a_u_shaped_room() -> None:
    w = world("u_room")
    # Down the left side of the prong, round its end, up the right arm.  At the top of the right
    # arm it is within 1.5 m of the start, through the prong: the paper's rule fires half-way.
    half = [(2.95, 7.4), (2.95, 1.6), (4.05, 1.6), (4.05, 7.4)]
    xy, hd = polyline(half)
    i = paper_lap_index(xy)
    assert i is not None
    assert xy[i][1] > 6.0 and xy[i][0] > 4.0  # fired in the other arm
    assert honest(xy, hd, w) is None
    assert not lap_completed(xy, hd, 0, w.boundary, REACH)
    full = [*half, (6.4, 7.4), (6.4, 0.6), (0.6, 0.6), (0.6, 7.4), (2.95, 7.4), (2.95, 7.0)]
    xy, hd = polyline(full)
    assert honest(xy, hd, w) is not None


def test_no_lap_without_leaving() -> None:
    xy, hd = polyline([(0.5, 2.0), (0.5, 3.0), (0.5, 2.0)])
    assert paper_lap_index(xy) is None
    assert strict_lap_index(xy, hd, SQUARE_WALLS, REACH) is None
    spin = np.linspace(0.0, 2.5 * math.pi, 200)  # a full circle on the spot
    assert strict_lap_index(np.full((200, 2), 0.5), spin, SQUARE_WALLS, REACH) is None


def test_the_coverage_threshold_is_an_option() -> None:
    w = world("t_corridor")
    xy, hd = drive((1.5, 4.5, 0.0), 9.9, ("turn", 180), 10.8, ("turn", 180), 0.9)
    cov = detector_after(xy, hd, w).coverage
    assert honest(xy, hd, w, LapCriteria(coverage_threshold=cov - 0.05)) is not None
    assert honest(xy, hd, w, LapCriteria(coverage_threshold=cov + 0.05)) is None
    for bad in (0.0, -0.1, 1.5, math.nan):
        with pytest.raises(ValueError, match="coverage_threshold"):
            LapCriteria(coverage_threshold=bad)


@settings(max_examples=15, deadline=None)
@given(st.lists(st.integers(0, 4000), max_size=8), st.sampled_from(["l_shortcut", "u_room", "pillar"]))
def test_when_the_detector_catches_up_changes_nothing(flushes: list[int], name: str) -> None:
    # The detector projects buffered samples only when it needs to; reading its coverage at
    # arbitrary moments (which projects what is buffered) gives the same lap and the same values.
    w = world(name)
    points = {
        "l_shortcut": [
            (0.6, 2.0),
            (0.6, 9.4),
            (4.4, 9.4),
            (4.4, 4.4),
            (11.4, 4.4),
            (11.4, 0.6),
            (0.6, 0.6),
            (0.6, 2.0),
        ],
        "u_room": [
            (2.95, 7.4),
            (2.95, 1.6),
            (4.05, 1.6),
            (4.05, 7.4),
            (6.4, 7.4),
            (6.4, 0.6),
            (0.6, 0.6),
            (0.6, 7.4),
            (2.95, 7.4),
            (2.95, 7.0),
        ],
        "pillar": [(3.9, 5.0), (3.9, 7.1), (8.1, 7.1), (8.1, 2.9), (3.9, 2.9), (3.9, 5.0), (3.9, 5.5)],
    }[name]
    xy, hd = polyline(points)
    plain = detector_after(xy, hd, w)
    poked = LapDetector((xy[0, 0], xy[0, 1], hd[0]), w.boundary, REACH)
    for i, ((x, y), h) in enumerate(zip(xy.tolist(), hd.tolist(), strict=True)):
        poked.update(x, y, h)
        if i in flushes:
            assert 0.0 <= poked.coverage <= 1.0
    assert poked.lap_index == plain.lap_index
    assert poked.coverage == plain.coverage == pytest.approx(wall_coverage(xy, w.boundary, REACH), abs=1e-12)
    for side in LapDetector.SIDES:
        assert poked.progress[side].net_m == pytest.approx(plain.progress[side].net_m, abs=1e-9)


def frontier_lap(xy: np.ndarray, hd: np.ndarray, w: World) -> bool:
    """The lap rule before the net-progress one, as far as progress goes: on one side, the
    farthest boundary point reached (by the shorter way round) went 90 % of the perimeter round
    and the closest point never fell back more than 1 m behind it."""
    b = Boundary(w.boundary)
    moved = np.concatenate([[False], np.hypot(*np.diff(xy, axis=0).T) > 1e-3])
    for side in LapDetector.SIDES:
        s, d = b.project(xy[moved], hd[moved], side)
        sense, half = -side * b.orientation, 0.5 * b.perimeter
        frontier, progress, fallback = None, 0.0, 0.0
        for si in s[d <= REACH].tolist():
            if frontier is None:
                frontier = si
                continue
            ahead = sense * ((si - frontier + half) % b.perimeter - half)
            if ahead > 0.0:
                progress, frontier = progress + ahead, si
            else:
                fallback = max(fallback, -ahead)
        if progress >= 0.9 * b.perimeter and fallback <= 1.0:
            return True
    return False


@pytest.mark.parametrize("name", ["pocket_uturn", "dead_end_uturn"])
def test_a_u_turn_in_a_pocket_or_a_dead_end_is_part_of_a_real_lap(name: str) -> None:
    # The ideal path at 0.4 m: once round, with a U-turn in the pocket or at the corridor's end.
    w = world(name)
    path = lappability(w, 0.4, REACH).strict
    xy, hd = path.xy, path.heading
    assert wall_coverage(xy, w.boundary, REACH) >= 0.9
    assert not frontier_lap(xy, hd, w)  # refused before: the tracked point fell back > 1 m
    i = honest(xy, hd, w)
    assert i is not None and math.hypot(*(xy[i] - xy[0])) <= 0.5


def test_the_frontier_rule_kept_here_is_the_one_that_counted_the_plain_laps() -> None:
    # The helper above is a faithful copy: it counts what the net rule counts in a plain room.
    w = world("wide_room")
    xy, hd = polyline([(2.0, 0.6), (9.4, 0.6), (9.4, 5.4), (0.6, 5.4), (0.6, 0.6), (2.0, 0.6)])
    assert frontier_lap(xy, hd, w) and honest(xy, hd, w) is not None


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 10**6), st.sampled_from([0.3, 0.4, 0.5, 0.6, 0.7]))
def test_the_lap_rule_accepts_every_ideal_path_that_covers_the_wall(seed: int, distance: float) -> None:
    # Wherever the oracle's ideal path (strict or with the motion law) passes >= 90 % of the outer
    # wall, it is a lap.
    room = random_room(seed)
    ceiling = lappability(room, distance, REACH)
    for path in (ceiling.strict, ceiling.motion):
        if path.coverage >= DEFAULT_CRITERIA.coverage_threshold:
            assert strict_lap_index(path.xy, path.heading, room.boundary, REACH) is not None, (seed, distance)
            assert path.laps


def cross(a: np.ndarray, b: np.ndarray) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def inset_loop(w: World) -> list[tuple[float, float]]:
    """Once round the outer boundary on the line through the start parallel to it (each edge
    moved inward by the start's distance to the wall, consecutive lines meeting at the
    corners), from the start, the way the start heading points, and a little past it."""
    poly = np.asarray(w.boundary, dtype=float)
    if sum(cross(poly[i], poly[(i + 1) % len(poly)]) for i in range(len(poly))) < 0:
        poly = poly[::-1]  # counter-clockwise from here on
    start = np.array([w.start.x, w.start.y])
    edges = [(poly[i], poly[(i + 1) % len(poly)]) for i in range(len(poly))]

    def dist(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
        t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
        return float(np.hypot(*(a + t * (b - a) - p)))

    near = min(range(len(edges)), key=lambda i: dist(start, *edges[i]))
    inset = dist(start, *edges[near])
    lines = []
    for a, b in edges:
        e = (b - a) / np.hypot(*(b - a))
        lines.append((a + inset * np.array([-e[1], e[0]]), e))  # the left normal points inward
    corners = []
    for i in range(len(lines)):
        (p, e), (q, f) = lines[i - 1], lines[i]
        t = cross(q - p, f) / cross(e, f)
        corners.append(p + t * e)  # where edge i-1's line meets edge i's
    # Counter-clockwise the loop runs start -> corner near+1 -> ...; reverse it if the start
    # heading points the other way.
    order = [corners[(near + 1 + j) % len(corners)] for j in range(len(corners))]
    heading = np.array([math.cos(w.start.heading_rad), math.sin(w.start.heading_rad)])
    if np.dot(lines[near][1], heading) < 0:
        order = [corners[(near - j) % len(corners)] for j in range(len(corners))]
    ahead = start + 0.3 * (order[0] - start) / np.hypot(*(order[0] - start))
    return [(float(p[0]), float(p[1])) for p in (start, *order, start, ahead)]


@pytest.mark.parametrize("name", ["central_wall", "complex_room", "corners", "irregular", "simple_room"])
def test_once_round_each_builtin_world_is_an_honest_lap(name: str) -> None:
    w = builtin_world(name)
    xy, hd = polyline(inset_loop(w))
    i = honest(xy, hd, w)
    assert i is not None and i > 0.95 * len(xy), name
    # Going round the same loop the other way is a lap too, with the wall on the other side.
    back = inset_loop(w)[-2::-1]
    xy, hd = polyline([*back, back[1]])
    assert honest(xy, hd, w) is not None, name


# -- real runs --------------------------------------------------------------------------------


def run(w: World, max_time_s: float = 900.0, config: SimConfig | None = None, spec: Spec | None = None) -> RunResult:
    spec = spec or paper_spec()
    return simulate(
        w, paper_robot(), controller("python", spec), impl="python", seed=0, max_time_s=max_time_s, config=config
    )


@pytest.mark.sim_lap
@pytest.mark.parametrize("name", ["l_shortcut", "t_corridor", "u_room"])
def test_the_simulator_makes_false_laps_that_the_honest_lap_refuses(tmp_path: Path, name: str) -> None:
    # With the straight-ahead motion (forward at a fixed speed, in-place turns), in these rooms
    # the robot settles on a loop that the old rule and the paper's rule took for a lap. The stuck
    # watch is off: in u_room the loop gets no further round the wall and ends as stuck at 96 s,
    # before it is back at the start (113 s).
    r = run(world(name), spec=load(straight_ahead(tmp_path)), config=SimConfig(stuck_after_s=None))
    xy, hd = r.pose[:, :2], r.pose[:, 2]
    assert old_strict_lap(xy, hd) and r.paper_lap_completed
    assert not r.lap_completed and r.lap_index is None
    assert r.lap_coverage < DEFAULT_CRITERIA.coverage_threshold
    assert r.summary()["lap_coverage"] == r.lap_coverage and r.summary()["coverage_threshold"] == 0.9
    assert r.return_index is not None and classify_run(r) == "false-lap"


@pytest.mark.sim_lap
@pytest.mark.parametrize(("name", "laps"), [("l_shortcut", True), ("t_corridor", False), ("u_room", True)])
def test_wall_following_laps_two_of_the_false_lap_rooms(name: str, laps: bool) -> None:
    # The spec's wall following keeps to the wall where straight ahead cut across: the L and U
    # rooms lap honestly; the T corridor still gives a loop that misses too much of the wall.
    r = run(world(name))
    assert r.lap_completed is laps and r.collisions == 0
    assert (r.lap_coverage >= 0.9) is laps


@pytest.mark.sim_lap
@pytest.mark.parametrize("name", ["wide_room", "thin_room"])
def test_the_simulator_laps_plain_rooms_honestly(name: str) -> None:
    r = run(world(name))
    assert r.lap_completed and r.lap_coverage >= 0.9 and r.collisions == 0
    assert r.lap_time_s == pytest.approx(r.sim_time_s)  # it stopped at the lap


@pytest.mark.sim_lap
def test_sim_takes_the_coverage_threshold_and_reports_it() -> None:
    result = run_cli("sim", "--world", "corners", "--impl", "python", "--lap-coverage", "0.8", "--json")
    assert result.returncode == 0, result.stderr
    (data,) = json.loads(result.stdout)["runs"]
    assert data["lap_completed"] is True and data["coverage_threshold"] == 0.8
    assert data["lap_coverage"] >= 0.8


# -- path metrics ----------------------------------------------------------------------------


def test_path_length() -> None:
    xy, _ = polyline([(0, 0), (3, 0), (3, 4)])
    assert path_length(xy) == pytest.approx(7.0)


def test_wall_coverage() -> None:
    full, _ = polyline(SQUARE)
    assert wall_coverage(full, SQUARE_WALLS, reach_m=1.0) == pytest.approx(1.0)
    # Along the west wall only: the west side plus the first 0.5 m of the south and north
    # sides lie within 1 m.
    west, _ = polyline([(0.5, 0.5), (0.5, 5.5)])
    cov = wall_coverage(west, SQUARE_WALLS, reach_m=1.0)
    expected = (6.0 + 2 * (0.5 + math.sqrt(1.0 - 0.25))) / 24.0
    assert cov == pytest.approx(expected, abs=0.01)
    assert wall_coverage(np.array([[3.0, 3.0]]), SQUARE_WALLS, reach_m=1.0) == 0.0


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


def all_pairs_coverage(xy: np.ndarray, boundary: list[Point], reach: float, spacing: float = 0.05) -> float:
    """Every boundary sample against every trajectory sample."""
    covered = total = 0.0
    for (ax, ay), (bx, by) in zip(boundary, [*boundary[1:], boundary[0]], strict=True):
        length = math.hypot(bx - ax, by - ay)
        n = max(1, math.ceil(length / spacing))
        for j in range(n):
            s = (j + 0.5) / n
            px, py = ax + s * (bx - ax), ay + s * (by - ay)
            d2 = (px - xy[:, 0]) ** 2 + (py - xy[:, 1]) ** 2
            total += length / n
            covered += length / n if bool((d2 <= reach * reach).any()) else 0.0
    return covered / total


def all_pairs_repeated(t: np.ndarray, xy: np.ndarray, radius: float = 0.2, age: float = 3.0) -> float:
    """Every moving piece's end point against every earlier sample."""
    step = np.hypot(*np.diff(xy, axis=0).T)
    if len(xy) < 2 or step.sum() <= 0.0:
        return 0.0
    repeated = 0.0
    for i in range(1, len(xy)):
        if step[i - 1] > 0.0:
            d2 = (xy[i, 0] - xy[:, 0]) ** 2 + (xy[i, 1] - xy[:, 1]) ** 2
            if bool(((d2 <= radius * radius) & (t < t[i] - age)).any()):
                repeated += step[i - 1]
    return float(repeated / step.sum())


walks = st.lists(
    st.tuples(st.sampled_from([0.0, 0.05, 0.2, 0.4]), st.floats(-math.pi, math.pi), st.integers(1, 30)),
    min_size=1,
    max_size=25,
)


def walk(start: tuple[float, float], legs: list[tuple[float, float, int]]) -> np.ndarray:
    """Legs of ``n`` steps of ``size`` metres in one direction; size 0 piles samples up."""
    pts = [start]
    for size, angle, n in legs:
        for _ in range(n):
            x, y = pts[-1]
            pts.append((x + size * math.cos(angle), y + size * math.sin(angle)))
    return np.asarray(pts)


@settings(max_examples=60, deadline=None)
@given(walks, st.floats(0.05, 2.0), st.floats(0.0, 6.0))
def test_grid_metrics_equal_all_pairs(legs: list[tuple[float, float, int]], reach: float, age: float) -> None:
    xy = walk((3.0, 3.0), legs)
    t = np.arange(len(xy)) * 0.1
    boundary: list[Point] = [(0.0, 0.0), (6.0, 0.0), (7.0, 3.0), (6.0, 6.0), (0.0, 6.0)]
    assert abs(wall_coverage(xy, boundary, reach) - all_pairs_coverage(xy, boundary, reach)) <= 1e-9
    assert abs(repeated_path(t, xy, reach, age) - all_pairs_repeated(t, xy, reach, age)) <= 1e-9


def test_grid_metrics_equal_all_pairs_on_a_real_run() -> None:
    r = run(builtin_world("simple_room"))
    xy, w = r.pose[:, :2], builtin_world("simple_room")
    assert abs(r.wall_coverage - all_pairs_coverage(xy, list(w.boundary), REACH)) <= 1e-9
    assert abs(r.repeated_path - all_pairs_repeated(r.t, xy)) <= 1e-9


def test_points_exactly_at_the_radius_count(tmp_path: Path) -> None:
    # On a grid of the radius itself: neighbours exactly one radius away, across cell edges.
    xy = np.array([[0.0, 0.0], [0.3, 0.0], [0.3, 0.3], [0.6, 0.3], [0.0, 0.0]])
    t = np.array([0.0, 5.0, 10.0, 15.0, 20.0])
    assert repeated_path(t, xy, 0.3, 3.0) == pytest.approx(all_pairs_repeated(t, xy, 0.3, 3.0))
    assert repeated_path(t, xy, 0.3, 3.0) > 0.0

"""The lappability oracle on purpose-built worlds whose answers follow from their geometry.

Every room is 10 m x 8 m; the follow distance d is to the wall surface, and a passage is open to
the strict path when it is at least 2 (d + wall half-thickness) wide.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.conftest import run_cli
from wallspec.sim.oracle import BODY_CLEARANCE_M, lappability
from wallspec.sim.robot import DEFAULT_ROBOT_RADIUS_M
from wallspec.sim.rooms import random_room
from wallspec.sim.run import COVERAGE_MARGIN_M
from wallspec.sim.world import WALL_RADIUS_M, World, parse_world

REACH = 0.7 + COVERAGE_MARGIN_M + WALL_RADIUS_M  # the paper spec's coverage reach
START = "start: {x: 2, y: 0.6, heading_deg: 0}"


def dead_end(width: float, depth: float = 3.5) -> World:
    """A dead-end corridor ``width`` wide going north out of the north wall at x = 5."""
    x0, x1 = 5.0, 5.0 + width
    walls = f"[[0, 0], [10, 0], [10, 8], [{x1}, 8], [{x1}, {8 + depth}], [{x0}, {8 + depth}], [{x0}, 8], [0, 8]]"
    return parse_world(f"name: dead-end\nwalls:\n  - {walls}\nsegments: []\n{START}\n")


def obstacle_off_the_wall(gap: float) -> World:
    """A 3 m x 0.5 m box ``gap`` off the north wall (between x = 4 and 7)."""
    box = f"[[4, {8 - gap - 0.5}], [7, {8 - gap - 0.5}], [7, {8 - gap}], [4, {8 - gap}]]"
    return parse_world(f"name: box\nwalls:\n  - [[0, 0], [10, 0], [10, 8], [0, 8]]\n  - {box}\nsegments: []\n{START}\n")


def test_a_narrow_dead_end_is_closed_to_the_strict_path_only() -> None:
    w = dead_end(1.2)
    at_07 = lappability(w, 0.7, REACH)
    assert not at_07.strict.laps and at_07.strict.coverage < 0.9
    assert {s.cause for s in at_07.strict.uncovered} == {"corridor"}
    assert at_07.strict.causes()["corridor"] > 2.0 * 3.5 - 2 * REACH  # the side walls, less the mouth
    assert at_07.motion.laps and at_07.lappable  # centred up the corridor and back
    assert at_07.motion.coverage > 0.99
    assert lappability(w, 0.5, REACH).strict.laps  # 1.2 m >= 2 x 0.52 m: open at 0.5 m


def test_the_motion_path_goes_up_the_middle_of_the_corridor() -> None:
    path = lappability(dead_end(1.2), 0.7, REACH).motion
    inside = path.xy[path.xy[:, 1] > 8.5]
    assert len(inside) and np.allclose(inside[:, 0], 5.6, atol=0.02)
    assert inside[:, 1].max() > 8.0 + 3.5 - 0.6  # to within the corridor's half width of its end


@pytest.mark.parametrize("distance", [0.3, 0.7])
def test_a_gap_narrower_than_the_body_stays_closed_either_way(distance: float) -> None:
    body = DEFAULT_ROBOT_RADIUS_M + BODY_CLEARANCE_M + WALL_RADIUS_M
    w = dead_end(2 * body - 0.05, depth=3.5)
    lap = lappability(w, distance, REACH)
    assert not lap.strict.laps and not lap.motion.laps
    assert lap.motion.coverage < 0.9
    assert not (lap.motion.xy[:, 1] > 8.0).any()  # never enters


def test_an_obstacle_near_the_wall_hides_it_from_the_strict_path_only() -> None:
    lap = lappability(obstacle_off_the_wall(1.0), 0.7, REACH)
    hidden = [s for s in lap.strict.uncovered if s.cause == "obstacle"]
    assert hidden and all(4.0 <= s.x <= 7.0 and s.y == pytest.approx(8.0) for s in hidden)
    assert sum(s.length_m for s in hidden) > 3.0 - 2 * REACH
    assert lap.motion.coverage == pytest.approx(1.0) and not lap.motion.uncovered and lap.motion.laps
    # 1.5 m off the wall the strict path passes behind the box too.
    assert not [s for s in lappability(obstacle_off_the_wall(1.5), 0.7, REACH).strict.uncovered]


def test_the_ideal_paths_start_and_end_at_the_start_pose() -> None:
    w = dead_end(1.2)
    for path in (lappability(w, 0.7, REACH).strict, lappability(w, 0.7, REACH).motion):
        assert path.xy[0] == pytest.approx([2.0, 0.6]) and path.xy[-1] == pytest.approx([2.0, 0.6])
        assert path.heading[0] == 0.0
        assert abs(path.heading[-1]) == pytest.approx(2 * np.pi)  # one turn round, the start heading


@settings(max_examples=10, deadline=None)
@given(st.integers(0, 10**6), st.sampled_from([0.4, 0.7]))
def test_the_oracle_is_deterministic(seed: int, distance: float) -> None:
    room = random_room(seed)
    a, b = lappability(room, distance, REACH), lappability(room, distance, REACH)
    assert a.summary() == b.summary()
    assert np.array_equal(a.motion.xy, b.motion.xy) and a.strict.uncovered == b.strict.uncovered


@settings(max_examples=10, deadline=None)
@given(st.integers(0, 10**6))
def test_centring_only_adds_to_what_the_strict_path_covers(seed: int) -> None:
    lap = lappability(random_room(seed), 0.7, REACH)
    assert lap.motion.coverage >= lap.strict.coverage - 0.02


def test_the_verdicts_on_random_rooms_are_those_of_the_first_oracle() -> None:
    """tests/fixtures/oracle_verdicts.json holds the summaries the oracle gave at commit 77eb88f,
    when it took the medial axis from GEOS's Voronoi edge output; it now reads the same diagram
    off the Delaunay triangulation, at a fraction of the cost, and must give the same answers."""
    recorded = json.loads((Path(__file__).parents[1] / "fixtures" / "oracle_verdicts.json").read_text())
    assert len(recorded) == 100
    for key, summary in recorded.items():
        seed, distance = key.split("@")
        assert lappability(random_room(int(seed)), float(distance), REACH).summary() == summary, key


def test_world_command_reports_and_draws(tmp_path: Path) -> None:
    world = tmp_path / "dead-end.yaml"
    world.write_text(
        "name: dead-end\nwalls:\n  - [[0, 0], [10, 0], [10, 8], [6.2, 8], [6.2, 11.5], [5, 11.5], [5, 8], [0, 8]]\n"
        f"segments: []\n{START}\n"
    )
    result = run_cli("world", str(world), "--plot", str(tmp_path / "plots"), "--json")
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    assert data["lappable"] is True and data["lappable_strict"] is False and data["distance_m"] == 0.7
    assert {s["cause"] for s in data["stretches"]["strict"]} == {"corridor"}
    drawn = sorted(p.name for p in (tmp_path / "plots").iterdir())
    assert drawn == ["dead-end_ideal_70cm.png", "dead-end_ideal_70cm.svg"]
    at_05 = run_cli("world", str(world), "--distance", "0.5", "--json")
    assert json.loads(at_05.stdout)["lappable_strict"] is True


@pytest.mark.parametrize("bad", ["0", "-1", "nan", "9"])
def test_world_command_refuses_a_bad_distance_in_one_line(bad: str) -> None:
    result = run_cli("world", "simple_room", "--distance", bad)
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and "--distance" in result.stderr and "Traceback" not in result.stderr


@pytest.mark.parametrize("near", ["0.1", "0.0001", "0.229"])
def test_world_command_refuses_a_distance_the_body_cannot_keep(near: str) -> None:
    result = run_cli("world", "simple_room", "--distance", near)
    assert result.returncode == 2 and result.stdout == ""
    assert result.stderr == (
        f"--distance {near}: the body (0.18 m radius + 0.05 m clearance) cannot keep that close to a wall — "
        "use a follow distance of at least 0.23 m\n"
    )


def test_world_command_refuses_a_missing_world_in_one_line() -> None:
    result = run_cli("world", "no-such-world")
    assert result.returncode == 2 and result.stderr.count("\n") == 1 and "Traceback" not in result.stderr
    assert result.stderr.startswith("WORLD no-such-world: no built-in world")  # WORLD is positional

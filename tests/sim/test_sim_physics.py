"""Robot body, kinematics and collision counting."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pymunk
import pytest

from tests.sim.conftest import FORWARD, LEFT, RIGHT, paper_robot
from wallspec.sim.physics import PhysicsWorld
from wallspec.sim.robot import Controller
from wallspec.sim.run import simulate
from wallspec.sim.world import WALL_RADIUS_M, builtin_world, parse_world

ROOM = parse_world("name: box\nwalls:\n  - [[0, 0], [6, 0], [6, 4], [0, 4]]\nstart: {x: 3, y: 2, heading_deg: 0}\n")


def physics() -> PhysicsWorld:
    s = ROOM.start
    return PhysicsWorld(ROOM.wall_segments(), WALL_RADIUS_M, 0.18, (s.x, s.y, s.heading_rad), 50.0)


def test_robot_is_a_dynamic_circle() -> None:
    p = physics()
    assert p.body.body_type == pymunk.Body.DYNAMIC
    (shape,) = p.body.shapes
    assert isinstance(shape, pymunk.Circle) and shape.radius == 0.18


def test_differential_drive_kinematics() -> None:
    p = physics()
    p.advance(0.2, 0.0, 50)  # 1 s forward
    x, y, h = p.pose()
    assert (x, y, h) == pytest.approx((3.2, 2.0, 0.0), abs=1e-9)
    p.advance(0.0, 0.3, 100)  # 2 s turning left on the spot
    x, y, h = p.pose()
    assert (x, y) == pytest.approx((3.2, 2.0), abs=1e-9)
    assert h == pytest.approx(0.6, abs=1e-9)
    p.advance(0.2, 0.0, 50)
    x, y, _ = p.pose()
    assert (x, y) == pytest.approx((3.2 + 0.2 * math.cos(0.6), 2.0 + 0.2 * math.sin(0.6)), abs=1e-9)
    assert p.collisions == 0


def test_walls_stop_the_robot_and_count_begin_events() -> None:
    p = physics()
    p.advance(0.2, 0.0, 50 * 30)  # 6 m worth of driving towards a wall 3 m away
    x, _, _ = p.pose()
    assert p.collisions == 1  # one contact begin, held
    # Resting against the wall; pushing into it sinks the body in by less than 1 cm.
    assert 6.0 - WALL_RADIUS_M - 0.18 <= x <= 6.0 - WALL_RADIUS_M - 0.18 + 0.01


def test_forward_controller_collides(constant_controller: Callable[[int], Controller]) -> None:
    world = builtin_world("simple_room")
    r = simulate(world, paper_robot(), constant_controller(FORWARD), impl="const", seed=0, max_time_s=40.0)
    assert r.collisions > 0
    assert not r.lap_completed
    assert r.min_clearance_m < 0.01


@pytest.mark.parametrize("action", [LEFT, RIGHT])
def test_turning_in_place_never_collides(constant_controller: Callable[[int], Controller], action: int) -> None:
    world = builtin_world("simple_room")
    r = simulate(world, paper_robot(), constant_controller(action), impl="const", seed=0, max_time_s=40.0)
    assert r.collisions == 0
    assert r.path_length_m == pytest.approx(0.0, abs=1e-6)
    turned = r.pose[-1, 2] - r.pose[0, 2]
    assert r.sim_time_s == 40.0
    assert abs(turned) == pytest.approx(0.3 * 39.9, rel=1e-6)  # last logged scan at 39.9 s
    assert np.sign(turned) == (1 if action == LEFT else -1)

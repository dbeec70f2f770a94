"""The compiled per-scan paths equal the Python ones they replace, bit for bit: the physics hold
(physics_hold.c) and a native target's one-call tick (codegen/c/native_tick.c)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.sim.conftest import paper_spec
from wallspec.sim.controllers import controller
from wallspec.sim.lidar import scan_angles
from wallspec.sim.physics import PhysicsWorld
from wallspec.sim.robot import composed_tick
from wallspec.sim.world import WALL_RADIUS_M, parse_world

ROOM = parse_world("name: box\nwalls:\n  - [[0, 0], [3, 0], [3, 2], [0, 2]]\nstart: {x: 1.5, y: 1, heading_deg: 10}\n")

speeds = st.sampled_from([0.0, 0.2, -0.1]) | st.floats(-0.3, 0.3, allow_nan=False)
turns = st.sampled_from([0.0, 0.3, -0.3]) | st.floats(-0.5, 0.5, allow_nan=False)
holds = st.lists(st.tuples(speeds, turns, st.integers(1, 12)), min_size=1, max_size=40)


def physics(*, compiled: bool) -> PhysicsWorld:
    s = ROOM.start
    return PhysicsWorld(ROOM.wall_segments(), WALL_RADIUS_M, 0.18, (s.x, s.y, s.heading_rad), 50.0, compiled=compiled)


def test_the_hold_loop_is_compiled_here() -> None:
    assert physics(compiled=True).compiled and not physics(compiled=False).compiled


@settings(max_examples=60, deadline=None)
@given(holds)
def test_compiled_hold_equals_the_python_hold(commands: list[tuple[float, float, int]]) -> None:
    fast, slow = physics(compiled=True), physics(compiled=False)
    for v, omega, n in [(0.25, 0.0, 400), *commands]:  # the first hold drives into the wall
        fast.advance(v, omega, n)
        slow.advance(v, omega, n)
        assert fast.pose() == slow.pose()
        assert fast.collisions == slow.collisions
    assert fast.steps == slow.steps
    assert fast.collisions >= 1  # the contact callback fires from inside the compiled loop


# Readings that hit every branch of the range code: garbage, the rounding edge of a
# millimetre, the threshold, and the no-return end.
special = st.sampled_from(
    [0.0, -1.0, math.nan, math.inf, -math.inf, 0.0004, 0.0005, 0.0015, 0.6995, 0.7, 0.7005, 65.5344, 65.5345, 70.0]
)
readings = special | st.floats(0.0, 12.0, allow_nan=False)
scans = st.lists(st.lists(readings, min_size=360, max_size=360), min_size=1, max_size=6)


@pytest.mark.parametrize("impl", ["c", "rust"])
@settings(max_examples=40, deadline=None)
@given(scans)
def test_native_tick_equals_perceive_step_and_command(impl: str, sequence: list[list[float]]) -> None:
    one_call, three_calls = controller(impl, paper_spec()), controller(impl, paper_spec())
    composed = composed_tick(three_calls)
    angle_min, increment = scan_angles(360)
    for ranges in sequence:
        scan = np.asarray(ranges, dtype=np.float64)
        assert one_call.tick(scan, angle_min, increment) == composed(scan, angle_min, increment)
        assert (one_call.k1, one_call.fx) == (three_calls.k1, three_calls.fx)

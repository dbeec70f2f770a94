"""The collision guard in the closed loop: a purpose-built world (tests/fixtures/worlds/
side_vertex.yaml) where a triangle's tip lies beside the path, outside the front sector. The
paper's rules drive on into it without the guard; with the guard the body keeps its margin."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.conftest import PAPER, ROOT
from wallspec.sim.controllers import controller, robot_from_spec
from wallspec.sim.geometry import FloatArray
from wallspec.sim.run import simulate
from wallspec.sim.world import builtin_world, load_world
from wallspec.spec import load

WORLD = ROOT / "tests" / "fixtures" / "worlds" / "side_vertex.yaml"


def _spec(tmp_path: Path, guard: bool) -> Path:
    path = tmp_path / f"guard_{'on' if guard else 'off'}.yaml"
    text = PAPER.read_text(encoding="utf-8")
    path.write_text(text + ("" if guard else "\nsafety:\n  guard: false\n"), encoding="utf-8")
    return path


def _tip_bearing_deg(start: tuple[float, float, float], tip: tuple[float, float]) -> float:
    x, y, heading = start
    return float(np.degrees(np.arctan2(tip[1] - y, tip[0] - x)) - heading)


def test_the_tip_lies_outside_the_front_sector_and_beside_the_path() -> None:
    world = load_world(WORLD)
    spec = load(PAPER)
    tip = (1.8865, 2.2228)
    start = (world.start.x, world.start.y, world.start.heading_deg)
    front = next(s for s in spec.sensors if s.name == "front")
    bearing = _tip_bearing_deg(start, tip)
    assert not front.contains(bearing)  # the front sector cannot see it
    lateral = np.hypot(tip[0] - start[0], tip[1] - start[1]) * np.sin(np.radians(bearing))
    assert lateral < 0.18  # closer to the path than the body's radius


@pytest.mark.parametrize("impl", ["c", "python"])
def test_the_side_vertex_collides_without_the_guard_and_not_with_it(tmp_path: Path, impl: str) -> None:
    world = load_world(WORLD)
    results = {}
    for guard in (False, True):
        spec = load(_spec(tmp_path, guard))
        ctl = controller(impl, spec, build=tmp_path / "build")
        results[guard] = simulate(world, robot_from_spec(spec), ctl, impl=impl, seed=0, max_time_s=20.0)
    assert results[False].collisions > 0
    assert results[True].collisions == 0
    assert results[True].guard_scans > 0 and results[False].guard_scans == 0  # the run says it leant on the guard
    assert results[False].min_clearance_m <= 0.0 < results[True].min_clearance_m
    # the guard slows forward, it does not stall the robot: it still moves off
    assert results[True].path_length_m > 0.5


def test_the_guard_does_not_fire_where_the_rules_keep_clear(tmp_path: Path) -> None:
    spec = load(PAPER)
    result = simulate(
        builtin_world("simple_room"), robot_from_spec(spec), controller("c", spec, build=tmp_path / "build"),
        impl="c", seed=0, max_time_s=60.0,
    )
    assert result.collisions == 0 and result.path_length_m > 5.0
    assert result.guard_scans == 0


class _Scripted:
    """A controller that issues a given (action, v m/s) per scan, omega 0."""

    def __init__(self, script: list[tuple[int, float]]) -> None:
        self.script = iter(script)
        self.v = 0.0

    def perceive(self, ranges_m: FloatArray, angle_min: float, angle_increment: float) -> tuple[int, ...]:
        return (1,)

    def step(self, k: int) -> int:
        action, self.v = next(self.script)
        return action

    def command(self, action: int, percept: tuple[int, ...]) -> tuple[float, float]:
        return self.v, 0.0


# The paper's actions: forward (code 0) at 0.2 m/s; right, left and stop (-1, -2, 1) stand.
_SCAN = st.one_of(
    st.tuples(st.just(0), st.sampled_from([0.2, 0.0, 0.001, 0.1, 0.199])),  # forward, at full or lowered speed
    st.tuples(st.sampled_from([-1, -2, 1]), st.just(0.0)),
)


@settings(max_examples=25, deadline=None)
@given(st.lists(_SCAN, min_size=20, max_size=20))
def test_guard_scans_count_the_forward_commands_below_the_declared_speed(script: list[tuple[int, float]]) -> None:
    spec = load(PAPER)
    forward = next(a for a in spec.actions if a.code == 0)
    assert forward.v_mps == 0.2  # the script's full speed
    result = simulate(
        builtin_world("simple_room"), robot_from_spec(spec), _Scripted(script), impl="scripted", seed=0,
        max_time_s=2.0,  # 20 scans at 10 Hz
    )
    assert result.scans == len(script)
    assert result.guard_scans == sum(action == 0 and v < 0.2 for action, v in script)

"""The closed loop: pipeline order, timing, determinism, results, and full laps."""

from __future__ import annotations

import hashlib
from collections.abc import Callable

import numpy as np
import pytest

from tests.sim.conftest import lapping_worlds, paper_robot
from wallspec.sim.geometry import FloatArray
from wallspec.sim.lidar import LidarConfig
from wallspec.sim.robot import Controller, Percept, RobotConfig
from wallspec.sim.run import RunResult, SimConfig, actions_digest, simulate
from wallspec.sim.world import builtin_world


class Recorder:
    def __init__(self, inner: Controller) -> None:
        self.inner = inner
        self.calls: list[str] = []
        self.scans: list[int] = []

    def perceive(self, ranges_m: FloatArray, angle_min: float, angle_increment: float) -> Percept:
        self.calls.append("perceive")
        self.scans.append(len(ranges_m))
        return self.inner.perceive(ranges_m, angle_min, angle_increment)

    def step(self, k: int) -> int:
        self.calls.append("step")
        return self.inner.step(k)

    def command(self, action: int, percept: Percept) -> tuple[float, float]:
        self.calls.append("command")
        return self.inner.command(action, percept)


def test_pipeline_once_per_scan(rule_controller: Callable[[], Controller]) -> None:
    rec = Recorder(rule_controller())
    r = simulate(builtin_world("simple_room"), paper_robot(), rec, impl="rec", seed=1, max_time_s=10.0)
    assert rec.calls == ["perceive", "step", "command"] * 100  # 10 Hz for 10 s
    assert rec.scans == [360] * 100
    assert r.scans == 100 and len(r.k) == len(r.action) == len(r.t) == 100
    assert r.steps == 500  # 50 Hz physics, the action held for 5 steps per scan
    assert r.sim_time_s == pytest.approx(10.0)
    assert np.allclose(np.diff(r.t), 0.1)
    assert r.k1[0] == 1 and np.array_equal(r.k1[1:], r.k[:-1])


def test_physics_rate_is_configurable(rule_controller: Callable[[], Controller]) -> None:
    cfg = SimConfig(physics_hz=100.0)
    r = simulate(
        builtin_world("simple_room"), paper_robot(), rule_controller(), impl="x", seed=1, max_time_s=5.0, config=cfg
    )
    assert r.steps == 500
    with pytest.raises(ValueError, match="at least 50"):
        SimConfig(physics_hz=20.0)
    with pytest.raises(ValueError, match="multiple"):
        SimConfig(physics_hz=55.0)


def test_same_seed_same_actions(rule_controller: Callable[[], Controller]) -> None:
    world = builtin_world("complex_room")

    def run(seed: int) -> RunResult:
        return simulate(world, paper_robot(), rule_controller(), impl="py", seed=seed, max_time_s=60.0)

    a, b, c = run(5), run(5), run(6)
    assert a.actions_sha256 == b.actions_sha256
    assert np.array_equal(a.pose, b.pose)
    assert a.summary()["actions_sha256"] == b.summary()["actions_sha256"]
    # Another seed draws other lidar noise: the poses differ even if the actions agree.
    assert not np.array_equal(a.pose, c.pose)


def test_noise_free_runs_are_seed_independent(rule_controller: Callable[[], Controller]) -> None:
    cfg = SimConfig(lidar=LidarConfig(noise_std_m=0.0, dropout=0.0))
    world = builtin_world("simple_room")
    a = simulate(world, paper_robot(), rule_controller(), impl="py", seed=1, max_time_s=30.0, config=cfg)
    b = simulate(world, paper_robot(), rule_controller(), impl="py", seed=2, max_time_s=30.0, config=cfg)
    assert a.actions_sha256 == b.actions_sha256


def test_run_on_past_the_lap(rule_controller: Callable[[], Controller]) -> None:
    world = builtin_world("simple_room")
    cfg = SimConfig(stop_at_lap=False)
    r = simulate(world, paper_robot(), rule_controller(), impl="py", seed=1, max_time_s=200.0, config=cfg)
    stopped = simulate(world, paper_robot(), rule_controller(), impl="py", seed=1, max_time_s=200.0)
    assert r.sim_time_s == pytest.approx(200.0)
    assert r.lap_index == stopped.lap_index and r.lap_time_s == stopped.lap_time_s
    assert r.lap_completed


def test_actions_digest() -> None:
    codes = [0, -1, -2, 1, 0]
    assert actions_digest(codes) == hashlib.sha256(bytes([0, 255, 254, 1, 0])).hexdigest()


def test_progress_is_reported(rule_controller: Callable[[], Controller]) -> None:
    seen: list[tuple[float, float]] = []
    simulate(
        builtin_world("simple_room"),
        paper_robot(),
        rule_controller(),
        impl="x",
        seed=0,
        max_time_s=30.0,
        progress=lambda t, m: seen.append((t, m)),
    )
    assert seen[0] == pytest.approx((10.0, 30.0))
    assert seen[-1] == pytest.approx((30.0, 30.0))


def test_summary_is_scalar() -> None:
    keys = set(RunResult.__dataclass_fields__)
    required = {
        "world",
        "impl",
        "lap_completed",
        "paper_lap_completed",
        "lap_time_s",
        "collisions",
        "path_length_m",
        "min_clearance_m",
        "wall_coverage",
        "repeated_path",
        "sim_time_s",
        "wall_time_s",
        "real_time_factor",
        "steps",
        "actions_sha256",
        "time_physics_s",
        "time_lidar_s",
        "time_controller_s",
        "t",
        "pose",
        "k",
        "k1",
        "action",
    }
    assert required <= keys


@pytest.mark.sim_lap
@pytest.mark.parametrize("name", lapping_worlds())
def test_stand_in_laps_each_builtin_world(rule_controller: Callable[[], Controller], name: str) -> None:
    world = builtin_world(name)
    robot: RobotConfig = paper_robot()
    r = simulate(world, robot, rule_controller(), impl="stand-in", seed=1, max_time_s=600.0)
    assert r.lap_completed, r.summary()
    assert r.collisions == 0
    assert r.paper_lap_completed
    assert r.lap_time_s is not None and r.lap_time_s == pytest.approx(r.sim_time_s)
    assert r.min_clearance_m > 0.1
    summary = r.summary()
    assert summary["world"] == name and summary["impl"] == "stand-in"
    if name == "central_wall":
        assert r.pose[-1, 2] - r.pose[0, 2] > 0  # counter-clockwise, as in the paper
    else:
        assert r.pose[-1, 2] - r.pose[0, 2] < 0  # clockwise

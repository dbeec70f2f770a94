"""The built-in wall follower (sim.follower): the baseline beside the rule base."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tests.conftest import run_cli
from tests.sim.conftest import paper_robot, paper_spec
from wallspec.sim.follower import FOLLOW, TURN, WallFollower, follower_from_spec
from wallspec.sim.lidar import scan_angles
from wallspec.sim.run import simulate
from wallspec.sim.world import builtin_world, builtin_world_names


@pytest.mark.parametrize("name", builtin_world_names())
def test_the_follower_laps_every_builtin_world_without_a_collision(name: str) -> None:
    spec = paper_spec()
    r = simulate(
        builtin_world(name), paper_robot(), WallFollower(follower_from_spec(spec)), impl="follower", seed=0,
        max_time_s=900.0,
    )
    assert r.lap_completed and r.collisions == 0 and r.lap_coverage >= 0.9, name


def test_the_follower_keeps_the_specs_limits() -> None:
    spec = paper_spec()
    cfg = follower_from_spec(spec)
    assert spec.motion is not None
    assert cfg.follow_distance_m == spec.motion.follow_distance_m
    assert cfg.omega_max_radps == spec.motion.omega_max_radps
    assert cfg.speed_mps == max(a.v_mps for a in spec.actions)
    rng = np.random.default_rng(0)
    angle_min, inc = scan_angles(360)
    follower = WallFollower(cfg)
    for _ in range(500):
        scan = rng.uniform(0.05, 4.0, 360)
        scan[rng.random(360) < 0.05] = np.nan
        k, action, v, omega = follower.tick(scan, angle_min, inc)
        assert k == 0
        assert action in (FOLLOW, TURN) and 0.0 <= v <= cfg.speed_mps and abs(omega) <= cfg.omega_max_radps + 1e-12


def test_the_follower_turns_in_place_when_the_way_ahead_is_blocked() -> None:
    cfg = follower_from_spec(paper_spec())
    angle_min, inc = scan_angles(360)
    scan = np.full(360, np.inf)
    scan[80:100] = cfg.follow_distance_m  # a wall on the left
    scan[355:] = scan[:6] = 0.3  # and one just ahead
    _, action, v, omega = WallFollower(cfg).tick(scan, angle_min, inc)
    assert action == TURN and v == 0.0 and omega < 0.0  # away from the followed (left) wall


def test_sim_runs_the_follower_by_name() -> None:
    result = run_cli("sim", "--world", "simple_room", "--impl", "follower", "--json")
    assert result.returncode == 0, result.stderr
    (run,) = json.loads(result.stdout)["runs"]
    assert run["impl"] == "follower" and run["lap_completed"] and run["collisions"] == 0

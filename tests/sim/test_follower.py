"""The built-in wall follower (sim.follower): the baseline beside the rule base."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tests.conftest import run_cli
from tests.sim.conftest import paper_robot, paper_spec
from tests.sim.test_oracle import dead_end, obstacle_off_the_wall
from wallspec.sim.follower import FOLLOW, TURN, WAYS_RAD, WallFollower, follower_from_spec, way_clearance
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
    bearing = angle_min + inc * np.arange(360)
    with np.errstate(divide="ignore"):
        to_wall = cfg.follow_distance_m / np.sin(bearing)  # a straight wall on the left, at d
    scan = np.where((to_wall > 0.0) & (to_wall < 10.0), to_wall, np.inf)
    scan[355:] = scan[:6] = 0.3  # and one just ahead
    _, action, v, omega = WallFollower(cfg).tick(scan, angle_min, inc)
    assert action == TURN and v == 0.0 and omega < 0.0  # away from the followed (left) wall


def test_sim_runs_the_follower_by_name() -> None:
    result = run_cli("sim", "--world", "simple_room", "--impl", "follower", "--json")
    assert result.returncode == 0, result.stderr
    (run,) = json.loads(result.stdout)["runs"]
    assert run["impl"] == "follower" and run["lap_completed"] and run["collisions"] == 0


def test_way_clearance_is_the_disc_that_fits_along_each_heading() -> None:
    straight = int(np.argmin(np.abs(WAYS_RAD)))
    # One return 1 m ahead and 0.3 m to the left: a disc going 2 m straight ahead passes it
    # 0.3 m off; going 0.5 m it stops 0.5 m short, hypot(0.5, 0.3) from it.
    x, y = np.array([1.0]), np.array([0.3])
    assert way_clearance(x, y, 2.0)[straight] == pytest.approx(0.3)
    assert way_clearance(x, y, 0.5)[straight] == pytest.approx(np.hypot(0.5, 0.3))
    # Behind the robot for a heading: no obstacle that way.
    assert way_clearance(np.array([-1.0]), np.array([0.0]), 2.0)[straight] == np.inf


def test_the_follower_enters_a_dead_end_narrower_than_twice_its_distance_and_laps() -> None:
    """The corridor (1.0 m) is closed to a robot keeping 0.7 m; the follower centres up it,
    turns at its end and laps, which the follower that only kept its distance did not."""
    spec = paper_spec()
    r = simulate(dead_end(1.0, depth=2.5), paper_robot(), WallFollower(follower_from_spec(spec)),
                 impl="follower", seed=0, max_time_s=600.0)
    inside = r.pose[r.pose[:, 1] > 8.3]
    assert len(inside) and inside[:, 1].max() > 8.0 + 2.5 - 0.6  # to its end
    assert np.abs(inside[:, 0] - 5.5).max() < 0.3  # near its middle
    assert r.lap_completed and r.collisions == 0


def test_the_follower_passes_between_the_wall_and_an_obstacle_near_it() -> None:
    spec = paper_spec()
    r = simulate(obstacle_off_the_wall(1.0), paper_robot(), WallFollower(follower_from_spec(spec)),
                 impl="follower", seed=0, max_time_s=600.0)
    behind = r.pose[(r.pose[:, 0] > 4.5) & (r.pose[:, 0] < 6.5) & (r.pose[:, 1] > 7.0)]
    assert len(behind) and r.lap_completed and r.collisions == 0

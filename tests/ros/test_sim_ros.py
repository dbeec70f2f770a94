"""`wallspec sim --ros` against `wallspec ros` in another process, over real DDS."""

from __future__ import annotations

import json

from tests.conftest import run_cli
from tests.support.ros_graph import wallspec_process


def test_a_lockstep_lap_over_dds_is_the_in_process_lap(ros_env: dict[str, str]) -> None:
    in_process = run_cli("sim", "--world", "simple_room", "--impl", "c", "--json")
    assert in_process.returncode == 0, in_process.stderr
    expected = json.loads(in_process.stdout)["runs"][0]
    with wallspec_process(ros_env, "ros", "--impl", "c", "--ros-args", "-p", "use_sim_time:=true") as node, \
            wallspec_process(ros_env, "sim", "--ros", "--world", "simple_room", "--json") as sim:
        stdout, stderr = sim.communicate(timeout=300)
        assert node.poll() is None, "the node left before the lap ended"
    assert sim.returncode == 0, stderr
    run = json.loads(stdout)["runs"][0]
    assert run["lap_completed"] and run["collisions"] == 0
    assert run["actions_sha256"] == expected["actions_sha256"]
    assert (run["scans"], run["lap_time_s"], run["wall_coverage"]) == (
        expected["scans"], expected["lap_time_s"], expected["wall_coverage"])


def test_real_time_mode_drives_the_robot_from_the_node(ros_env: dict[str, str]) -> None:
    with wallspec_process(ros_env, "ros", "--impl", "c") as node, \
            wallspec_process(ros_env, "sim", "--ros", "--real-time", "--world", "simple_room", "--max-time", "3",
                             "--json") as sim:
        stdout, stderr = sim.communicate(timeout=120)
        assert node.poll() is None
    assert sim.returncode == 1, stderr  # no lap in 3 s
    run = json.loads(stdout)["runs"][0]
    assert run["scans"] == 30
    assert run["path_length_m"] > 0.1  # the node's commands moved it
    assert run["real_time_factor"] < 1.5  # paced by the wall clock: never ahead of it

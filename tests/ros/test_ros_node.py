"""`wallspec ros` on real DDS: against `wallspec replay`, the watchdog, bad scans and SIGTERM."""

from __future__ import annotations

import json
import math
import signal
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tests.conftest import PAPER, run_cli
from tests.support.bags import write_scan_bag
from tests.support.ros_graph import Probe, wallspec_process
from wallspec.ros.graph import GraphError, domain_id_or_raise
from wallspec.ros.node import Throttle
from wallspec.sim.controllers import controller, robot_from_spec
from wallspec.sim.rosbag_io import Scan
from wallspec.sim.run import ScanSample, simulate
from wallspec.sim.world import builtin_world
from wallspec.spec import load


def recorded_scans() -> list[Scan]:
    """Scans of a simulated run (noise and dropouts included), then the same scans described
    from -180 degrees, then at twice the beams: the geometry changes twice mid-stream."""
    spec = load(PAPER)
    samples: list[ScanSample] = []
    simulate(builtin_world("simple_room"), robot_from_spec(spec), controller("c", spec), impl="c", seed=3,
             max_time_s=60.0, on_scan=samples.append)
    samples = samples[::10]  # 60 scans from along the walls and round the corners
    step = 2 * math.pi / 360
    first = [Scan(s.t_s, s.ranges, 0.0, step) for s in samples[:20]]
    turned = [Scan(s.t_s, np.roll(s.ranges, 180), -math.pi, step) for s in samples[20:40]]
    doubled = [Scan(s.t_s, np.repeat(s.ranges, 2), 0.0, step / 2) for s in samples[40:]]
    return [Scan(s.t_s, s.ranges.astype(np.float32).astype(np.float64), s.angle_min, s.angle_increment)
            for s in first + turned + doubled]


def test_the_nodes_twists_are_what_replay_computes_from_the_same_scans(ros_env: dict[str, str],
                                                                        tmp_path: Path) -> None:
    scans = recorded_scans()
    code = run_cli("replay", str(write_scan_bag(tmp_path / "bag", scans)), "--impl", "c", "--out",
                   str(tmp_path / "replay"), "--json")
    assert code.returncode == 0, code.stderr
    offline = json.loads((tmp_path / "replay" / "replay.json").read_text())["per_scan"]
    with wallspec_process(ros_env, "ros", str(PAPER), "--impl", "c") as node:
        probe = Probe(ros_env)
        try:
            probe.wait_for_node()
            live = [probe.ask(s) for s in scans]
            assert probe.spin_until(lambda: len(probe.decisions) == len(scans), 10.0)
        finally:
            probe.close()
        assert node.poll() is None
    assert len(offline) == len(scans)
    assert live == [(row["v_mps"], row["omega_radps"]) for row in offline]
    fields = ("scan", "k", "k1", "fx", "action", "action_name", "v_mps", "omega_radps")
    assert [{f: d[f] for f in fields} for d in probe.decisions] == [{f: r[f] for f in fields} for r in offline]
    assert len({d["action"] for d in probe.decisions}) > 1  # the run turns as well as drives


def test_the_watchdog_stops_the_robot_when_the_scans_stop(ros_env: dict[str, str]) -> None:
    scans = recorded_scans()[:5]
    with wallspec_process(ros_env, "ros", "--impl", "c", "--watchdog", "0.4") as node:
        probe = Probe(ros_env)
        try:
            probe.wait_for_node()
            answers = [probe.ask(s) for s in scans]
            last_scan = time.monotonic()
            assert probe.spin_until(lambda: len(probe.commands) > len(scans), 10.0), "no zero Twist"
            at, v, omega = probe.commands[len(scans)]
        finally:
            probe.close()
        node.terminate()
        _, stderr = node.communicate(timeout=30)
    assert any(a != (0.0, 0.0) for a in answers)  # the scans moved the robot
    assert (v, omega) == (0.0, 0.0)
    assert at - last_scan >= 0.4  # not before the watchdog time
    assert "no scan on /scan for" in stderr


def test_bad_scans_get_a_zero_twist_and_sigterm_a_last_one(ros_env: dict[str, str]) -> None:
    good = recorded_scans()[30]
    bad: dict[str, tuple[Scan, list[float] | None]] = {
        "no ranges": (Scan(1.0, np.zeros(0), 0.0, 0.0175), []),
        "angle_increment is nan": (Scan(1.1, good.ranges, 0.0, math.nan), None),
        "70000 ranges": (Scan(1.2, np.ones(70000), 0.0, 1e-4), None),
        "angle_min is inf": (Scan(1.3, good.ranges, math.inf, 0.0175), None),
    }
    with wallspec_process(ros_env, "ros", "--impl", "c", "--stamped") as node:
        probe = Probe(ros_env, stamped=True)
        try:
            probe.wait_for_node()
            moving = probe.ask(good)
            zeros = [probe.ask(scan, ranges) for scan, ranges in bad.values()]
            zeros += [probe.ask(*bad["no ranges"]) for _ in range(3)]  # within the log period: no new line
            again = probe.ask(good)
            n = len(probe.commands)
            node.send_signal(signal.SIGTERM)
            assert probe.spin_until(lambda: len(probe.commands) > n, 10.0), "no zero Twist on SIGTERM"
            last = probe.commands[-1][1:]
        finally:
            probe.close()
        _, stderr = node.communicate(timeout=30)
    assert moving != (0.0, 0.0) and again != (0.0, 0.0)  # a bad scan does not stop the node
    assert zeros == [(0.0, 0.0)] * (len(bad) + 3)
    assert last == (0.0, 0.0)
    assert probe.stamps[: 1 + len(bad)] == pytest.approx([good.t_s, *[s.t_s for s, _ in bad.values()]])
    assert node.returncode == 0
    assert "Traceback" not in stderr
    for problem in bad:
        assert sum(problem in line for line in stderr.splitlines()) == 1, (problem, stderr)
    assert "zero Twist sent on /cmd_vel; 1 subscriber matched" in stderr


@pytest.mark.parametrize(("args", "said"), [
    (["--ros-args", "-p", "impl:=fortran"], "parameter impl 'fortran': no such implementation"),
    (["--ros-args", "-p", "watchdog_s:=1"], "give it a float, as in -p watchdog_s:=0.5"),
    (["--ros-args", "-p", "foo"], "cannot join the ROS 2 graph"),
    (["--scan", "bad%topic"], "give a ROS topic name"),
    (["--scan", "/scan", "--cmd", "/scan"], "scan_topic and cmd_topic are both /scan"),
    (["--ros-args", "-r", "/wallspec/decision:=/scan"], "cannot open the node's topics"),
    (["--ros-args", "--garbage"], "cannot join the ROS 2 graph: unknown ROS arguments ['--garbage'] — "),
])
def test_bad_settings_are_one_line_and_exit_2(ros_env: dict[str, str], args: list[str], said: str) -> None:
    with wallspec_process(ros_env, "ros", *args) as node:
        _, stderr = node.communicate(timeout=60)
    assert node.returncode == 2
    assert said in stderr and "Traceback" not in stderr
    ours = [line for line in stderr.strip().splitlines() if not line.startswith("[ERROR] ")]  # rcl logs its own
    assert len(ours) == 1, stderr


@pytest.mark.parametrize("domain", ["999", "233", "-1", "seven"])
def test_a_domain_id_fast_dds_cannot_use_is_refused(ros_env: dict[str, str], domain: str) -> None:
    with wallspec_process({**ros_env, "ROS_DOMAIN_ID": domain}, "ros") as node:
        _, stderr = node.communicate(timeout=60)
    assert node.returncode == 2 and "Traceback" not in stderr
    assert stderr.strip() == (
        f"ROS_DOMAIN_ID={domain}: not a domain Fast DDS can use — set a whole number from 0 to 232 (the same for "
        "every node that should see this one), or unset it for 0"
    )


@given(st.integers(-10**6, 10**6))
def test_a_domain_id_is_accepted_exactly_from_0_to_232(domain: int) -> None:
    if 0 <= domain <= 232:
        domain_id_or_raise(str(domain))
    else:
        with pytest.raises(GraphError, match=rf"^ROS_DOMAIN_ID={domain}: not a domain Fast DDS can use — "):
            domain_id_or_raise(str(domain))


def test_bad_scan_lines_are_one_per_kind_per_period_with_a_count() -> None:
    throttle = Throttle(5.0)
    said = [throttle.passes(kind, t) for kind, t in [
        ("no ranges", 0.0), ("no ranges", 1.0), ("angle_min", 1.5), ("no ranges", 4.9), ("no ranges", 5.0),
        ("no ranges", 6.0), ("angle_min", 7.0), ("no ranges", 20.0),
    ]]
    assert said == [0, None, 0, None, 2, None, 0, 1]

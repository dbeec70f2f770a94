"""The test process on a ROS 2 graph: a fresh ROS_DOMAIN_ID per test, discovery on localhost
only, and a probe node that publishes scans and collects what answers them."""

from __future__ import annotations

import fcntl
import os
import random
import subprocess
import tempfile
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import rclpy
from geometry_msgs.msg import Twist, TwistStamped
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import LaserScan
from std_msgs.msg import String

from tests.conftest import ROOT, WALLSPEC
from wallspec.ros.graph import COMMAND_QOS, SCAN_QOS, command_of, stamp
from wallspec.sim.rosbag_io import Scan

DOMAINS = range(1, 101)
LOCKS = Path(tempfile.gettempdir()) / "wallspec-ros-domains"


@contextmanager
def fresh_domain() -> Iterator[dict[str, str]]:
    """An environment on a ROS domain no other test on this machine holds, localhost only."""
    LOCKS.mkdir(exist_ok=True)
    for domain in random.sample(DOMAINS, len(DOMAINS)):
        with (LOCKS / f"{domain}.lock").open("w") as lock:
            try:
                fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                continue
            yield {**os.environ, "ROS_DOMAIN_ID": str(domain), "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}
            return
    raise RuntimeError("every test ROS domain is taken")


@contextmanager
def wallspec_process(env: dict[str, str], *args: str) -> Iterator[subprocess.Popen[str]]:
    """``wallspec ARGS`` in its own process, stopped with SIGTERM at the end."""
    proc = subprocess.Popen([*WALLSPEC, *args], cwd=ROOT, env=env, text=True, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    try:
        yield proc
    finally:
        if proc.poll() is None:
            proc.terminate()
        proc.communicate(timeout=30)


class Probe:
    """The test's node: LaserScans out on /scan, Twists (or TwistStamped) and decisions in."""

    def __init__(self, env: dict[str, str], stamped: bool = False) -> None:
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = env["ROS_AUTOMATIC_DISCOVERY_RANGE"]  # rcl reads it at init
        self.context = Context()
        rclpy.init(context=self.context, domain_id=int(env["ROS_DOMAIN_ID"]),
                   signal_handler_options=SignalHandlerOptions.NO)
        self.node = Node("probe", context=self.context)
        self.commands: list[tuple[float, float, float]] = []  # (monotonic receipt time, v, omega)
        self.stamps: list[float] = []
        self.decisions: list[dict[str, Any]] = []
        self._scans = self.node.create_publisher(LaserScan, "/scan", SCAN_QOS)
        self.node.create_subscription(TwistStamped if stamped else Twist, "/cmd_vel", self._on_command, COMMAND_QOS)
        self.node.create_subscription(String, "/wallspec/decision", self._on_decision, COMMAND_QOS)
        self._executor = SingleThreadedExecutor(context=self.context)
        self._executor.add_node(self.node)

    def _on_command(self, msg: Twist | TwistStamped) -> None:
        self.commands.append((time.monotonic(), *command_of(msg)))
        if isinstance(msg, TwistStamped):
            self.stamps.append(msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9)

    def _on_decision(self, msg: String) -> None:
        import json

        self.decisions.append(json.loads(msg.data))

    def spin_until(self, done: Callable[[], bool], timeout_s: float) -> bool:
        deadline = time.monotonic() + timeout_s
        while not done():
            if time.monotonic() > deadline:
                return False
            self._executor.spin_once(timeout_sec=0.05)
        return True

    def wait_for_node(self, timeout_s: float = 60.0) -> None:
        """Until the node subscribes to /scan and publishes /cmd_vel, and discovery settled."""
        assert self.spin_until(
            lambda: self._scans.get_subscription_count() > 0 and self.node.count_publishers("/cmd_vel") > 0,
            timeout_s,
        ), "wallspec ros did not appear on the graph"
        self.spin_until(lambda: False, 0.5)

    def publish(self, scan: Scan, ranges: Any = None) -> None:
        msg = LaserScan()
        msg.header.stamp = stamp(scan.t_s)
        msg.header.frame_id = "base_link"
        msg.angle_min = scan.angle_min
        msg.angle_increment = scan.angle_increment
        msg.range_max = 10.0
        msg.ranges = scan.ranges.astype("float32").tolist() if ranges is None else ranges
        self._scans.publish(msg)

    def ask(self, scan: Scan, ranges: Any = None, timeout_s: float = 10.0) -> tuple[float, float]:
        """Publish a scan (``ranges`` as given, if given) and wait for the command that answers it."""
        before = len(self.commands)
        self.publish(scan, ranges)
        assert self.spin_until(lambda: len(self.commands) > before, timeout_s), f"no answer to the scan at {scan.t_s}"
        _, v, omega = self.commands[-1]
        return v, omega

    def close(self) -> None:
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)

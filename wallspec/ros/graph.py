"""Joining the ROS 2 graph, and what the node and the simulated robot share on it.

rclpy is initialised without its own signal handlers: the node publishes a zero Twist on
SIGINT and SIGTERM before it leaves, which rclpy's handler (it shuts the context down at once)
would prevent. Discovery follows the environment, as for any ROS 2 process: ROS_DOMAIN_ID and
ROS_AUTOMATIC_DISCOVERY_RANGE (Kilted's rcl reads it and Fast DDS then discovers over
localhost unicast only; ROS_LOCALHOST_ONLY is no longer read).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import Any

import rclpy
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Twist, TwistStamped
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from rclpy.signals import SignalHandlerOptions

from wallspec.spec.errors import Refusal

#: Lidar drivers publish best effort; a reliable subscriber would never match them.
SCAN_QOS = qos_profile_sensor_data
#: Commands are few and each matters (the zero Twist above all).
COMMAND_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
#: The highest ROS_DOMAIN_ID whose Fast DDS ports (7400 + 250 x id + offsets) stay below 65536.
MAX_DOMAIN_ID = 232
#: What is published once (the walls): kept for a viewer that joins later.
LATCHED_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)


class GraphError(Refusal):
    """rclpy refused to start (bad ``--ros-args``, a bad ROS_DOMAIN_ID); one line, what and fix."""


def domain_id_or_raise(text: str) -> None:
    """Refuse a ROS_DOMAIN_ID Fast DDS cannot open ports for: rcl takes any number, but with the
    default port mapping (7400 + 250 x domain + offsets) domains above 232 pass port 65535, and
    the node would start and never be discovered. Unset or empty is rcl's default, 0."""
    if text.strip() == "":
        return
    if not (text.strip().isdigit() and int(text) <= MAX_DOMAIN_ID):
        raise GraphError(
            f"ROS_DOMAIN_ID={text}: not a domain Fast DDS can use",
            f"set a whole number from 0 to {MAX_DOMAIN_ID} (the same for every node that should see this one), "
            "or unset it for 0",
        )


@contextmanager
def joined(args: Sequence[str] = ()) -> Iterator[None]:
    """rclpy initialised for the block (``args``: a launch file's ``--ros-args ...``)."""
    domain_id_or_raise(os.environ.get("ROS_DOMAIN_ID", ""))
    try:
        rclpy.init(args=["wallspec", *args], signal_handler_options=SignalHandlerOptions.NO)
    except (_rclpy.RCLError, _rclpy.UnknownROSArgsError) as e:
        detail = " ".join(str(e).split(", at ")[0].split())  # rcl appends its source locations
        if isinstance(e, _rclpy.UnknownROSArgsError):  # its text is the bare list
            detail = f"unknown ROS arguments {detail}"
        raise GraphError(
            f"cannot join the ROS 2 graph: {detail}",
            "check the arguments after --ros-args (-p name:=value, -r from:=to) and ROS_DOMAIN_ID "
            f"(a number from 0 to {MAX_DOMAIN_ID})",
        ) from None
    try:
        yield
    finally:
        rclpy.try_shutdown()


def stamp(t_s: float) -> Time:
    sec, nanosec = divmod(round(t_s * 1e9), 1_000_000_000)
    return Time(sec=int(sec), nanosec=int(nanosec))


def seconds(t: Time) -> float:
    return float(t.sec) + float(t.nanosec) * 1e-9


def twist(v_mps: float, omega_radps: float) -> Twist:
    msg = Twist()
    msg.linear.x = float(v_mps)
    msg.angular.z = float(omega_radps)
    return msg


def command_of(msg: Twist | TwistStamped) -> tuple[float, float]:
    """(v m/s, omega rad/s) of a Twist or TwistStamped."""
    body = msg.twist if isinstance(msg, TwistStamped) else msg
    return float(body.linear.x), float(body.angular.z)


def json_text(body: dict[str, Any]) -> str:
    """A decision as one JSON line; a non-finite number is null (JSON has none)."""
    clean = {k: None if isinstance(v, float) and not math.isfinite(v) else v for k, v in body.items()}
    return json.dumps(clean, separators=(",", ":"), allow_nan=False)

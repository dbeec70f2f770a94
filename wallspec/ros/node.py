"""`wallspec ros`: the rule base as a ROS 2 node.

Every ``sensor_msgs/LaserScan`` goes through one implementation's generated perception, step
and command (:class:`wallspec.sim.replay.SectorStepper`, as ``wallspec replay`` runs it), with
the scan's own ``angle_min`` and ``angle_increment``, so a scan geometry that changes
mid-stream is read as it comes. The answer is a ``geometry_msgs/Twist`` (``TwistStamped``,
stamped with the scan's stamp, with ``stamped``) and the decision as JSON on the decision
topic, in the fields of ``replay.json``'s ``per_scan``.

Safety: a scan the rule base cannot read (no ranges, more than :data:`MAX_BEAMS`, a non-finite
angle) is answered with a zero Twist and a log line (one per kind every
:data:`BAD_SCAN_LOG_PERIOD_S`, counting the rest); the watchdog sends a zero Twist once
no scan has come for ``watchdog_s`` (on the node's clock, so simulated time with
``use_sim_time``); SIGINT and SIGTERM send a zero Twist, give it :data:`STOP_FLUSH_S` to reach
the matched subscribers, and leave.
"""

from __future__ import annotations

import math
import signal
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, fields, replace
from itertools import combinations
from types import FrameType
from typing import Any

import numpy as np
from geometry_msgs.msg import Twist, TwistStamped
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.duration import Duration
from rclpy.exceptions import InvalidTopicNameException, ParameterException
from rclpy.executors import SingleThreadedExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node
from sensor_msgs.msg import LaserScan
from std_msgs.msg import String

from wallspec.ros.graph import COMMAND_QOS, SCAN_QOS, joined, json_text, seconds, twist
from wallspec.sim.replay import ReplayError, ScanDecision, ScanStepper
from wallspec.spec.errors import Refusal

#: The most beams a scan may have: the generated C and Rust perception count them in a uint16.
MAX_BEAMS = 0xFFFF
#: Watchdog checks per watchdog time: a stale scan stream is noticed within 1.25 watchdog times.
WATCH_RATE = 4
NODE_NAME = "wallspec"
#: Seconds between two log lines on the same kind of bad scan (a broken driver sends one per scan).
BAD_SCAN_LOG_PERIOD_S = 5.0
#: Seconds the last zero Twist is given to reach matched subscribers before the node goes.
STOP_FLUSH_S = 0.2


class NodeError(Refusal):
    """A setting the node cannot run with."""


@dataclass(frozen=True)
class NodeSettings:
    """The node's options; each is also a ROS parameter of the same name."""

    impl: str
    scan_topic: str = "/scan"
    cmd_topic: str = "/cmd_vel"
    decision_topic: str = "/wallspec/decision"
    stamped: bool = False
    watchdog_s: float = 0.5


DESCRIPTIONS = {
    "impl": "the generated implementation that decides: c, rust, python or reference",
    "scan_topic": "the sensor_msgs/LaserScan topic (subscribed best effort, as lidar drivers publish)",
    "cmd_topic": "the velocity command topic (published reliably)",
    "decision_topic": "each decision as JSON: scan, t_s, k, k1, fx, action, action_name, v_mps, omega_radps",
    "stamped": "publish geometry_msgs/TwistStamped (stamped as its scan) instead of Twist",
    "watchdog_s": "a zero Twist once no scan has arrived for this long, in seconds of the node's clock",
}


def declared(node: Node, defaults: NodeSettings) -> NodeSettings:
    """The settings as the node's parameters hold them: ``defaults`` (the command line), each
    overridden by a launch file's ``-p name:=value``."""
    values: dict[str, Any] = {}
    for f in fields(NodeSettings):
        descriptor = ParameterDescriptor(description=DESCRIPTIONS[f.name], read_only=True)
        try:
            values[f.name] = node.declare_parameter(f.name, getattr(defaults, f.name), descriptor).value
        except ParameterException as e:
            value = getattr(defaults, f.name)
            example = str(value).lower() if isinstance(value, bool) else str(value)
            raise NodeError(
                f"parameter {f.name}: {' '.join(str(e).split())}",
                f"give it a {type(value).__name__}, as in -p {f.name}:={example}",
            ) from None
    settings = replace(defaults, **values)
    if not (math.isfinite(settings.watchdog_s) and settings.watchdog_s > 0):
        raise NodeError(f"watchdog_s {settings.watchdog_s}: not a time", "use a positive number of seconds")
    return settings


def scan_problem(msg: LaserScan) -> tuple[str, str] | None:
    """Why the rule base cannot read this scan, as (kind, the line's words), or None when it can
    (NaN or inf beams are readable: the spec's sensing policy says what they mean)."""
    n = len(msg.ranges)
    if n == 0:
        return "no ranges", "no ranges"
    if n > MAX_BEAMS:
        return "too many ranges", f"{n} ranges, more than the {MAX_BEAMS} the generated perception counts"
    for name in ("angle_min", "angle_increment"):
        value = float(getattr(msg, name))
        if not math.isfinite(value):
            return name, f"{name} is {value}"
    return None


@dataclass
class Throttle:
    """At most one log line per kind of problem per ``period_s`` (as rclpy's throttle), the
    line counting the ones held back since the last."""

    period_s: float
    _last: dict[str, tuple[float, int]] = field(default_factory=dict)  # kind -> (logged at, held back since)

    def passes(self, kind: str, now_s: float) -> int | None:
        """None: hold this one back; else log it, with this many held back before it."""
        at, held = self._last.get(kind, (-math.inf, 0))
        if now_s - at < self.period_s:
            self._last[kind] = (at, held + 1)
            return None
        self._last[kind] = (now_s, 0)
        return held


class RuleBaseNode:
    """The subscriptions, publishers and watchdog of the node around one ``ScanStepper``."""

    def __init__(
        self, node: Node, stepper: ScanStepper, settings: NodeSettings, action_names: Mapping[int, str]
    ) -> None:
        self.node = node
        self.settings = settings
        self.scans = 0  # scans decided
        self._stepper = stepper
        self._names = dict(action_names)
        self._last_scan_ns: int | None = None  # on the node's clock
        self._zeroed = False  # the watchdog sent its zero for this silence
        self._bad_scans = Throttle(BAD_SCAN_LOG_PERIOD_S)
        kind = TwistStamped if settings.stamped else Twist
        topics = {"scan_topic": settings.scan_topic, "cmd_topic": settings.cmd_topic,
                  "decision_topic": settings.decision_topic}
        for (name, topic), (other, same) in combinations(topics.items(), 2):
            if topic == same:
                raise NodeError(f"{name} and {other} are both {topic}: one topic cannot carry two message types",
                                "give each its own topic (--scan, --cmd, --decision)")
        try:
            self._cmd = node.create_publisher(kind, settings.cmd_topic, COMMAND_QOS)
            self._decisions = node.create_publisher(String, settings.decision_topic, COMMAND_QOS)
            node.create_subscription(LaserScan, settings.scan_topic, self.on_scan, SCAN_QOS)
        except InvalidTopicNameException as e:
            raise NodeError(" ".join(str(e).split()), "give a ROS topic name such as /scan") from None
        except _rclpy.RCLError as e:  # e.g. a remapping (-r) that sends two of them to one topic
            detail = " ".join(str(e).split(", at ")[0].split())
            raise NodeError(f"cannot open the node's topics: {detail}", "give each of scan_topic, cmd_topic and "
                            "decision_topic its own topic, remappings included") from None
        node.create_timer(settings.watchdog_s / WATCH_RATE, self._watch)

    def on_scan(self, msg: LaserScan) -> None:
        self._last_scan_ns = self.node.get_clock().now().nanoseconds
        self._zeroed = False
        problem = scan_problem(msg)
        decision: ScanDecision | None = None
        if problem is None:
            ranges = np.asarray(msg.ranges, dtype=np.float64)
            try:
                decision = self._stepper.step(ranges, float(msg.angle_min), float(msg.angle_increment))
            except ReplayError as e:
                problem = "unreadable", e.what
        if decision is None:
            assert problem is not None  # no decision without a problem
            self.publish_command(0.0, 0.0, msg)
            held = self._bad_scans.passes(problem[0], time.monotonic())
            if held is not None:
                more = f"; {held} more of this kind since the last line" if held else ""
                self.node.get_logger().warning(
                    f"bad scan on {self.settings.scan_topic} ({problem[1]}): sent a zero Twist on "
                    f"{self.settings.cmd_topic}{more}"
                )
            return
        self.publish_command(decision.v_mps, decision.omega_radps, msg)
        body = {
            "scan": self.scans,
            "t_s": round(seconds(msg.header.stamp), 9),
            "k": decision.k,
            "k1": decision.k1,
            "fx": decision.fx,
            "action": decision.action,
            "action_name": self._names.get(decision.action, str(decision.action)),
            "v_mps": decision.v_mps,
            "omega_radps": decision.omega_radps,
        }
        self._decisions.publish(String(data=json_text(body)))
        self.scans += 1

    def publish_command(self, v_mps: float, omega_radps: float, scan: LaserScan | None = None) -> None:
        body = twist(v_mps, omega_radps)
        if not self.settings.stamped:
            self._cmd.publish(body)
            return
        msg = TwistStamped(twist=body)
        msg.header.frame_id = "base_link"
        msg.header.stamp = scan.header.stamp if scan is not None else self.node.get_clock().now().to_msg()
        self._cmd.publish(msg)

    def _watch(self) -> None:
        if self._last_scan_ns is None or self._zeroed:
            return
        silent_s = (self.node.get_clock().now().nanoseconds - self._last_scan_ns) * 1e-9
        if silent_s >= self.settings.watchdog_s:
            self._zeroed = True
            self.publish_command(0.0, 0.0)
            self.node.get_logger().warning(
                f"no scan on {self.settings.scan_topic} for {silent_s:.2f} s: sent a zero Twist on "
                f"{self.settings.cmd_topic}"
            )

    def stop(self) -> int:
        """Send a zero Twist; return how many subscribers were matched when it was sent. With any,
        give the reliable writer a moment (:data:`STOP_FLUSH_S`) to deliver it before the node
        goes; with none, nobody is waiting for it."""
        matched = int(self._cmd.get_subscription_count())  # before sending: a receiver may leave at once
        self.publish_command(0.0, 0.0)
        if matched:
            self._cmd.wait_for_all_acked(Duration(seconds=STOP_FLUSH_S))
        return matched


def run_node(
    defaults: NodeSettings,
    make_stepper: Callable[[str], ScanStepper],
    action_names: Mapping[int, str],
    ros_args: list[str],
    ready: Callable[[NodeSettings], None] = lambda _settings: None,
) -> str:
    """Spin the node until SIGINT or SIGTERM; return that signal's name. ``make_stepper(impl)``
    builds the controller once the parameters have said which implementation; ``ready`` is
    called with the settings in force once the node listens."""
    stop: list[int] = []

    def on_signal(signum: int, _frame: FrameType | None) -> None:
        stop.append(signum)

    with joined(ros_args):
        node = Node(NODE_NAME)
        try:
            settings = declared(node, defaults)
            rule_base = RuleBaseNode(node, make_stepper(settings.impl), settings, action_names)
            previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
            executor = SingleThreadedExecutor()
            executor.add_node(node)
            ready(settings)
            try:
                while not stop:
                    executor.spin_once(timeout_sec=0.1)
            finally:  # whatever ended the loop, the robot is told to stand still
                matched = rule_base.stop()
                for s, handler in previous.items():
                    signal.signal(s, handler)
            name = signal.Signals(stop[0]).name
            node.get_logger().info(
                f"stopped by {name} after {rule_base.scans} scans: zero Twist sent on {settings.cmd_topic}; "
                f"{matched} subscriber{'' if matched == 1 else 's'} matched"
            )
            return name
        finally:
            node.destroy_node()

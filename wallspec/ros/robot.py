"""`wallspec sim --ros`: the simulated robot on the ROS 2 graph.

:class:`RosRobot` is the controller :func:`wallspec.sim.run.simulate` steps once a scan: it
publishes the scan and takes the velocity command from ``/cmd_vel``, so the closed loop, its
faults and its scoring are the in-process simulator's. Topics:

=================  ==============================  ==========================================
``/clock``         rosgraph_msgs/Clock             simulated time, before every scan
``/scan``          sensor_msgs/LaserScan           every scan, frame ``base_link``
``/odom``          nav_msgs/Odometry               the true pose and the held command, ``odom``
``/walls``         visualization_msgs/MarkerArray  the world's walls once (transient local)
``/cmd_vel``       geometry_msgs/Twist             subscribed (``TwistStamped`` with stamped)
=================  ==============================  ==========================================

Ranges go out at the millimetre the rule base reads (:func:`published_ranges`): LaserScan
ranges are float32, and a float32 reading near half a millimetre would round to the other
millimetre, so a lap over DDS would not be the in-process lap.

Lockstep: the simulator waits after each scan for the command that answers it, so simulated
time stands still while the controller thinks and a lap is the in-process one. Real time: the
simulator keeps to the wall clock; a scan period holds the first command that arrives after
its scan (within the period), else the command before.
"""

from __future__ import annotations

import array
import math
import time
from collections.abc import Callable, Mapping

import numpy as np
import numpy.typing as npt
from geometry_msgs.msg import Point, Twist, TwistStamped
from nav_msgs.msg import Odometry
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan
from visualization_msgs.msg import Marker, MarkerArray

from wallspec.codegen.c.target import range_codes
from wallspec.codegen.targets import Target
from wallspec.ros.graph import COMMAND_QOS, LATCHED_QOS, command_of, stamp
from wallspec.sim.geometry import FloatArray
from wallspec.sim.lidar import LidarConfig
from wallspec.sim.replay import action_of
from wallspec.sim.rosbag_io import Command
from wallspec.sim.run import ScanSample
from wallspec.sim.world import WALL_RADIUS_M, World
from wallspec.spec import semantics
from wallspec.spec.errors import Refusal

ODOM_FRAME = "odom"
ROBOT_FRAME = "base_link"
#: The action code of a command no declared action moves like (in the actions digest).
UNKNOWN_ACTION = -128
NODE_NAME = "wallspec_sim"


class RosTimeout(Refusal):
    """No controller answered in time; one line, what and how to fix it."""


def published_ranges(ranges_m: FloatArray) -> npt.NDArray[np.float32]:
    """The scan as float32, every readable beam at the float32 nearest its millimetre: it
    reads back as the same range codes the in-process run reads (NaN, 0 and inf as they are)."""
    codes = range_codes(ranges_m)
    out = np.asarray(ranges_m, dtype=np.float32).copy()
    readable = (codes != semantics.RANGE_INVALID) & (codes != semantics.RANGE_NONE)
    out[readable] = (codes[readable] / 1000.0).astype(np.float32)
    return out


def walls_marker(world: World) -> MarkerArray:
    """Every wall segment as one LINE_LIST marker, as thick as the simulated walls."""
    marker = Marker()
    marker.header.frame_id = ODOM_FRAME
    marker.ns = "walls"
    marker.id = 0
    marker.type = Marker.LINE_LIST
    marker.action = Marker.ADD
    marker.pose.orientation.w = 1.0
    marker.scale.x = 2 * WALL_RADIUS_M
    marker.color.r = marker.color.g = marker.color.b = 0.9
    marker.color.a = 1.0
    marker.text = world.name
    marker.points = [
        Point(x=float(x), y=float(y), z=0.0) for ax, ay, bx, by in world.wall_segments().tolist() for x, y in
        ((ax, ay), (bx, by))
    ]
    return MarkerArray(markers=[marker])


class RosRobot:
    """The simulator's side of the graph; a ``Ticker`` for ``simulate`` and its ``on_scan`` hook."""

    def __init__(
        self,
        node: Node,
        world: World,
        lidar: LidarConfig,
        judge: Target,
        motions: Mapping[int, tuple[float, float]],
        steered: int | None,
        *,
        lockstep: bool,
        stamped: bool = False,
        answer_timeout_s: float = 10.0,
    ) -> None:
        self.node = node
        self.lockstep = lockstep
        self._lidar = lidar
        self._judge = judge  # a perception of the spec, for the k the run logs
        self._motions = dict(motions)
        self._steered = steered
        self._timeout_s = answer_timeout_s
        self._scan_dt = 1.0 / lidar.rate_hz
        self._index = 0
        self._received = 0
        self._command = (0.0, 0.0)
        self._wall0: float | None = None
        self._clock = node.create_publisher(Clock, "/clock", 10)
        self._scan = node.create_publisher(LaserScan, "/scan", 10)
        self._odom = node.create_publisher(Odometry, "/odom", 10)
        self._walls = node.create_publisher(MarkerArray, "/walls", LATCHED_QOS)
        node.create_subscription(TwistStamped if stamped else Twist, "/cmd_vel", self._on_command, COMMAND_QOS)
        self._executor = SingleThreadedExecutor()
        self._executor.add_node(node)
        self._walls.publish(walls_marker(world))

    def _on_command(self, msg: Twist | TwistStamped) -> None:
        self._command = command_of(msg)
        self._received += 1

    def _spin_until(self, done: Callable[[], bool], deadline: float) -> bool:
        while not done():
            left = deadline - time.monotonic()
            if left <= 0:
                return False
            self._executor.spin_once(timeout_sec=min(left, 0.05))
        return True

    def wait_for_controller(self, timeout_s: float, settle_s: float = 0.5) -> None:
        """Until something subscribes to /scan and publishes /cmd_vel; then ``settle_s`` more,
        for the controller's side of discovery to finish too."""
        deadline = time.monotonic() + timeout_s
        found = self._spin_until(
            lambda: self._scan.get_subscription_count() > 0 and self.node.count_publishers("/cmd_vel") > 0, deadline
        )
        if not found:
            raise RosTimeout(
                f"no controller on the graph after {timeout_s:.0f} s (nothing subscribes to /scan and publishes "
                "/cmd_vel)",
                "start one on the same ROS_DOMAIN_ID, e.g. `wallspec ros --impl c`",
            )
        self._spin_until(lambda: False, time.monotonic() + settle_s)
        self._received = 0

    def tick(self, ranges_m: FloatArray, angle_min: float, angle_increment: float) -> tuple[int, int, float, float]:
        """Publish the scan; the command that answers it, read back as an action."""
        t_s = self._index * self._scan_dt
        if not self.lockstep:
            if self._wall0 is None:
                self._wall0 = time.monotonic()
            self._spin_until(lambda: False, self._wall0 + t_s)  # keep to the wall clock
        self._clock.publish(Clock(clock=stamp(t_s)))
        before = self._received
        self._scan.publish(self._scan_message(t_s, ranges_m, angle_min, angle_increment))
        if self.lockstep:
            if not self._spin_until(lambda: self._received > before, time.monotonic() + self._timeout_s):
                raise RosTimeout(
                    f"no command on /cmd_vel within {self._timeout_s:.0f} s of scan {self._index}",
                    "is the controller still running? In lockstep run it with use_sim_time, so its watchdog waits too",
                )
        else:
            assert self._wall0 is not None
            self._spin_until(lambda: self._received > before, self._wall0 + t_s + self._scan_dt)
        self._index += 1
        v, omega = self._command
        k = self._judge.perceive_scan(ranges_m, angle_min, angle_increment)[0]
        action = action_of(Command(t_s, v, omega), self._motions, self._steered)
        return k, UNKNOWN_ACTION if action is None else action, v, omega

    def _scan_message(self, t_s: float, ranges_m: FloatArray, angle_min: float, angle_increment: float) -> LaserScan:
        msg = LaserScan()
        msg.header.stamp = stamp(t_s)
        msg.header.frame_id = ROBOT_FRAME
        n = len(ranges_m)
        msg.angle_min = float(angle_min)
        msg.angle_increment = float(angle_increment)
        msg.angle_max = float(angle_min + (n - 1) * angle_increment)
        msg.scan_time = self._scan_dt
        msg.range_min = 0.0
        msg.range_max = float(self._lidar.range_m)
        msg.ranges = array.array("f", published_ranges(ranges_m).tobytes())
        return msg

    def __call__(self, sample: ScanSample) -> None:
        """The ``simulate(on_scan=...)`` hook: the pose of the scan and the command it holds."""
        msg = Odometry()
        msg.header.stamp = stamp(sample.t_s)
        msg.header.frame_id = ODOM_FRAME
        msg.child_frame_id = ROBOT_FRAME
        x, y, heading = sample.pose
        msg.pose.pose.position.x = float(x)
        msg.pose.pose.position.y = float(y)
        msg.pose.pose.orientation.z = math.sin(heading / 2)
        msg.pose.pose.orientation.w = math.cos(heading / 2)
        msg.twist.twist.linear.x = float(sample.v_mps)
        msg.twist.twist.angular.z = float(sample.omega_radps)
        self._odom.publish(msg)

"""Bags written with rosbags from a simulator run, for the replay tests; optionally with the
lidar mounted rotated, and the mounting in /tf_static."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer as Writer2
from rosbags.typesys import Stores, get_typestore

from wallspec.sim.lidar import LidarConfig
from wallspec.sim.record import ROS_TYPES, ros_messages
from wallspec.sim.rosbag_io import Scan
from wallspec.sim.run import ScanSample

ROS2 = get_typestore(Stores.ROS2_HUMBLE)
ROS1 = get_typestore(Stores.ROS1_NOETIC)
T0_NS = 1_700_000_000_000_000_000  # bags carry wall-clock times; replay counts from the first scan
TYPES = {**ROS_TYPES, "/tf_static": "tf2_msgs/msg/TFMessage"}


@dataclass(frozen=True)
class Laser:
    """A lidar mounted at ``yaw_deg`` (a whole number of beams) in frame ``frame``: its scans
    hold the run's ranges turned by that much; ``tf_static`` the transforms, (parent, child,
    yaw_deg), written once to /tf_static when the bag has that topic."""

    yaw_deg: float
    frame: str = "laser"
    tf_static: tuple[tuple[str, str, float], ...] = ()


def _messages(sample: ScanSample, lidar: LidarConfig, laser: Laser | None) -> dict[str, object]:
    msgs = ros_messages(sample, lidar)
    if laser is None:
        return msgs
    scan = msgs["/scan"]
    n = len(sample.ranges)
    shift = laser.yaw_deg * n / 360
    assert shift == int(shift), "the mounting must be a whole number of beams"
    # Beam i of the laser points at base angle i * step + yaw: the run's beam i + shift.
    ranges = np.roll(scan.ranges, -int(shift))  # type: ignore[attr-defined]
    header = replace(scan.header, frame_id=laser.frame)  # type: ignore[attr-defined]
    tf = ROS2.types
    transforms = [
        tf["geometry_msgs/msg/TransformStamped"](
            header=replace(header, frame_id=parent),
            child_frame_id=child,
            transform=tf["geometry_msgs/msg/Transform"](
                translation=tf["geometry_msgs/msg/Vector3"](x=0.1, y=0.0, z=0.2),
                rotation=tf["geometry_msgs/msg/Quaternion"](
                    x=0.0, y=0.0, z=math.sin(math.radians(yaw) / 2), w=math.cos(math.radians(yaw) / 2)
                ),
            ),
        )
        for parent, child, yaw in laser.tf_static
    ]
    static = tf["tf2_msgs/msg/TFMessage"](transforms=transforms)
    return {**msgs, "/scan": replace(scan, header=header, ranges=ranges), "/tf_static": static}  # type: ignore[type-var]


def write_ros2_bag(
    path: Path,
    samples: Sequence[ScanSample],
    lidar: LidarConfig,
    storage: str,
    topics: Sequence[str],
    laser: Laser | None = None,
) -> Path:
    """A ROS 2 bag directory (``storage`` "sqlite3" or "mcap") with the given topics of the run."""
    plugin = {"sqlite3": StoragePlugin.SQLITE3, "mcap": StoragePlugin.MCAP}[storage]
    with Writer2(path, version=9, storage_plugin=plugin) as writer:
        conns = {t: writer.add_connection(t, TYPES[t], typestore=ROS2) for t in topics}
        for s in samples:
            msgs = _messages(s, lidar, laser)
            for topic, conn in conns.items():
                if topic != "/tf_static" or s is samples[0]:
                    writer.write(conn, T0_NS + round(s.t_s * 1e9), bytes(ROS2.serialize_cdr(msgs[topic], TYPES[topic])))
    return path


def write_ros1_bag(
    path: Path, samples: Sequence[ScanSample], lidar: LidarConfig, topics: Sequence[str], laser: Laser | None = None
) -> Path:
    """A ROS 1 .bag file with the given topics of the run."""
    with Writer1(path) as writer:
        conns = {t: writer.add_connection(t, TYPES[t], typestore=ROS2) for t in topics}
        for s in samples:
            msgs = _messages(s, lidar, laser)
            for topic, conn in conns.items():
                if topic != "/tf_static" or s is samples[0]:
                    data = bytes(ROS2.serialize_ros1(msgs[topic], TYPES[topic]))
                    writer.write(conn, T0_NS + round(s.t_s * 1e9), data)
    return path


def write_scan_bag(path: Path, scans: Sequence[Scan]) -> Path:
    """A ROS 2 bag (sqlite3) of LaserScans on /scan, each with its own geometry and float32 ranges."""
    laser = ROS2.types["sensor_msgs/msg/LaserScan"]
    header, stamp = ROS2.types["std_msgs/msg/Header"], ROS2.types["builtin_interfaces/msg/Time"]
    with Writer2(path, version=9, storage_plugin=StoragePlugin.SQLITE3) as writer:
        conn = writer.add_connection("/scan", "sensor_msgs/msg/LaserScan", typestore=ROS2)
        for s in scans:
            sec, nanosec = divmod(round(s.t_s * 1e9), 1_000_000_000)
            n = len(s.ranges)
            msg = laser(
                header=header(stamp=stamp(sec=sec, nanosec=nanosec), frame_id="base_link"),
                angle_min=s.angle_min,
                angle_max=s.angle_min + (n - 1) * s.angle_increment,
                angle_increment=s.angle_increment,
                time_increment=0.0,
                scan_time=0.1,
                range_min=0.0,
                range_max=10.0,
                ranges=np.asarray(s.ranges, dtype=np.float32),
                intensities=np.zeros(0, dtype=np.float32),
            )
            writer.write(conn, T0_NS + round(s.t_s * 1e9), bytes(ROS2.serialize_cdr(msg, "sensor_msgs/msg/LaserScan")))
    return path

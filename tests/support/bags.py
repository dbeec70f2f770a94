"""Bags written with rosbags from a simulator run, for the replay tests."""

from __future__ import annotations

from collections.abc import Sequence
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


def write_ros2_bag(
    path: Path, samples: Sequence[ScanSample], lidar: LidarConfig, storage: str, topics: Sequence[str]
) -> Path:
    """A ROS 2 bag directory (``storage`` "sqlite3" or "mcap") with the given topics of the run."""
    plugin = {"sqlite3": StoragePlugin.SQLITE3, "mcap": StoragePlugin.MCAP}[storage]
    with Writer2(path, version=9, storage_plugin=plugin) as writer:
        conns = {t: writer.add_connection(t, ROS_TYPES[t], typestore=ROS2) for t in topics}
        for s in samples:
            msgs = ros_messages(s, lidar)
            for topic, conn in conns.items():
                writer.write(conn, T0_NS + round(s.t_s * 1e9), bytes(ROS2.serialize_cdr(msgs[topic], ROS_TYPES[topic])))
    return path


def write_ros1_bag(path: Path, samples: Sequence[ScanSample], lidar: LidarConfig, topics: Sequence[str]) -> Path:
    """A ROS 1 .bag file with the given topics of the run."""
    with Writer1(path) as writer:
        conns = {t: writer.add_connection(t, ROS_TYPES[t], typestore=ROS2) for t in topics}
        for s in samples:
            msgs = ros_messages(s, lidar)
            for topic, conn in conns.items():
                data = bytes(ROS2.serialize_ros1(msgs[topic], ROS_TYPES[topic]))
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

"""Bags written with rosbags from a simulator run, for the replay tests."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer as Writer2
from rosbags.typesys import Stores, get_typestore

from wallspec.sim.lidar import LidarConfig
from wallspec.sim.record import ROS_TYPES, ros_messages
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

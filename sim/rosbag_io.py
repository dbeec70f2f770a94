"""Reading recorded robot runs: sensor_msgs/LaserScan and geometry_msgs/Twist from a bag.

Any bag ``rosbags`` opens without a ROS installation: a ROS 2 bag directory (sqlite3 or MCAP
storage, with its ``metadata.yaml``) or a ROS 1 ``.bag`` file. Times are the bag's receive
times in seconds; scans and commands share that clock, so a command can be matched to the
scan it answered. Everything that is wrong with the input -- a path that is no bag, a
truncated or corrupt file, a missing topic, a topic of the wrong type -- raises
:class:`BagError` with one line saying what and how to fix it.
"""

from __future__ import annotations

import sqlite3
import struct
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from rosbags.highlevel import AnyReader, AnyReaderError

from wallspec.sim.geometry import FloatArray

SCAN_TYPE = "sensor_msgs/msg/LaserScan"
COMMAND_TYPES = ("geometry_msgs/msg/Twist", "geometry_msgs/msg/TwistStamped")

# What a damaged bag raises from deep inside the readers: bad structure, short reads, bad CDR.
_DAMAGE = (AnyReaderError, sqlite3.Error, struct.error, EOFError, ValueError, KeyError, IndexError, AssertionError)


class BagError(Exception):
    """One line: what is wrong with the bag and how to fix it."""


@dataclass(frozen=True)
class Scan:
    """One sensor_msgs/LaserScan, ranges in metres, angles in radians."""

    t_s: float
    ranges: FloatArray
    angle_min: float
    angle_increment: float


@dataclass(frozen=True)
class Command:
    """One velocity command: linear.x (m/s) and angular.z (rad/s, counter-clockwise)."""

    t_s: float
    v_mps: float
    omega_radps: float


@dataclass(frozen=True)
class Recording:
    """The scans of one topic, and the commands if the command topic is in the bag."""

    path: Path
    scans: list[Scan]
    commands: list[Command] | None


def read_bag(path: Path, scan_topic: str, command_topic: str | None) -> Recording:
    """All scans on ``scan_topic`` and, when the bag has it, all commands on ``command_topic``."""
    if not path.exists():
        raise BagError(f"{path}: no such file or directory — give a ROS 2 bag directory or a ROS 1 .bag file")
    try:
        with AnyReader([path]) as reader:
            topics = {c.topic: c.msgtype for c in reader.connections}
            _require(path, topics, scan_topic, (SCAN_TYPE,), "--topic")
            has_commands = command_topic is not None and command_topic in topics
            if has_commands:
                assert command_topic is not None
                _require(path, topics, command_topic, COMMAND_TYPES, "--cmd-topic")
            scans = [_scan(t, msg) for t, msg in _messages(reader, scan_topic)]
            commands = [_command(t, msg) for t, msg in _messages(reader, command_topic)] if has_commands else None
    except BagError:
        raise
    except (*_DAMAGE, OSError) as e:
        detail = str(e).splitlines()[0] if str(e) else type(e).__name__
        raise BagError(f"{path}: not a readable bag ({detail}) — it is damaged or truncated; record it again") from None
    if not scans:
        raise BagError(f"{path}: topic {scan_topic} holds no messages — record a run with lidar scans")
    t0 = scans[0].t_s
    return Recording(
        path,
        [Scan(s.t_s - t0, s.ranges, s.angle_min, s.angle_increment) for s in scans],
        None if commands is None else [Command(c.t_s - t0, c.v_mps, c.omega_radps) for c in commands],
    )


def _require(path: Path, topics: dict[str, str], topic: str, types: tuple[str, ...], option: str) -> None:
    if topic not in topics:
        listing = ", ".join(f"{name} ({kind})" for name, kind in sorted(topics.items())) or "none"
        raise BagError(f"{path}: no topic {topic} — pick one with {option}; the bag has: {listing}")
    if topics[topic] not in types:
        wanted = " or ".join(types)
        raise BagError(f"{path}: topic {topic} is {topics[topic]}, not {wanted} — pick another with {option}")


def _messages(reader: AnyReader, topic: str | None) -> Iterator[tuple[float, Any]]:
    connections = [c for c in reader.connections if c.topic == topic]
    for connection, timestamp, raw in reader.messages(connections=connections):
        yield timestamp * 1e-9, reader.deserialize(raw, connection.msgtype)


def _scan(t_s: float, msg: Any) -> Scan:
    ranges = np.asarray(msg.ranges, dtype=np.float64)
    return Scan(t_s, ranges, float(msg.angle_min), float(msg.angle_increment))


def _command(t_s: float, msg: Any) -> Command:
    twist = msg.twist if hasattr(msg, "twist") else msg  # TwistStamped carries a Twist
    return Command(t_s, float(twist.linear.x), float(twist.angular.z))

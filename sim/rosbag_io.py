"""Reading recorded robot runs: sensor_msgs/LaserScan and geometry_msgs/Twist from a bag, and
the static transforms (``/tf_static``) that say how the lidar is mounted.

Any bag ``rosbags`` opens without a ROS installation -- a ROS 2 bag directory (sqlite3 or MCAP
storage, with its ``metadata.yaml``) or a ROS 1 ``.bag`` file -- and a single ``.mcap`` file
with ROS 2 (CDR) channels, such as ``wallspec sim --record`` writes. Times are the bag's receive
times in seconds; scans and commands share that clock, so a command can be matched to the
scan it answered. Everything that is wrong with the input -- a path that is no bag, a
truncated or corrupt file, a missing topic, a topic of the wrong type -- raises
:class:`BagError` with one line saying what and how to fix it.
"""

from __future__ import annotations

import sqlite3
import struct
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from mcap.exceptions import McapError
from mcap.reader import McapReader, make_reader
from rosbags.highlevel import AnyReader, AnyReaderError
from rosbags.typesys import Stores, get_typestore

from wallspec.sim.geometry import FloatArray
from wallspec.sim.mount import FrameTransform
from wallspec.spec.errors import Refusal

SCAN_TYPE = "sensor_msgs/msg/LaserScan"
COMMAND_TYPES = ("geometry_msgs/msg/Twist", "geometry_msgs/msg/TwistStamped")
STATIC_TF_TOPIC, STATIC_TF_TYPE = "/tf_static", "tf2_msgs/msg/TFMessage"
# How each kind of bag file begins; a file that begins otherwise is no bag at all.
_MAGIC = {".mcap": b"\x89MCAP0\r\n", ".bag": b"#ROSBAG V2.0\n"}
_KIND = {".mcap": "an MCAP file", ".bag": "a ROS 1 bag"}
_NOT_A_BAG = "give a ROS 2 bag directory, a .mcap or a ROS 1 .bag file"

# What a damaged bag raises from deep inside the readers: bad structure, short reads, bad CDR.
_DAMAGE: tuple[type[Exception], ...] = (AnyReaderError, McapError, sqlite3.Error, struct.error, EOFError, OSError)
_DAMAGE += (ValueError, KeyError, IndexError, AssertionError)


class BagError(Refusal):
    """What is wrong with the bag (at its path, when the error knows it) and how to fix it."""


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
    """The scans of one topic, and the commands if the command topic is in the bag; the scans'
    frame (their first header's ``frame_id``) and the bag's static transforms."""

    path: Path
    scans: list[Scan]
    commands: list[Command] | None
    laser_frame: str
    static_transforms: tuple[FrameTransform, ...]


class _Source(Protocol):
    topics: dict[str, str]  # topic -> message type

    def messages(self, topic: str) -> Iterator[tuple[float, Any]]: ...


def read_bag(path: Path, scan_topic: str, command_topic: str | None) -> Recording:
    """All scans on ``scan_topic`` and, when the bag has it, all commands on ``command_topic``."""
    if not path.exists():
        raise BagError("no such file or directory", _NOT_A_BAG, file=str(path))
    if path.is_file():
        _bag_file_or_raise(path)
    elif not (path / "metadata.yaml").exists() and not any(path.glob("*.mcap")) and not any(path.glob("*.db3")):
        raise BagError(
            "not a bag: a directory with no metadata.yaml and no .mcap or .db3 file", _NOT_A_BAG, file=str(path)
        )
    opener = _mcap_file if path.is_file() and path.suffix == ".mcap" else _rosbags
    try:
        with opener(path) as source:
            _require(path, source.topics, scan_topic, (SCAN_TYPE,), "--topic")
            recorded = command_topic if command_topic in source.topics else None
            if recorded is not None:
                _require(path, source.topics, recorded, COMMAND_TYPES, "--cmd-topic")
            frames: list[str] = []
            scans = [_scan(t, msg, frames) for t, msg in source.messages(scan_topic)]
            commands = [_command(t, msg) for t, msg in source.messages(recorded)] if recorded is not None else []
            static = source.topics.get(STATIC_TF_TOPIC) == STATIC_TF_TYPE
            transforms = [tf for _, m in source.messages(STATIC_TF_TOPIC) for tf in _transforms(m)] if static else []
    except BagError:
        raise
    except _DAMAGE as e:
        detail = str(e).splitlines()[0] if str(e) else type(e).__name__
        raise BagError(f"not a readable bag ({detail})", "it is damaged or truncated; record it again",
                       file=str(path)) from None
    if not scans:
        raise BagError(f"topic {scan_topic} holds no messages", "record a run with lidar scans", file=str(path))
    t0 = scans[0].t_s
    return Recording(
        path,
        [Scan(s.t_s - t0, s.ranges, s.angle_min, s.angle_increment) for s in scans],
        [Command(c.t_s - t0, c.v_mps, c.omega_radps) for c in commands] if recorded is not None else None,
        frames[0],
        tuple(transforms),
    )


def _bag_file_or_raise(path: Path) -> None:
    """A file that begins as no bag does (a README, a CSV) is named as such, not as a damaged bag."""
    try:
        with path.open("rb") as f:
            head = f.read(max(len(m) for m in _MAGIC.values()))
    except OSError as e:
        raise BagError(f"cannot read the file ({e.strerror})", "check the path and its permissions",
                       file=str(path)) from None
    kinds = [suffix for suffix, magic in _MAGIC.items() if head.startswith(magic)]
    if not kinds:
        raise BagError("not a bag (neither an MCAP nor a ROS 1 bag file)", _NOT_A_BAG, file=str(path))
    (kind,) = kinds
    if path.suffix != kind:  # each kind is opened by its suffix
        raise BagError(f"{_KIND[kind]} whose name does not end in {kind}", f"rename it {path.stem}{kind}",
                       file=str(path))


@dataclass
class _RosbagsSource:
    reader: AnyReader
    topics: dict[str, str]

    def messages(self, topic: str) -> Iterator[tuple[float, Any]]:
        connections = [c for c in self.reader.connections if c.topic == topic]
        for connection, timestamp, raw in self.reader.messages(connections=connections):
            yield timestamp * 1e-9, self.reader.deserialize(raw, connection.msgtype)


@contextmanager
def _rosbags(path: Path) -> Iterator[_Source]:
    with AnyReader([path]) as reader:
        yield _RosbagsSource(reader, {c.topic: c.msgtype for c in reader.connections})


_ROS2 = get_typestore(Stores.ROS2_HUMBLE)  # LaserScan and Twist are the same in every ROS 2 release


@dataclass
class _McapSource:
    reader: McapReader
    topics: dict[str, str]

    def messages(self, topic: str) -> Iterator[tuple[float, Any]]:
        for schema, channel, message in self.reader.iter_messages(topics=[topic]):
            if channel.message_encoding != "cdr" or schema is None:
                raise BagError(f"{topic} is {channel.message_encoding}-encoded, not ROS 2 CDR", "record it as ROS 2")
            yield message.log_time * 1e-9, _ROS2.deserialize_cdr(message.data, schema.name)


@contextmanager
def _mcap_file(path: Path) -> Iterator[_Source]:
    with path.open("rb") as stream:
        reader = make_reader(stream)
        summary = reader.get_summary()
        if summary is None:
            raise McapError("no summary section")
        yield _McapSource(reader, {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()})


def _require(path: Path, topics: dict[str, str], topic: str, types: tuple[str, ...], option: str) -> None:
    if topic not in topics:
        listing = ", ".join(f"{name} ({kind})" for name, kind in sorted(topics.items())) or "none"
        raise BagError(f"no topic {topic}", f"pick one with {option}; the bag has: {listing}", file=str(path))
    if topics[topic] not in types:
        wanted = " or ".join(types)
        raise BagError(f"topic {topic} is {topics[topic]}, not {wanted}", f"pick another with {option}",
                       file=str(path))


def _scan(t_s: float, msg: Any, frames: list[str]) -> Scan:
    if not frames:
        frames.append(str(msg.header.frame_id))
    ranges = np.asarray(msg.ranges, dtype=np.float64)
    return Scan(t_s, ranges, float(msg.angle_min), float(msg.angle_increment))


def _command(t_s: float, msg: Any) -> Command:
    twist = msg.twist if hasattr(msg, "twist") else msg  # TwistStamped carries a Twist
    return Command(t_s, float(twist.linear.x), float(twist.angular.z))


def _transforms(msg: Any) -> list[FrameTransform]:
    return [
        FrameTransform(
            str(tf.header.frame_id),
            str(tf.child_frame_id),
            (float(tf.transform.rotation.x), float(tf.transform.rotation.y), float(tf.transform.rotation.z),
             float(tf.transform.rotation.w)),
        )
        for tf in msg.transforms
    ]

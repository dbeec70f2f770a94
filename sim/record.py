"""Recording a simulated run as MCAP that opens in Foxglove (no ROS installation needed).

Channels (ROS 2 messages in CDR with ``ros2msg`` schemas, the rest JSON with JSON schemas):

=====================  ==========================  =========================================
topic                  schema                      what
=====================  ==========================  =========================================
``/scan``              sensor_msgs/msg/LaserScan   every scan, in frame ``base_link``
``/tf``                tf2_msgs/msg/TFMessage      the robot pose, ``map`` -> ``base_link``
``/cmd_vel``           geometry_msgs/msg/Twist     the velocity command held until the next scan
``/odom``              nav_msgs/msg/Odometry       the same pose and command, ``map`` -> ``base_link``
``/wallspec/decision`` wallspec.Decision (JSON)    k, k1, f_x and the action of every scan
``/walls``             foxglove.SceneUpdate (JSON) the world's walls, once, in frame ``map``
=====================  ==========================  =========================================

The header's profile is ``ros2``. Message times are simulated time from 0. Use
:class:`McapRecorder` as ``simulate``'s ``on_scan`` hook; it reads f_x from the controller (k1
and f_x are the history the scan's action was decided with).

Recording must not slow a run much (``make bench``: at most 3x), and serializing four ROS
messages a scan with rosbags would cost several times the scan itself. Every scan's messages
have the same layout, so rosbags serializes each type once, from :func:`ros_messages` of a
sample of marker values, and each scan writes its own values where the markers are
(:class:`ScanLayouts`); :func:`ros_messages` stays the reference the recording is tested against.
"""

from __future__ import annotations

import json
import math
import struct
from collections.abc import Mapping
from operator import itemgetter
from pathlib import Path
from types import TracebackType
from typing import IO, Any

import numpy as np
from mcap.writer import Writer
from rosbags.typesys import Stores, get_typestore

from wallspec.sim.controllers import TargetController
from wallspec.sim.lidar import LidarConfig
from wallspec.sim.run import ScanSample
from wallspec.sim.world import WALL_RADIUS_M, World

MAP_FRAME = "map"
ROBOT_FRAME = "base_link"
SCENE_SCHEMA = Path(__file__).parent / "schemas" / "foxglove.SceneUpdate.json"  # from foxglove-sdk, MIT
DECISION_SCHEMA = {
    "title": "wallspec.Decision",
    "description": "The rule base's decision at one lidar scan",
    "type": "object",
    "properties": {
        "scan": {"type": "integer"},
        "k": {"type": "integer", "description": "current state, 1..8"},
        "k1": {"type": "integer", "description": "previous state"},
        "fx": {"type": "integer", "description": "direction counter f_x (>= 0 clockwise)"},
        "action": {"type": "integer", "description": "action code"},
        "action_name": {"type": "string"},
    },
    "required": ["scan", "k", "k1", "fx", "action", "action_name"],
}
ROS_TYPES = {
    "/scan": "sensor_msgs/msg/LaserScan",
    "/tf": "tf2_msgs/msg/TFMessage",
    "/cmd_vel": "geometry_msgs/msg/Twist",
    "/odom": "nav_msgs/msg/Odometry",
}
_TYPESTORE = get_typestore(Stores.ROS2_HUMBLE)


def _ns(t_s: float) -> int:
    return round(t_s * 1e9)


class McapRecorder:
    """Streams one run into an MCAP file: open, call once per scan, close (or use ``with``)."""

    def __init__(
        self,
        stream: IO[bytes],
        world: World,
        controller: TargetController,
        lidar: LidarConfig,
        action_names: Mapping[int, str],
    ) -> None:
        # Unchunked: chunking and compressing cost over half of what the simulated scan costs (the
        # ranges hardly compress); readers and Foxglove read an unchunked file front to back.
        self._writer = Writer(stream, use_chunking=False)
        self._controller = controller
        self._fx = controller.fx  # the history the next scan is decided with
        self._lidar = lidar
        self._names = dict(action_names)
        self._world = world
        w = self._writer
        self._layouts: dict[int, ScanLayouts] = {}  # by beam count
        self._name_json: dict[int, bytes] = {}  # action code -> its name as a JSON string
        w.start(profile="ros2", library="wallspec")
        self._channels: dict[str, int] = {}
        for topic, msgtype in ROS_TYPES.items():
            msgdef, _ = _TYPESTORE.generate_msgdef(msgtype, ros_version=2)
            schema = w.register_schema(name=msgtype, encoding="ros2msg", data=msgdef.encode())
            self._channels[topic] = w.register_channel(topic=topic, message_encoding="cdr", schema_id=schema)
        for topic, name, body in (
            ("/wallspec/decision", "wallspec.Decision", json.dumps(DECISION_SCHEMA).encode()),
            ("/walls", "foxglove.SceneUpdate", SCENE_SCHEMA.read_bytes()),
        ):
            schema = w.register_schema(name=name, encoding="jsonschema", data=body)
            self._channels[topic] = w.register_channel(topic=topic, message_encoding="json", schema_id=schema)
        self._json("/walls", 0, self._walls())

    def __enter__(self) -> McapRecorder:
        return self

    def __exit__(
        self, kind: type[BaseException] | None, value: BaseException | None, trace: TracebackType | None
    ) -> None:
        self.close()

    def close(self) -> None:
        self._writer.finish()  # type: ignore[no-untyped-call]

    def _json(self, topic: str, t_ns: int, body: Any) -> None:
        data = json.dumps(body, separators=(",", ":"), allow_nan=False).encode()
        self._writer.add_message(self._channels[topic], log_time=t_ns, publish_time=t_ns, data=data)

    def _walls(self) -> dict[str, Any]:
        w = self._world
        loops = w.walls
        line = {
            "pose": {"position": {"x": 0, "y": 0, "z": 0}, "orientation": {"x": 0, "y": 0, "z": 0, "w": 1}},
            "thickness": 2 * WALL_RADIUS_M,
            "scale_invariant": False,
            "color": {"r": 0.9, "g": 0.9, "b": 0.9, "a": 1.0},
            "colors": [],
            "indices": [],
        }
        lines = [
            {**line, "type": kind, "points": [{"x": float(x), "y": float(y), "z": 0.0} for x, y in points]}
            for kind, group in ((1, loops), (0, w.segments))  # 1 LINE_LOOP (polygons), 0 LINE_STRIP
            for points in group
        ]
        entity = {
            "timestamp": {"sec": 0, "nsec": 0},
            "frame_id": MAP_FRAME,
            "id": "walls",
            "lifetime": {"sec": 0, "nsec": 0},  # forever
            "frame_locked": False,
            "metadata": [{"key": "world", "value": w.name}],
            **{k: [] for k in ("arrows", "cubes", "spheres", "cylinders", "triangles", "texts", "models")},
            "lines": lines,
        }
        return {"deletions": [], "entities": [entity]}

    def __call__(self, sample: ScanSample) -> None:
        """The ``simulate(on_scan=...)`` hook."""
        t_ns = _ns(sample.t_s)
        n = len(sample.ranges)
        layouts = self._layouts.get(n) or self._layouts.setdefault(n, ScanLayouts(n, self._lidar))
        add = self._writer.add_message
        for topic, data in layouts.messages(sample).items():
            add(self._channels[topic], t_ns, data, t_ns)
        # json.dumps of {scan, k, k1, fx, action, action_name}, compact, with the name's JSON made once per action.
        decision = b'{"scan":%d,"k":%d,"k1":%d,"fx":%d,"action":%d,"action_name":%s}' % (
            sample.index,
            sample.k,
            sample.k1,
            self._fx,
            sample.action,
            self._action_name_json(sample.action),
        )
        add(self._channels["/wallspec/decision"], t_ns, decision, t_ns)
        self._fx = self._controller.fx

    def _action_name_json(self, code: int) -> bytes:
        name = self._name_json.get(code)
        if name is None:
            name = self._name_json[code] = json.dumps(self._names.get(code, str(code))).encode()
        return name


# Marker values for the layouts: distinct enough that each occurs once in a message's bytes.
_MARK_T_S = 324_508_639.038_177_486
_MARK_POSE = (-1234.567_890_123, 9876.543_210_987, 2.345_678_901)  # x, y, heading
_MARK_V, _MARK_OMEGA = -31.415_926_535, 27.182_818_284
_VALUES = ("sec", "nanosec", "x", "y", "qz", "qw", "v", "omega")  # what _values returns, in order
_FORMATS = ("<i", "<I", "<d", "<d", "<d", "<d", "<d", "<d")
_CARRIED = {  # the values of a scan each message carries, besides the ranges of /scan
    "/scan": ("sec", "nanosec"),
    "/tf": ("sec", "nanosec", "x", "y", "qz", "qw"),
    "/cmd_vel": ("v", "omega"),
    "/odom": _VALUES,
}
Values = tuple[int, int, float, float, float, float, float, float]


def _values(t_s: float, pose: tuple[float, float, float], v: float, omega: float) -> Values:
    """The values a scan's messages carry (see _VALUES), as :func:`ros_messages` computes them."""
    sec, nanosec = divmod(_ns(t_s), 1_000_000_000)
    x, y, heading = pose
    return sec, nanosec, x, y, math.sin(heading / 2), math.cos(heading / 2), v, omega


def _offset(data: bytes, packed: bytes, what: str) -> int:
    at = data.find(packed)
    if at < 0 or data.find(packed, at + 1) >= 0:
        raise AssertionError(f"the marker of {what} is not in the serialized message exactly once")
    return at


class ScanLayouts:
    """Each topic's CDR bytes for an ``n``-beam scan, serialized once by rosbags from marker
    values and cut where a scan's values go; a message is then one ``struct`` pack of the
    scan's values and the constant pieces between them."""

    def __init__(self, n: int, lidar: LidarConfig) -> None:
        marks = _values(_MARK_T_S, _MARK_POSE, _MARK_V, _MARK_OMEGA)
        ranges = np.arange(n, dtype=np.float64) + 0.25  # exact in float32
        sample = ScanSample(0, _MARK_T_S, _MARK_POSE, ranges, 0, 0, 0, _MARK_V, _MARK_OMEGA)
        packed_ranges = ranges.astype("<f4").tobytes()
        ranges_at = len(_VALUES)
        # A scan's row: its values (in _VALUES order), its ranges' bytes, then every constant piece.
        pieces: list[bytes] = []
        self._plan: list[tuple[str, struct.Struct, Any]] = []  # topic, packer, what it picks from a row
        for topic, msg in ros_messages(sample, lidar).items():
            data = bytes(_TYPESTORE.serialize_cdr(msg, ROS_TYPES[topic]))
            slots = []  # (offset, packed size, struct code, row index)
            for name in _CARRIED[topic]:
                i = _VALUES.index(name)
                mark = struct.pack(_FORMATS[i], marks[i])
                slots.append((_offset(data, mark, f"{topic} {name}"), len(mark), _FORMATS[i][1:], i))
            if topic == "/scan":
                at = _offset(data, packed_ranges, "/scan ranges")
                slots.append((at, len(packed_ranges), f"{len(packed_ranges)}s", ranges_at))
            fmt, picks, at = "<", [], 0
            for offset, size, code, index in [*sorted(slots), (len(data), 0, "", -1)]:
                fmt += f"{offset - at}s"
                picks.append(ranges_at + 1 + len(pieces))
                pieces.append(data[at:offset])
                if index >= 0:
                    fmt += code
                    picks.append(index)
                at = offset + size
            self._plan.append((topic, struct.Struct(fmt), itemgetter(*picks)))
        self._pieces = tuple(pieces)

    def messages(self, sample: ScanSample) -> dict[str, bytes]:
        """The sample's messages by topic, byte for byte what rosbags makes of :func:`ros_messages`."""
        values = _values(sample.t_s, sample.pose, sample.v_mps, sample.omega_radps)
        row = (*values, np.asarray(sample.ranges, dtype="<f4").tobytes(), *self._pieces)
        return {topic: packer.pack(*pick(row)) for topic, packer, pick in self._plan}


def ros_messages(sample: ScanSample, lidar: LidarConfig) -> dict[str, object]:
    """One scan's ROS 2 messages, by topic: the LaserScan, the pose as TF, the Twist, and
    both as Odometry."""
    types = _TYPESTORE.types
    sec, nanosec, x, y, qz, qw, _, _ = _values(sample.t_s, sample.pose, sample.v_mps, sample.omega_radps)
    stamp = types["builtin_interfaces/msg/Time"](sec=sec, nanosec=nanosec)
    header = types["std_msgs/msg/Header"]
    n = len(sample.ranges)
    step = 2.0 * math.pi / n  # beam i points i * 360 / n degrees counter-clockwise from the heading
    scan = types["sensor_msgs/msg/LaserScan"](
        header=header(stamp=stamp, frame_id=ROBOT_FRAME),
        angle_min=0.0,
        angle_max=(n - 1) * step,
        angle_increment=step,
        time_increment=0.0,
        scan_time=1.0 / lidar.rate_hz,
        range_min=0.0,
        range_max=lidar.range_m,
        ranges=np.asarray(sample.ranges, dtype=np.float32),
        intensities=np.zeros(0, dtype=np.float32),
    )
    vector3, quaternion = types["geometry_msgs/msg/Vector3"], types["geometry_msgs/msg/Quaternion"]
    rotation = quaternion(x=0.0, y=0.0, z=qz, w=qw)
    transform = types["geometry_msgs/msg/TransformStamped"](
        header=header(stamp=stamp, frame_id=MAP_FRAME),
        child_frame_id=ROBOT_FRAME,
        transform=types["geometry_msgs/msg/Transform"](
            translation=vector3(x=x, y=y, z=0.0),
            rotation=rotation,
        ),
    )
    twist = types["geometry_msgs/msg/Twist"](
        linear=vector3(x=sample.v_mps, y=0.0, z=0.0), angular=vector3(x=0.0, y=0.0, z=sample.omega_radps)
    )
    odometry = types["nav_msgs/msg/Odometry"](
        header=header(stamp=stamp, frame_id=MAP_FRAME),
        child_frame_id=ROBOT_FRAME,
        pose=types["geometry_msgs/msg/PoseWithCovariance"](
            pose=types["geometry_msgs/msg/Pose"](
                position=types["geometry_msgs/msg/Point"](x=x, y=y, z=0.0), orientation=rotation
            ),
            covariance=np.zeros(36),  # the simulator's own pose: exact
        ),
        twist=types["geometry_msgs/msg/TwistWithCovariance"](twist=twist, covariance=np.zeros(36)),
    )
    tf = types["tf2_msgs/msg/TFMessage"](transforms=[transform])
    return {"/scan": scan, "/tf": tf, "/cmd_vel": twist, "/odom": odometry}

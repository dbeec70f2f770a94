"""Recording a simulated run as MCAP that opens in Foxglove (no ROS installation needed).

Channels (ROS 2 messages in CDR with ``ros2msg`` schemas, the rest JSON with JSON schemas):

=====================  ==========================  =========================================
topic                  schema                      what
=====================  ==========================  =========================================
``/scan``              sensor_msgs/msg/LaserScan   every scan, in frame ``base_link``
``/tf``                tf2_msgs/msg/TFMessage      the robot pose, ``map`` -> ``base_link``
``/cmd_vel``           geometry_msgs/msg/Twist     the velocity command held until the next scan
``/wallspec/decision`` wallspec.Decision (JSON)    k, k1, f_x and the action of every scan
``/walls``             foxglove.SceneUpdate (JSON) the world's walls, once, in frame ``map``
=====================  ==========================  =========================================

Message times are simulated time from 0. Use :class:`McapRecorder` as ``simulate``'s
``on_scan`` hook; it reads f_x from the controller (k1 and f_x are the history the scan's
action was decided with).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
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
        self._writer = Writer(stream)
        self._controller = controller
        self._fx = controller.fx  # the history the next scan is decided with
        self._lidar = lidar
        self._names = dict(action_names)
        self._world = world
        w = self._writer
        w.start(profile="", library="wallspec")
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

    def _ros(self, topic: str, t_ns: int, msg: object) -> None:
        data = bytes(_TYPESTORE.serialize_cdr(msg, ROS_TYPES[topic]))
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
        for topic, msg in ros_messages(sample, self._lidar).items():
            self._ros(topic, t_ns, msg)
        decision = {
            "scan": sample.index,
            "k": sample.k,
            "k1": sample.k1,
            "fx": self._fx,
            "action": sample.action,
            "action_name": self._names.get(sample.action, str(sample.action)),
        }
        self._json("/wallspec/decision", t_ns, decision)
        self._fx = self._controller.fx


def ros_messages(sample: ScanSample, lidar: LidarConfig) -> dict[str, object]:
    """One scan's ROS 2 messages, by topic: the LaserScan, the pose as TF and the Twist."""
    types = _TYPESTORE.types
    sec, nanosec = divmod(_ns(sample.t_s), 1_000_000_000)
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
    x, y, heading = sample.pose
    vector3, quaternion = types["geometry_msgs/msg/Vector3"], types["geometry_msgs/msg/Quaternion"]
    transform = types["geometry_msgs/msg/TransformStamped"](
        header=header(stamp=stamp, frame_id=MAP_FRAME),
        child_frame_id=ROBOT_FRAME,
        transform=types["geometry_msgs/msg/Transform"](
            translation=vector3(x=x, y=y, z=0.0),
            rotation=quaternion(x=0.0, y=0.0, z=math.sin(heading / 2), w=math.cos(heading / 2)),
        ),
    )
    twist = types["geometry_msgs/msg/Twist"](
        linear=vector3(x=sample.v_mps, y=0.0, z=0.0), angular=vector3(x=0.0, y=0.0, z=sample.omega_radps)
    )
    return {"/scan": scan, "/tf": types["tf2_msgs/msg/TFMessage"](transforms=[transform]), "/cmd_vel": twist}

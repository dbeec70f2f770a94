"""`wallspec sim --record run.mcap`: read the MCAP back with the mcap reader."""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from mcap.reader import make_reader
from rosbags.typesys import Stores, get_typestore

from tests.conftest import ROOT
from tests.support.cli_server import CliServer
from wallspec.sim.lidar import LidarConfig
from wallspec.sim.record import ROS_TYPES, ScanLayouts, ros_messages
from wallspec.sim.run import ScanSample
from wallspec.sim.world import resolve_world

ROS2 = get_typestore(Stores.ROS2_HUMBLE)
EXPECTED_CHANNELS = {
    "/scan": ("sensor_msgs/msg/LaserScan", "ros2msg", "cdr"),
    "/tf": ("tf2_msgs/msg/TFMessage", "ros2msg", "cdr"),
    "/cmd_vel": ("geometry_msgs/msg/Twist", "ros2msg", "cdr"),
    "/odom": ("nav_msgs/msg/Odometry", "ros2msg", "cdr"),
    "/wallspec/decision": ("wallspec.Decision", "jsonschema", "json"),
    "/walls": ("foxglove.SceneUpdate", "jsonschema", "json"),
}


@pytest.fixture(scope="module")
def recorded(cli: CliServer, tmp_path_factory: pytest.TempPathFactory) -> tuple[dict[str, Any], Path]:
    path = tmp_path_factory.mktemp("record") / "run.mcap"
    args = ("sim", "--world", "corners", "--impl", "python", "--max-time", "25", "--record", str(path), "--json")
    done = cli.run(*args, cwd=ROOT, timeout=300)
    assert done.returncode in (0, 1), done.stderr
    (summary,) = json.loads(done.stdout)["runs"]
    return summary, path


def decode(data: bytes, typename: str) -> Any:
    return ROS2.deserialize_cdr(data, typename)


def messages(path: Path) -> dict[str, list[tuple[int, bytes]]]:
    by_topic: dict[str, list[tuple[int, bytes]]] = defaultdict(list)
    with path.open("rb") as f:
        for _schema, channel, message in make_reader(f).iter_messages(log_time_order=True):
            by_topic[channel.topic].append((message.log_time, message.data))
    return by_topic


def test_channels_schemas_and_counts(recorded: tuple[dict[str, Any], Path]) -> None:
    summary, path = recorded
    with path.open("rb") as f:
        info = make_reader(f).get_summary()
    assert info is not None and info.statistics is not None
    channels = {c.topic: c for c in info.channels.values()}
    assert set(channels) == set(EXPECTED_CHANNELS)
    for topic, (schema, schema_encoding, encoding) in EXPECTED_CHANNELS.items():
        c = channels[topic]
        assert (info.schemas[c.schema_id].name, info.schemas[c.schema_id].encoding, c.message_encoding) == (
            schema,
            schema_encoding,
            encoding,
        )
        expected = 1 if topic == "/walls" else summary["scans"]
        assert info.statistics.channel_message_counts[c.id] == expected, topic
    assert summary["scans"] == 250


def test_messages_decode_to_the_run(recorded: tuple[dict[str, Any], Path]) -> None:
    summary, path = recorded
    msgs = messages(path)
    scans = [decode(data, "sensor_msgs/msg/LaserScan") for _, data in msgs["/scan"]]
    assert all(len(s.ranges) == 360 and s.header.frame_id == "base_link" for s in scans)
    assert math.isclose(scans[0].angle_increment, 2 * math.pi / 360, rel_tol=1e-6)
    assert [t for t, _ in msgs["/scan"]][:3] == [0, 100_000_000, 200_000_000]  # 10 Hz from 0
    decisions = [json.loads(data) for _, data in msgs["/wallspec/decision"]]
    codes = bytes(d["action"] & 0xFF for d in decisions)
    assert hashlib.sha256(codes).hexdigest() == summary["actions_sha256"]
    assert decisions[0]["k1"] == 1 and decisions[0]["fx"] == 0
    assert all(b["k1"] == a["k"] for a, b in itertools.pairwise(decisions))
    world = resolve_world("corners")
    tf = decode(msgs["/tf"][0][1], "tf2_msgs/msg/TFMessage").transforms[0]
    assert (tf.header.frame_id, tf.child_frame_id) == ("map", "base_link")
    assert math.isclose(tf.transform.translation.x, world.start.x, abs_tol=1e-9)
    assert math.isclose(tf.transform.translation.y, world.start.y, abs_tol=1e-9)
    assert math.isclose(2 * math.atan2(tf.transform.rotation.z, tf.transform.rotation.w), world.start.heading_rad)
    twists = [decode(data, "geometry_msgs/msg/Twist") for _, data in msgs["/cmd_vel"]]
    forward = [d["action_name"] == "forward" for d in decisions]
    assert [t.linear.x > 0 for t in twists] == forward
    odometry = [decode(data, "nav_msgs/msg/Odometry") for _, data in msgs["/odom"]]
    assert [t for t, _ in msgs["/odom"]] == [t for t, _ in msgs["/scan"]]
    first = odometry[0]
    assert (first.header.frame_id, first.child_frame_id) == ("map", "base_link")
    assert (first.pose.pose.position.x, first.pose.pose.position.y) == (
        tf.transform.translation.x,
        tf.transform.translation.y,
    )
    assert (first.pose.pose.orientation.z, first.pose.pose.orientation.w) == (
        tf.transform.rotation.z,
        tf.transform.rotation.w,
    )
    assert [(o.twist.twist.linear.x, o.twist.twist.angular.z) for o in odometry] == [
        (t.linear.x, t.angular.z) for t in twists
    ]
    scene = json.loads(msgs["/walls"][0][1])
    (entity,) = scene["entities"]
    assert entity["frame_id"] == "map" and len(entity["lines"]) == len(world.walls) + len(world.segments)
    assert [(p["x"], p["y"]) for p in entity["lines"][0]["points"]] == [tuple(map(float, p)) for p in world.boundary]


def test_record_refuses_many_runs_and_unwritable_paths(cli: CliServer, tmp_path: Path) -> None:
    many = cli.run("sim", "--all", "--record", str(tmp_path / "x.mcap"), cwd=ROOT)
    assert many.returncode == 2 and "--record takes one run" in many.stderr
    bad = tmp_path / "no" / "such" / "dir" / "run.mcap"
    done = cli.run("sim", "--world", "corners", "--impl", "python", "--max-time", "1", "--record", str(bad), cwd=ROOT)
    assert done.returncode == 2 and len(done.stderr.strip().splitlines()) == 1 and "--record" in done.stderr
    assert not bad.parent.exists()


def test_a_recorded_run_replays_to_the_same_actions(
    cli: CliServer, recorded: tuple[dict[str, Any], Path], tmp_path: Path
) -> None:
    summary, path = recorded
    done = cli.run("replay", str(path), "--impl", "python", "--out", str(tmp_path / "out"), "--json", cwd=ROOT)
    assert done.returncode == 0, done.stderr
    replayed = json.loads(done.stdout)
    assert replayed["scans"] == summary["scans"] and replayed["actions_sha256"] == summary["actions_sha256"]
    assert replayed["commands"] == {"compared": summary["scans"], "agree": summary["scans"], "disagree": 0}


@pytest.mark.parametrize("keep", [0.3, 0.9, 0.999])
def test_a_truncated_mcap_file_exits_2(
    cli: CliServer, recorded: tuple[dict[str, Any], Path], tmp_path: Path, keep: float
) -> None:
    data = recorded[1].read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: int(len(data) * keep)])
    done = cli.run("replay", str(cut), "--out", str(tmp_path / "out"), cwd=ROOT)
    assert done.returncode == 2 and len(done.stderr.strip().splitlines()) == 1, done.stderr
    assert done.stderr.startswith(f"{cut}: ") and "damaged or truncated" in done.stderr
    assert not (tmp_path / "out").exists()


def test_a_json_channel_is_the_wrong_type_for_a_scan(
    cli: CliServer, recorded: tuple[dict[str, Any], Path], tmp_path: Path
) -> None:
    done = cli.run("replay", str(recorded[1]), "--topic", "/walls", "--out", str(tmp_path / "out"), cwd=ROOT)
    assert done.returncode == 2 and "topic /walls is foxglove.SceneUpdate, not sensor_msgs/msg/LaserScan" in done.stderr


def test_the_header_profile_is_ros2(recorded: tuple[dict[str, Any], Path]) -> None:
    with recorded[1].open("rb") as f:
        header = make_reader(f).get_header()
    assert (header.profile, header.library) == ("ros2", "wallspec")


def test_record_asks_for_a_file_name_before_mcap(cli: CliServer, tmp_path: Path) -> None:
    path = tmp_path / ".mcap"
    done = cli.run("sim", "--world", "corners", "--impl", "python", "--max-time", "1", "--record", str(path), cwd=ROOT)
    assert done.returncode == 2 and done.stderr == (
        f"--record {path}: the file name is missing before .mcap — give a file name, e.g. run.mcap\n"
    )


@pytest.mark.parametrize("name", ["x.json", "run.bag", "run"])
def test_record_refuses_a_name_that_is_not_mcap(cli: CliServer, tmp_path: Path, name: str) -> None:
    path = tmp_path / name
    done = cli.run("sim", "--world", "corners", "--impl", "python", "--max-time", "1", "--record", str(path), cwd=ROOT)
    assert done.returncode == 2 and len(done.stderr.strip().splitlines()) == 1, done.stderr
    assert f"--record {path}: " in done.stderr and ".mcap" in done.stderr and "Traceback" not in done.stderr
    assert list(tmp_path.iterdir()) == []  # nothing written


finite = st.floats(-1e6, 1e6, allow_nan=False)
reading = st.one_of(st.floats(0.0, 100.0), st.just(math.inf), st.just(math.nan), st.just(0.0))


@settings(max_examples=60, deadline=None)
@given(
    t_s=st.floats(0.0, 1e6),
    pose=st.tuples(finite, finite, st.floats(-1e3, 1e3)),
    v=finite,
    omega=finite,
    ranges=st.lists(reading, min_size=1, max_size=400),
    rate_hz=st.sampled_from([5.0, 10.0, 40.0]),
)
def test_a_scans_messages_are_byte_for_byte_what_rosbags_serializes(
    t_s: float, pose: tuple[float, float, float], v: float, omega: float, ranges: list[float], rate_hz: float
) -> None:
    lidar = LidarConfig(rate_hz=rate_hz)
    sample = ScanSample(7, t_s, pose, np.asarray(ranges), 1, 2, 3, v, omega)
    expected = {
        topic: bytes(ROS2.serialize_cdr(msg, ROS_TYPES[topic])) for topic, msg in ros_messages(sample, lidar).items()
    }
    assert ScanLayouts(len(ranges), lidar).messages(sample) == expected

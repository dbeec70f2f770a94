"""`wallspec replay`: bags written with rosbags from a simulator run give back the simulator's
actions; recorded commands that differ are reported where they differ; bad bags exit 2."""

from __future__ import annotations

import csv
import json
import math
import shutil
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.conftest import ROOT
from tests.sim.conftest import paper_robot, paper_spec
from tests.support.bags import Laser, write_ros1_bag, write_ros2_bag
from tests.support.cli_server import CliServer
from wallspec.sim.controllers import controller, declared_motions
from wallspec.sim.mount import FrameTransform, MountError, mount_from_tf
from wallspec.sim.replay import ReplayError, SectorStepper, action_of, answering_commands
from wallspec.sim.rosbag_io import Command
from wallspec.sim.run import RunResult, ScanSample, SimConfig, simulate
from wallspec.sim.world import resolve_world

CONFIG = SimConfig()
ALL_TOPICS = ("/scan", "/tf", "/cmd_vel")


@dataclass(frozen=True)
class Run:
    result: RunResult
    samples: list[ScanSample]


@pytest.fixture(scope="module")
def run() -> Run:
    """30 s in the simple room with the generated C controller, every scan kept."""
    samples: list[ScanSample] = []
    ctl = controller("c", paper_spec(), ROOT / "generated", ROOT / "build")
    result = simulate(
        resolve_world("simple_room"),
        paper_robot(),
        ctl,
        impl="c",
        seed=3,
        max_time_s=30.0,
        config=CONFIG,
        on_scan=lambda s: samples.append(replace(s, ranges=s.ranges.copy())),
    )
    assert len(samples) == result.scans == 300
    assert len(set(result.action.tolist())) >= 2  # the run turns as well as drives
    return Run(result, samples)


def bag_of(
    kind: str, path: Path, samples: list[ScanSample], topics: tuple[str, ...] = ALL_TOPICS, laser: Laser | None = None
) -> Path:
    if kind == "ros1":
        return write_ros1_bag(path.with_suffix(".bag"), samples, CONFIG.lidar, topics, laser)
    return write_ros2_bag(path, samples, CONFIG.lidar, kind, topics, laser)


def replay_json(cli: CliServer, bag: Path, out: Path, *extra: str) -> tuple[int, dict[str, Any]]:
    done = cli.run("replay", str(bag), "--out", str(out), "--json", *extra, cwd=ROOT, timeout=300)
    assert done.stderr == "" or done.returncode != 2, done.stderr
    return done.returncode, json.loads(done.stdout)


@pytest.mark.parametrize("kind", ["sqlite3", "mcap", "ros1"])
def test_bag_round_trip_gives_the_simulators_actions(cli: CliServer, run: Run, tmp_path: Path, kind: str) -> None:
    bag = bag_of(kind, tmp_path / "bag", run.samples)
    out = tmp_path / "out"
    code, summary = replay_json(cli, bag, out)
    assert code == 0
    assert summary["scans"] == 300
    assert summary["actions_sha256"] == run.result.actions_sha256
    assert summary["commands"] == {"compared": 300, "agree": 300, "disagree": 0}
    with (out / "replay.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [int(r["action"]) for r in rows] == run.result.action.tolist()
    assert [int(r["k"]) for r in rows] == run.result.k.tolist()
    assert [int(r["k1"]) for r in rows] == run.result.k1.tolist()
    document = json.loads((out / "replay.json").read_text())
    assert [r["action"] for r in document["per_scan"]] == run.result.action.tolist()
    assert document["per_scan"][0]["fx"] == 0 and document["per_scan"][0]["k1"] == 1  # the spec's initial history
    assert np.allclose([r["t_s"] for r in document["per_scan"]], run.result.t, atol=1e-9)
    for name in ("k.png", "k.svg", "decisions.png", "decisions.svg"):
        assert (out / name).stat().st_size > 1000


def test_the_python_target_replays_the_same_actions(cli: CliServer, run: Run, tmp_path: Path) -> None:
    bag = bag_of("mcap", tmp_path / "bag", run.samples, ("/scan",))
    code, summary = replay_json(cli, bag, tmp_path / "out", "--impl", "python")
    assert code == 0 and summary["commands"] is None
    assert summary["actions_sha256"] == run.result.actions_sha256


def test_commands_that_differ_are_reported_where_they_differ(cli: CliServer, run: Run, tmp_path: Path) -> None:
    forward = paper_spec().action("forward")
    changed = [*[i for i in range(100, 300) if run.samples[i].action != forward.code][:5], 250]
    samples = [
        replace(s, v_mps=forward.v_mps, omega_radps=forward.omega_radps) if s.index in changed else s
        for s in run.samples
    ]
    bag = bag_of("sqlite3", tmp_path / "bag", samples)
    code, summary = replay_json(cli, bag, tmp_path / "out")
    assert code == 1
    expected = [i for i in changed if run.samples[i].action != forward.code]
    assert summary["commands"] == {"compared": 300, "agree": 300 - len(expected), "disagree": len(expected)}
    document = json.loads((tmp_path / "out" / "replay.json").read_text())
    assert [d["scan"] for d in document["disagreements"]] == expected
    assert {d["recorded"] for d in document["disagreements"]} == {"forward"}
    human = cli.run("replay", str(bag), "--out", str(tmp_path / "out2"), cwd=ROOT)
    assert human.returncode == 1
    assert f"{len(expected)} disagree" in human.stdout
    runs: list[list[int]] = []
    for i in expected:  # consecutive scans are listed as one span
        if runs and runs[-1][-1] == i - 1:
            runs[-1].append(i)
        else:
            runs.append([i])
    for span in runs:
        where = f"scan {span[0]} (" if len(span) == 1 else f"scans {span[0]}-{span[-1]} ("
        assert f"  {where}" in human.stdout
    assert human.stdout.count("recorded forward") == len(runs)


def test_a_missing_command_topic_means_nothing_to_compare(cli: CliServer, run: Run, tmp_path: Path) -> None:
    bag = bag_of("sqlite3", tmp_path / "bag", run.samples[:50], ("/scan",))
    done = cli.run("replay", str(bag), "--out", str(tmp_path / "out"), cwd=ROOT)
    assert done.returncode == 0, done.stderr
    assert "no /cmd_vel in the bag, nothing to compare" in done.stdout


def one_line_exit_2(cli: CliServer, bag: Path, out: Path, *extra: str) -> str:
    done = cli.run("replay", str(bag), "--out", str(out), *extra, cwd=ROOT)
    assert done.returncode == 2, (done.stdout, done.stderr)
    assert len(done.stderr.strip().splitlines()) == 1 and "Traceback" not in done.stderr, done.stderr
    assert not out.exists()  # nothing written
    return done.stderr.strip()


def test_a_missing_topic_exits_2_naming_the_topics_there(cli: CliServer, run: Run, tmp_path: Path) -> None:
    bag = bag_of("mcap", tmp_path / "bag", run.samples[:20])
    line = one_line_exit_2(cli, bag, tmp_path / "out", "--topic", "/front_scan")
    assert "no topic /front_scan" in line and "/scan (sensor_msgs/msg/LaserScan)" in line and "--topic" in line


@pytest.mark.parametrize(
    ("option", "topic", "wanted"),
    [("--topic", "/tf", "sensor_msgs/msg/LaserScan"), ("--cmd-topic", "/scan", "geometry_msgs/msg/Twist")],
)
def test_a_topic_of_the_wrong_type_exits_2(
    cli: CliServer, run: Run, tmp_path: Path, option: str, topic: str, wanted: str
) -> None:
    bag = bag_of("sqlite3", tmp_path / "bag", run.samples[:20])
    line = one_line_exit_2(cli, bag, tmp_path / "out", option, topic)
    assert f"topic {topic} is" in line and wanted in line and option in line


def truncate(path: Path, keep: float) -> None:
    data = path.read_bytes()
    path.write_bytes(data[: int(len(data) * keep)])


@pytest.mark.parametrize("kind", ["sqlite3", "mcap", "ros1"])
@pytest.mark.parametrize("keep", [0.5, 0.97])
def test_a_truncated_bag_exits_2(cli: CliServer, run: Run, tmp_path: Path, kind: str, keep: float) -> None:
    bag = bag_of(kind, tmp_path / "bag", run.samples[:100])
    files = [bag] if bag.is_file() else [p for p in bag.iterdir() if p.suffix in (".db3", ".mcap")]
    assert len(files) == 1
    truncate(files[0], keep)
    line = one_line_exit_2(cli, bag, tmp_path / "out")
    assert line.startswith(f"{bag}: ") and "damaged or truncated" in line


def test_not_a_bag_exits_2(cli: CliServer, tmp_path: Path) -> None:
    junk = tmp_path / "run.bag"
    junk.write_bytes(b"#ROSBAG V2.0\n" + bytes(range(256)) * 4)
    assert "damaged or truncated" in one_line_exit_2(cli, junk, tmp_path / "out")
    readme = one_line_exit_2(cli, ROOT / "README.md", tmp_path / "out")  # a file that is no bag at all
    assert readme.startswith(f"{ROOT / 'README.md'}: not a bag") and "damaged" not in readme
    assert ".mcap" in readme and "bag directory" in readme
    directory = tmp_path / "empty_dir"
    directory.mkdir()
    empty = one_line_exit_2(cli, directory, tmp_path / "out")
    assert empty.startswith(f"{directory}: not a bag: a directory with no metadata.yaml and no .mcap or .db3 file")
    assert "damaged" not in empty
    assert "no such file" in one_line_exit_2(cli, tmp_path / "nope", tmp_path / "out")


def test_a_bag_without_metadata_is_refused(cli: CliServer, run: Run, tmp_path: Path) -> None:
    bag = bag_of("mcap", tmp_path / "bag", run.samples[:20])
    (bag / "metadata.yaml").unlink()
    shutil.rmtree(tmp_path / "out", ignore_errors=True)
    assert one_line_exit_2(cli, bag, tmp_path / "out").startswith(f"{bag}: ")


def test_a_command_reads_back_as_the_action_that_moves_that_way() -> None:
    spec = paper_spec()
    motions = declared_motions(spec)  # forward (0.2, 0), right (0, -0.3), left (0, 0.3), stop (0, 0)
    names = {a.code: a.name for a in spec.actions}
    forward = spec.code("forward")

    def seen(v: float, omega: float, steered: int | None = None) -> str | None:
        code = action_of(Command(0.0, v, omega), motions, steered)
        return None if code is None else names[code]

    assert seen(0.15, 0.0) == "forward" and seen(0.2, 0.0005) == "forward"
    assert seen(0.0, -0.1) == "right" and seen(0.0, 0.3) == "left" and seen(0.0, 0.0) == "stop"
    assert seen(0.1, 0.3) is None  # no declared motion turns while driving on
    assert seen(-0.2, 0.0) is None and seen(math.nan, 0.0) is None and seen(0.0, math.inf) is None
    # Wall following steers forward: with it declared steered, any omega at v > 0 is forward.
    assert seen(0.2, 0.3, forward) == "forward" and seen(0.2, -0.05, forward) == "forward"
    assert seen(0.0, 0.3, forward) == "left" and seen(0.0, 0.0, forward) == "stop"
    assert seen(-0.2, 0.1, forward) is None


def test_each_scan_is_answered_by_the_first_command_before_the_next_scan() -> None:
    commands = [Command(t, 0.2, 0.0) for t in (0.05, 0.1, 0.12, 0.25)]
    answered = answering_commands(np.array([0.0, 0.1, 0.2, 0.3]), commands)
    assert answered == [commands[0], commands[1], commands[3], None]


def test_a_scan_longer_than_the_c_abi_takes_is_a_replay_error() -> None:
    stepper = SectorStepper(controller("c", paper_spec()))
    with pytest.raises(ReplayError, match=r"at most 65535 beams.* — replay it with --impl python"):
        stepper.step(np.full(70_000, 5.0), 0.0, 2 * math.pi / 70_000)
    python = SectorStepper(controller("python", paper_spec()))
    assert python.step(np.full(70_000, 5.0), 0.0, 2 * math.pi / 70_000).k == 1  # nothing near: clear


BACKWARDS = Laser(180.0, tf_static=(("base_link", "laser", 180.0),))


def test_a_lidar_mounted_backwards_replays_with_mount_yaw(cli: CliServer, run: Run, tmp_path: Path) -> None:
    bag = bag_of("sqlite3", tmp_path / "bag", run.samples, laser=replace(BACKWARDS, tf_static=()))
    code, blind = replay_json(cli, bag, tmp_path / "out0")
    assert code == 1 and blind["actions_sha256"] != run.result.actions_sha256  # beam 0 taken as ahead: wrong
    assert blind["mount"]["from"] == "none"
    code, summary = replay_json(cli, bag, tmp_path / "out", "--mount-yaw", "180")
    assert code == 0 and summary["actions_sha256"] == run.result.actions_sha256
    assert summary["commands"] == {"compared": 300, "agree": 300, "disagree": 0}
    assert summary["mount"] == {
        "yaw_deg": 180.0,
        "from": "--mount-yaw",
        "laser_frame": "laser",
        "base_frame": "base_link",
    }
    # -180° is the same mount, reported as given.
    human = cli.run("replay", str(bag), "--out", str(tmp_path / "out2"), "--mount-yaw", "-180", cwd=ROOT)
    assert human.returncode == 0 and "lidar mounted at yaw -180° (from --mount-yaw)" in human.stdout


@pytest.mark.parametrize("kind", ["sqlite3", "mcap", "ros1"])
@pytest.mark.parametrize(
    "laser",
    [BACKWARDS, Laser(90.0, "/laser", (("base_link", "mast", 120.0), ("mast", "/laser", -30.0)))],
    ids=["backwards", "chain-90"],
)
def test_tf_static_gives_the_mounting(cli: CliServer, run: Run, tmp_path: Path, kind: str, laser: Laser) -> None:
    bag = bag_of(kind, tmp_path / "bag", run.samples, (*ALL_TOPICS, "/tf_static"), laser)
    code, summary = replay_json(cli, bag, tmp_path / "out")
    assert code == 0 and summary["actions_sha256"] == run.result.actions_sha256
    assert summary["mount"]["from"] == "/tf_static"
    assert math.isclose(summary["mount"]["yaw_deg"] % 360, laser.yaw_deg, abs_tol=1e-6)
    # --mount-yaw overrides the bag: 0 takes beam 0 as ahead again.
    code, forced = replay_json(cli, bag, tmp_path / "out2", "--mount-yaw", "0")
    assert code == 1 and forced["mount"]["from"] == "--mount-yaw"


def test_a_tf_static_without_the_laser_frame_leaves_the_scan_as_it_is(cli: CliServer, run: Run, tmp_path: Path) -> None:
    unrotated = Laser(0.0, "laser", (("base_link", "camera", 90.0),))
    bag = bag_of("mcap", tmp_path / "bag", run.samples[:60], (*ALL_TOPICS, "/tf_static"), unrotated)
    code, summary = replay_json(cli, bag, tmp_path / "out")
    assert code == 0 and summary["mount"]["from"] == "none"


def test_a_tf_static_chain_that_misses_the_base_frame_exits_2(cli: CliServer, run: Run, tmp_path: Path) -> None:
    laser = Laser(180.0, tf_static=(("base_footprint", "laser", 180.0),))
    bag = bag_of("sqlite3", tmp_path / "bag", run.samples[:20], (*ALL_TOPICS, "/tf_static"), laser)
    line = one_line_exit_2(cli, bag, tmp_path / "out")
    assert "no chain of transforms to base_link" in line and "--base-frame" in line and "--mount-yaw" in line
    code, summary = replay_json(cli, bag, tmp_path / "out2", "--base-frame", "base_footprint")
    assert code == 0 and summary["mount"]["from"] == "/tf_static"


@pytest.mark.parametrize(("yaw", "shown"), [("nan", "nan"), ("1e300", "1e+300"), ("360.5", "360.5"), ("-361", "-361")])
def test_a_mount_yaw_that_is_no_angle_exits_2(cli: CliServer, run: Run, tmp_path: Path, yaw: str, shown: str) -> None:
    bag = bag_of("mcap", tmp_path / "bag", run.samples[:20])
    line = one_line_exit_2(cli, bag, tmp_path / "out", "--mount-yaw", yaw)
    assert line == f"--mount-yaw {shown} is not an angle within ±360° — give the lidar's yaw in degrees, e.g. 180"


def _yaw_quaternion(deg: float) -> tuple[float, float, float, float]:
    return (0.0, 0.0, math.sin(math.radians(deg) / 2), math.cos(math.radians(deg) / 2))


@settings(max_examples=100, deadline=None)
@given(st.lists(st.floats(-720.0, 720.0), min_size=1, max_size=5))
def test_a_chain_of_yaws_composes_to_their_sum(yaws: list[float]) -> None:
    frames = ["base_link", *(f"link{i}" for i in range(len(yaws) - 1)), "laser"]
    chain = [FrameTransform(frames[i], frames[i + 1], _yaw_quaternion(y)) for i, y in enumerate(yaws)]
    mount = mount_from_tf(reversed(chain), "base_link", "laser")
    difference = (mount.yaw_deg - sum(yaws) + 180.0) % 360.0 - 180.0
    assert mount.source == "/tf_static" and abs(difference) < 1e-6


@pytest.mark.parametrize("roll_deg", [180.0, 90.0, 11.0])
def test_a_tilted_laser_frame_is_refused(roll_deg: float) -> None:
    half = math.radians(roll_deg) / 2
    upside_down = FrameTransform("base_link", "laser", (math.sin(half), 0.0, 0.0, math.cos(half)))
    with pytest.raises(MountError, match=rf"tilted {roll_deg:.0f}° out of base_link's plane.* — .*--mount-yaw"):
        mount_from_tf([upside_down], "base_link", "laser")
    slight = FrameTransform(
        "base_link", "laser", (math.sin(math.radians(5.0) / 2), 0.0, 0.0, math.cos(math.radians(5.0) / 2))
    )
    assert mount_from_tf([slight], "base_link", "laser").source == "/tf_static"

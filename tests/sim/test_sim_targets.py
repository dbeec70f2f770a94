"""Every generated controller laps every built-in world, and they all act identically."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from tests.conftest import PAPER, run_cli
from tests.sim.conftest import lapping_worlds, paper_robot, paper_spec
from wallspec.sim.campaign import Faults
from wallspec.sim.controllers import controller, robot_from_spec
from wallspec.sim.geometry import point_segment_distances
from wallspec.sim.lidar import LidarConfig
from wallspec.sim.run import Blind, RunResult, SimConfig, simulate
from wallspec.sim.world import WALL_RADIUS_M, builtin_world, load_world
from wallspec.spec import Spec, load

JSON_KEYS = {
    "world",
    "impl",
    "lap_completed",
    "paper_lap_completed",
    "lap_time_s",
    "collisions",
    "path_length_m",
    "min_clearance_m",
    "wall_coverage",
    "sim_time_s",
    "wall_time_s",
    "real_time_factor",
    "steps",
    "actions_sha256",
    "lap_coverage",
    "coverage_threshold",
}


@pytest.mark.sim_lap
@pytest.mark.parametrize("world", lapping_worlds())
def test_python_c_and_rust_lap_with_identical_actions(world: str) -> None:
    runs = {
        impl: simulate(
            builtin_world(world), paper_robot(), controller(impl, paper_spec()), impl=impl, seed=0, max_time_s=900.0
        )
        for impl in ("python", "c", "rust")
    }
    for impl, r in runs.items():
        assert r.lap_completed and r.collisions == 0, (impl, r.summary())
    assert len({r.actions_sha256 for r in runs.values()}) == 1


def test_sim_json_has_the_pinned_keys() -> None:
    result = run_cli("sim", "--world", "simple_room", "--impl", "c", "--json")
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    assert data["spec_sha256"] == paper_spec().sha256 and data["spec"] == "spec/wall_following.yaml"
    (run,) = data["runs"]
    assert set(run) >= JSON_KEYS and run["lap_completed"] is True and run["impl"] == "c"


def test_sim_without_a_lap_exits_1() -> None:
    result = run_cli("sim", "--world", "corners", "--impl", "python", "--max-time", "20", "--json")
    assert result.returncode == 1 and json.loads(result.stdout)["runs"][0]["lap_completed"] is False


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (("--world", "atlantis", "--impl", "c"), "atlantis"),
        (("--world", "corners", "--impl", "java"), "java"),
        (("--world", "corners"), "--impl is required"),
        (("--impl", "c"), "--world is required"),
        (("--world", "corners", "--impl", "c", "--max-time", "nan"), "--max-time"),
        (("--world", "corners", "--impl", "c", "--max-time", "inf"), "--max-time"),
        (("--world", "corners", "--impl", "c", "--max-time", "-1"), "--max-time"),
        (("--world", "corners", "--impl", "c", "--seed", "-1"), "--seed"),
        (("--campaign", "-3"), "--campaign"),
        (("--campaign", "2", "--world", "corners"), "No such option: --world"),  # a campaign draws its rooms
        (("--world", "corners", "--impl", "c", "--lap-coverage", "0"), "--lap-coverage"),
        (("--world", "corners", "--impl", "c", "--lap-coverage", "1.01"), "--lap-coverage"),
        (("--campaign", "2", "--lap-coverage", "0.8"), "No such option: --lap-coverage"),  # it uses 0.9
    ],
)
def test_sim_bad_input_exits_2(args: tuple[str, ...], words: str) -> None:
    result = run_cli("sim", *args)
    assert result.returncode == 2 and words in result.stderr and "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1, result.stderr


def test_an_invalid_world_file_is_one_line(tmp_path: Path) -> None:
    world = tmp_path / "bow-tie.yaml"
    world.write_text("name: bow\nwalls:\n  - [[0, 0], [4, 4], [4, 0], [0, 4]]\nstart: {x: 1, y: 2, heading_deg: 0}\n")
    result = run_cli("sim", "--world", str(world), "--impl", "c")
    assert result.returncode == 2 and len(result.stderr.strip().splitlines()) == 1, result.stderr
    assert result.stderr.startswith(f"{world}:3:")


def test_sim_plots_are_written(tmp_path: Path) -> None:
    result = run_cli("sim", "--world", "simple_room", "--impl", "rust", "--plot", str(tmp_path))
    assert result.returncode == 0
    names = {p.name for p in tmp_path.iterdir()}
    for figure in ("trajectory", "k", "decisions"):
        assert {f"simple_room_rust_{figure}.png", f"simple_room_rust_{figure}.svg"} <= names


def run_reference(max_time_s: float, config: SimConfig) -> RunResult:
    """The paper spec's reference controller in simple_room, from seed 0."""
    return simulate(
        builtin_world("simple_room"),
        paper_robot(),
        controller("reference", paper_spec()),
        impl="reference",
        seed=0,
        max_time_s=max_time_s,
        config=config,
    )


def test_blinded_sector_reads_as_blocked_for_one_second() -> None:
    r = run_reference(5.0, SimConfig(blind=Blind("front", at_s=2.0, duration_s=1.0)))
    window = (r.t >= 2.0) & (r.t < 3.0)
    front_blocked = [st.id for st in paper_spec().states if dict(st.cubes[0]).get("front")]
    assert np.isin(r.k[window], front_blocked).all()  # no valid front beam: treated as blocked
    assert not np.isin(r.k[r.t < 2.0], front_blocked).all()


def test_latency_delays_the_perception_by_one_scan() -> None:
    a = run_reference(3.0, SimConfig(stop_at_lap=False))
    b = run_reference(3.0, SimConfig(stop_at_lap=False, latency_scans=1))
    # Until the delayed actions change the path, the late run sees what the prompt one saw a scan earlier.
    same = int(np.argmax(np.any(a.pose[1:] != b.pose[1:], axis=1))) or len(a.t) - 1
    assert np.array_equal(b.k[1:same], a.k[: same - 1])


def test_faults_are_validated() -> None:
    for bad in ({"noise_std_m": -0.01}, {"dropout": 0.9}, {"latency_scans": 5}):
        with pytest.raises(ValueError):
            Faults(**bad)


def test_campaign_saves_failures_as_replayable_worlds(tmp_path: Path) -> None:
    result = run_cli(
        "sim",
        "--campaign",
        "3",
        "--seed",
        "2",
        "--impl",
        "c",
        "--noise",
        "0.02",
        "--dropout",
        "0.05",
        "--blind",
        "left",
        "--latency",
        "1",
        "--max-time",
        "30",
        "--out",
        str(tmp_path),
        "--plots",
        "failed",
    )
    assert result.returncode == 0, result.stderr
    data = json.loads((tmp_path / "campaign.json").read_text())
    assert data["targets"]["c"]["rooms"] == 3 and data["targets"]["c"]["collisions"] == 0
    assert data["faults"] == {"noise_std_m": 0.02, "dropout": 0.05, "blind_sector": "left", "latency_scans": 1}
    failed = [run for run in data["runs"] if not run["lap_completed"]]
    assert len(failed) == 3  # 30 s is too short for any lap: every room is saved
    for run in failed:
        replay = load_world(run["world_file"])
        assert replay.name == f"room-{run['seed']}"
        assert (tmp_path / "failures" / f"room-{run['seed']}_c_trajectory.png").exists()


def test_campaign_rejects_an_unknown_sector(tmp_path: Path) -> None:
    result = run_cli("sim", "--campaign", "1", "--blind", "back", "--out", str(tmp_path))
    assert result.returncode == 2 and "no sector 'back'" in result.stderr


@pytest.mark.parametrize("impl", ["python", "c"])
def test_the_follow_distance_comes_from_the_spec(tmp_path: Path, impl: str) -> None:
    # Only the spec changes: the generated command keeps the robot nearer the wall.
    text = Path(PAPER).read_text(encoding="utf-8")
    edited = text.replace("  follow_distance_m: 0.7 ", "  follow_distance_m: 0.5 ")
    assert edited != text
    (tmp_path / "near.yaml").write_text(edited, encoding="utf-8")
    cfg = SimConfig(lidar=LidarConfig(noise_std_m=0.0, dropout=0.0), stop_at_lap=False)
    world = builtin_world("simple_room")
    segments = world.wall_segments()

    def wall_distance(spec: Spec) -> tuple[str, float]:
        r = simulate(world, robot_from_spec(spec), controller(impl, spec), impl=impl, seed=0, max_time_s=60.0,
                     config=cfg)
        assert r.collisions == 0
        centre = np.array([point_segment_distances(p[None, :], segments).min() for p in r.pose[r.t > 20.0, :2]])
        return r.actions_sha256, float(np.median(centre)) - WALL_RADIUS_M

    paper, near = wall_distance(paper_spec()), wall_distance(load(tmp_path / "near.yaml"))
    assert paper[0] != near[0]
    assert paper[1] == pytest.approx(0.7, abs=0.03)
    assert near[1] == pytest.approx(0.5, abs=0.03)

"""Each failure reason on a world built for it, from a real closed-loop run."""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Callable
from pathlib import Path

import pytest

from tests.sim.conftest import straight_ahead
from wallspec.sim.campaign import Faults
from wallspec.sim.controllers import controller, declared_motions, robot_from_spec
from wallspec.sim.diagnose import REASONS, Diagnosis, diagnose
from wallspec.sim.run import RunResult, simulate
from wallspec.sim.world import World, builtin_world, load_world, parse_world
from wallspec.spec import load

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "spec" / "wall_following.yaml"
BOX = """name: box
walls:
  - [[0, 0], [4, 0], [4, 4], [0, 4]]
start: {x: 2.0, y: 2.0, heading_deg: 0}
"""


def _spec_with_every_cell(tmp_path: Path, action: str) -> Path:
    """The paper spec with every Table 1 cell set to one action (and no tie-breaks needed), and
    without its motion block: forward drives straight ahead, no wall steers it."""
    text = straight_ahead(tmp_path).read_text(encoding="utf-8")
    head, table = text.split("\ntable:\n", 1)
    table, tail = table.split("\n\n", 1)
    rows = re.sub(r"^(    [1-8]): \[.*\]$", rf"\1: [{', '.join([action] * 8)}]", table, flags=re.M)
    assert rows.count(action) == 64
    path = tmp_path / f"all_{action}.yaml"
    # without the collision guard, so that driving into a wall is what the rules alone do
    path.write_text(f"{head}\ntable:\n{rows}\n\n{tail}\nsafety:\n  guard: false\n", encoding="utf-8")
    return path


# The sensing before the measured sweep: front ±30°, sides to ±120°, bearing gain 0.5.
BEFORE_THE_SWEEP = (
    ("{name: front, from_deg: -25, to_deg: 25}", "{name: front, from_deg: -30, to_deg: 30}"),
    ("{name: left, from_deg: 25, to_deg: 180}", "{name: left, from_deg: 30, to_deg: 120}"),
    ("{name: right, from_deg: -180, to_deg: -25}", "{name: right, from_deg: -120, to_deg: -30}"),
    ("gain_bearing: 1.0 ", "gain_bearing: 0.5 "),
)


def _before_the_sweep(tmp_path: Path) -> Path:
    """The paper spec with the sensing it had before the sweep; room-6 dithers under it (the
    measured sensing does not dither there), so it stays the world built for dithering."""
    text = PAPER.read_text(encoding="utf-8")
    for old, new in BEFORE_THE_SWEEP:
        assert text.count(old) == 1, f"{old!r} is not in the paper spec once"
        text = text.replace(old, new)
    path = tmp_path / "before_the_sweep.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def _run(
    spec_path: Path, world: World, seed: int, max_time_s: float, *, stuck_watch: bool = True
) -> tuple[RunResult, Diagnosis | None]:
    spec = load(spec_path)
    robot = robot_from_spec(spec)
    ctl = controller("reference", spec)
    config = Faults(0, 0).config(seed)
    if not stuck_watch:
        config = dataclasses.replace(config, stuck_after_s=None)
    r = simulate(world, robot, ctl, impl="reference", seed=seed, max_time_s=max_time_s, config=config)
    return r, diagnose(r, world, declared_motions(spec))


def test_collision_driving_straight_into_a_wall(tmp_path: Path) -> None:
    r, why = _run(_spec_with_every_cell(tmp_path, "forward"), parse_world(BOX), 0, 30)
    assert why is not None and why.reason == "collision"
    assert 0 < why.at_s < 10  # 1.82 m to the wall at 0.2 m/s: contact after about 9 s
    assert r.contacts[int(why.at_s * 10)] > 0 and r.contacts[int(why.at_s * 10) - 1] == 0


def test_spinning_turning_on_the_spot(tmp_path: Path) -> None:
    _, why = _run(_spec_with_every_cell(tmp_path, "left"), parse_world(BOX), 0, 60)
    assert why is not None and why.reason == "spinning" and why.at_s == 0.0


@pytest.mark.parametrize(
    ("room", "variant", "reason", "window", "stuck_watch"),
    [
        ("room-6", _before_the_sweep, "dithering", (60, 120), True),
        # straight ahead settles on a cycle there that skips the start and, on old ground and
        # going no further round the wall, ends as stuck at about 419 s; without the watch it
        # is never back
        ("room-19", straight_ahead, "stuck", (360, 480), True),
        ("room-19", straight_ahead, "never_back", (150, 300), False),
    ],
)
def test_reasons_in_the_hard_rooms(
    tmp_path: Path,
    room: str,
    variant: Callable[[Path], Path],
    reason: str,
    window: tuple[float, float],
    stuck_watch: bool,
) -> None:
    world = load_world(ROOT / "sim" / "worlds" / "hard" / f"{room}.yaml")
    _, why = _run(variant(tmp_path), world, int(room.split("-")[1]), 600, stuck_watch=stuck_watch)
    assert why is not None and why.reason == reason
    assert window[0] < why.at_s < window[1]


def test_wall_following_laps_the_room_that_straight_ahead_misses() -> None:
    """room-48 defeated the straight-ahead motion; following the wall laps it honestly."""
    r, why = _run(PAPER, load_world(ROOT / "sim" / "worlds" / "hard" / "room-48.yaml"), 48, 600)
    assert why is None and r.lap_completed and r.collisions == 0


def test_timeout_before_one_boundary_length() -> None:
    r, why = _run(PAPER, builtin_world("simple_room"), 0, 20)
    assert why is not None and why.reason == "timeout" and why.at_s == pytest.approx(r.t[-1])


def test_incomplete_coverage_when_the_verdict_refuses_a_closed_lap() -> None:
    """A lap verdict with a coverage requirement can say no where the lap closed: the reason
    is then incomplete_coverage, at the lap's time (the verdict is taken from the run)."""
    world = builtin_world("simple_room")
    r, why = _run(PAPER, world, 0, 900)
    assert why is None and r.lap_index is not None
    refused = dataclasses.replace(r, lap_completed=False)
    why = diagnose(refused, world, declared_motions(load(PAPER)))
    assert why is not None and why.reason == "incomplete_coverage" and why.at_s == pytest.approx(r.t[r.lap_index])


def test_every_reason_is_documented() -> None:
    import wallspec.sim.diagnose as module

    assert module.__doc__ is not None
    for reason in REASONS:
        assert f"``{reason}``" in module.__doc__

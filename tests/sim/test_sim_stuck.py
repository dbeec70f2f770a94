"""Stuck is a failure, found early (sim.laps.StuckWatch): on a world built for it
(tests/fixtures/worlds/stuck_pillar.yaml), a robot dithering in place and one circling the
pillar end as stuck a minute in, not at --max-time; the paper's rule base laps it, uncut."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from tests.sim.conftest import FORWARD, LEFT, RIGHT, paper_robot, paper_spec
from wallspec.sim.campaign import Faults
from wallspec.sim.controllers import controller, declared_motions
from wallspec.sim.diagnose import diagnose
from wallspec.sim.geometry import FloatArray
from wallspec.sim.laps import STUCK_AFTER_S
from wallspec.sim.robot import Controller, Ticker
from wallspec.sim.run import RunResult, SimConfig, simulate
from wallspec.sim.survey import classify_run
from wallspec.sim.world import World, load_world

WORLD = Path(__file__).resolve().parents[1] / "fixtures" / "worlds" / "stuck_pillar.yaml"
MAX_TIME_S = 600.0


class Dither:
    """Turns left, then right, one scan each, on the spot."""

    def __init__(self) -> None:
        self.scans = 0

    def tick(self, ranges_m: FloatArray, angle_min: float, angle_increment: float) -> tuple[int, int, float, float]:
        self.scans += 1
        return (1, LEFT, 0.0, 0.3) if self.scans % 2 else (1, RIGHT, 0.0, -0.3)


class Circle:
    """Drives a 2 m circle clockwise from the start: round the pillar, for ever."""

    def tick(self, ranges_m: FloatArray, angle_min: float, angle_increment: float) -> tuple[int, int, float, float]:
        return (1, FORWARD, 0.2, -0.1)


def world() -> World:
    return load_world(WORLD)


def run(ctl: Controller | Ticker, config: SimConfig | None = None) -> RunResult:
    cfg = config or Faults(0, 0).config(0)
    return simulate(world(), paper_robot(), ctl, impl="test", seed=0, max_time_s=MAX_TIME_S, config=cfg)


def test_dithering_in_place_ends_as_stuck_after_a_minute() -> None:
    r = run(Dither())
    assert r.stuck_at_s is not None and STUCK_AFTER_S <= r.stuck_at_s <= STUCK_AFTER_S + 1.0
    assert r.sim_time_s <= STUCK_AFTER_S + 1.0 < MAX_TIME_S  # ended at once: simulation time saved
    assert not r.lap_completed and classify_run(r) == "stuck" and r.summary()["stuck_at_s"] == r.stuck_at_s
    why = diagnose(r, world(), declared_motions(paper_spec()))
    assert why is not None and why.reason == "dithering"  # the finer reason, with its own time


def test_circling_the_pillar_ends_as_stuck_though_it_keeps_moving() -> None:
    r = run(Circle())
    # the first time round (63 s) is new ground; a minute after it, it is stuck
    assert r.stuck_at_s is not None and 2 * STUCK_AFTER_S <= r.stuck_at_s < 2 * STUCK_AFTER_S + 10
    assert r.path_length_m > 20.0  # a rule on distance driven would not call it stuck
    assert classify_run(r) == "stuck"
    why = diagnose(r, world(), declared_motions(paper_spec()))
    assert why is not None and why.reason == "stuck" and why.at_s == r.stuck_at_s


def test_without_the_watch_the_same_run_goes_to_max_time() -> None:
    r = run(Dither(), dataclasses.replace(Faults(0, 0).config(0), stuck_after_s=None))
    assert r.stuck_at_s is None and r.sim_time_s == pytest.approx(MAX_TIME_S, abs=0.2)
    assert classify_run(r) != "stuck"


@pytest.mark.parametrize("faults", [Faults(0, 0), Faults(0.02, 0.05)])
def test_the_paper_laps_the_room_uncut(faults: Faults) -> None:
    spec = paper_spec()
    watched = run(controller("python", spec), faults.config(0))
    unwatched = run(controller("python", spec), dataclasses.replace(faults.config(0), stuck_after_s=None))
    assert watched.lap_completed and watched.stuck_at_s is None
    assert watched.actions_sha256 == unwatched.actions_sha256


def test_a_stuck_after_that_is_not_positive_is_refused() -> None:
    with pytest.raises(ValueError, match="stuck_after_s must be positive"):
        SimConfig(stuck_after_s=0.0)

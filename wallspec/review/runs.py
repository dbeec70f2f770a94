"""The paired runs of a review: every world with OLD's and NEW's controller, same seed, same
faults, one implementation, on both cores. A worker runs both specs in one world, so it knows
at once whether the room flipped, and keeps the per-scan traces only of flipped rooms."""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np

from wallspec.sim.campaign import Faults
from wallspec.sim.controllers import controller, declared_motions, follow_distance, robot_from_spec
from wallspec.sim.diagnose import diagnose
from wallspec.sim.executor import Executor, open_executor
from wallspec.sim.follower import IMPL as FOLLOWER
from wallspec.sim.follower import WallFollower, follower_from_spec
from wallspec.sim.oracle import lappability
from wallspec.sim.rooms import random_room_info
from wallspec.sim.run import RunResult, coverage_reach, simulate
from wallspec.sim.world import World, dump_world, resolve_world
from wallspec.spec import Spec, load

from .cells import as_rows, fired

TRACE = ("t", "k", "k1", "action", "fx")


@dataclass(frozen=True)
class Place:
    """A world of the review: a built-in name or world file (``world``), or a random room (``room``)."""

    world: str | None = None
    room: int | None = None

    @property
    def label(self) -> str:
        return self.world if self.world is not None else f"room-{self.room}"


@dataclass(frozen=True)
class PairJob:
    place: Place
    seed: int
    specs: tuple[str, str]
    impl: str
    faults: Faults
    max_time_s: float
    generated: str
    build: str
    follower: bool = False  # also run the built-in wall follower (NEW's distance and limits)


@cache
def _spec(path: str) -> Spec:
    return load(path)


def _world(place: Place, spec: Spec) -> World:
    radius = robot_from_spec(spec).radius_m
    if place.room is not None:
        return random_room_info(place.room, robot_radius_m=radius)[0]
    assert place.world is not None
    return resolve_world(place.world, robot_radius_m=radius)


def _side(result: RunResult, world: World, spec: Spec) -> dict[str, Any]:
    why = diagnose(result, world, declared_motions(spec))
    keys = (
        "lap_completed",
        "paper_lap_completed",
        "lap_time_s",
        "collisions",
        "guard_scans",
        "wall_coverage",
        "sim_time_s",
    )
    return {
        **{k: getattr(result, k) for k in keys},
        "actions_sha256": result.actions_sha256,
        "cells": as_rows(fired(result, spec)),
        "failure": why.as_json() if why else None,
    }


def trace(result: RunResult) -> dict[str, np.ndarray[Any, Any]]:
    """The per-scan log the flipped-room figures need."""
    return {"pose": result.pose, **{name: getattr(result, name) for name in TRACE}}


def run_pair(job: PairJob) -> dict[str, Any]:
    """One world with both specs (in a worker process)."""
    sides, results = [], []
    world = _world(job.place, _spec(job.specs[0]))
    for path in job.specs:
        spec = _spec(path)
        ctl = controller(job.impl, spec, Path(job.generated), Path(job.build))
        r = simulate(
            world,
            robot_from_spec(spec),
            ctl,
            impl=job.impl,
            seed=job.seed,
            max_time_s=job.max_time_s,
            config=job.faults.config(job.seed),
        )
        results.append(r)
        sides.append(_side(r, world, spec))
    new = _spec(job.specs[1])
    robot = robot_from_spec(new)
    ceiling = lappability(world, follow_distance(new), coverage_reach(robot), robot_radius_m=robot.radius_m)
    record: dict[str, Any] = {
        "world": job.place.label,
        "seed": job.seed,
        "lappable": ceiling.lappable,
        "uncovered": ceiling.motion.causes(),
        "old": sides[0],
        "new": sides[1],
    }
    if job.follower:
        r = simulate(
            world, robot, WallFollower(follower_from_spec(new, robot.radius_m)), impl=FOLLOWER, seed=job.seed,
            max_time_s=job.max_time_s, config=job.faults.config(job.seed),
        )
        record[FOLLOWER] = {k: getattr(r, k) for k in ("lap_completed", "lap_time_s", "collisions", "wall_coverage")}
    record["flipped"] = sides[0]["lap_completed"] != sides[1]["lap_completed"]
    if record["flipped"]:
        record["traces"] = [trace(r) for r in results]
        record["world_yaml"] = dump_world(world)
    return record


def run_pairs(
    specs: tuple[Spec, Spec],
    places: Sequence[Place],
    seeds: Sequence[int],
    impl: str,
    faults: Faults,
    max_time_s: float,
    *,
    generated: Path,
    build: Path,
    executor: Executor | None = None,
    progress: Callable[[int, int], None] | None = None,
    follower: bool = False,
) -> list[dict[str, Any]]:
    """Every place x both specs (and the follower, if asked); the records in place order.
    ``executor``: the campaign's (a local pool on all cores when None)."""
    for spec in specs:  # build each native target once, before the workers start
        controller(impl, spec, generated, build)
    jobs = [
        PairJob(
            place, seed, (specs[0].path, specs[1].path), impl, faults, max_time_s, str(generated), str(build), follower
        )
        for place, seed in zip(places, seeds, strict=True)
    ]
    records = []
    with open_executor() if executor is None else _borrowed(executor) as pool:
        for done, record in enumerate(pool.map(run_pair, jobs), start=1):
            records.append(record)
            if progress is not None:
                progress(done, len(jobs))
    return records


@contextmanager
def _borrowed(executor: Executor) -> Iterator[Executor]:
    """An executor the caller owns and closes."""
    yield executor

"""The paired runs of a review: every world with OLD's and NEW's controller, same seed, same
faults, one implementation, on both cores. A worker runs both specs in one world, so it knows
at once whether the room flipped, and keeps the per-scan traces only of flipped rooms."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from wallspec.sim.campaign import Faults
from wallspec.sim.controllers import declared_motions, follow_distance, robot_from_spec
from wallspec.sim.diagnose import diagnose
from wallspec.sim.executor import Executor
from wallspec.sim.follower import IMPL as FOLLOWER
from wallspec.sim.jobs import Place, RoomJob, TargetCode, prepared, run_room, target_code
from wallspec.sim.oracle import lappability
from wallspec.sim.run import RunResult, coverage_reach
from wallspec.sim.world import World, dump_world
from wallspec.spec import Spec

from .cells import as_rows, fired

TRACE = ("t", "k", "k1", "action", "fx")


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


Pair = tuple[RoomJob, RoomJob]  # OLD's and NEW's run of one place


def run_pair(pair: Pair, *, follower: bool = False) -> dict[str, Any]:
    """One place with both specs (in a worker process); ``follower``: also the built-in wall
    follower, with NEW's distance and limits."""
    sides, results = [], []
    for job in pair:
        ran = run_room(job)
        results.append(ran.result)
        sides.append(_side(ran.result, ran.world, job.spec))
    world, new = ran.world, pair[1]
    robot = robot_from_spec(new.spec)
    ceiling = lappability(world, follow_distance(new.spec), coverage_reach(robot), robot_radius_m=robot.radius_m)
    record: dict[str, Any] = {
        "world": new.place.label,
        "seed": new.seed,
        "lappable": ceiling.lappable,
        "uncovered": ceiling.motion.causes(),
        "old": sides[0],
        "new": sides[1],
    }
    if follower:
        r = run_room(replace(new, target=TargetCode(FOLLOWER))).result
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
    executor: Executor,
    progress: Callable[[int, int], None] | None = None,
    follower: bool = False,
) -> list[dict[str, Any]]:
    """Every place x both specs (and the follower, if asked) on ``executor``; the records in
    place order."""
    codes = [target_code(impl, spec, generated, build) for spec in specs]
    pairs: list[Pair] = []
    for place, seed in zip(places, seeds, strict=True):
        old, new = (RoomJob(spec, code, place, seed, max_time_s, faults.config(seed))
                    for spec, code in zip(specs, codes, strict=True))
        pairs.append((old, new))
    prepared([job for pair in pairs[:1] for job in pair])  # each target built once, before the workers start
    records = []
    for done, record in enumerate(executor.map(partial(run_pair, follower=follower), pairs), start=1):
        records.append(record)
        if progress is not None:
            progress(done, len(pairs))
    return records

"""Campaigns: many seeded random rooms, each run by every target under sensor faults.

Both cores are used (one process per core); each worker loads the spec and the targets once
and reuses them for all its jobs. Failing runs are saved as world files with a replay command,
so each one can be replayed with ``wallspec sim --world FILE``; their plots are drawn only when
asked (``plots``: ``none``, the default, ``failed``, or ``all``, which also plots every lap),
because drawing them costs about half as much as simulating. The output directory is written
all at once when the campaign ends (staged, then swapped in), so an interrupted campaign leaves
the previous one intact and rooms of two campaigns never mix.
"""

from __future__ import annotations

import json
import math
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, replace
from functools import cache
from pathlib import Path
from typing import Any, Literal

from wallspec.codegen.writer import write_tree
from wallspec.sim.controllers import TargetController, controller, follow_distance, robot_from_spec
from wallspec.sim.executor import open_executor
from wallspec.sim.follower import IMPL as FOLLOWER
from wallspec.sim.follower import WallFollower, follower_from_spec
from wallspec.sim.lidar import LidarConfig
from wallspec.sim.oracle import Lappability, lappability
from wallspec.sim.robot import LIDAR_DROPOUT, LIDAR_NOISE_M, Controller, Ticker
from wallspec.sim.rooms import random_room_info
from wallspec.sim.run import Blind, RunResult, SimConfig, coverage_reach, simulate
from wallspec.sim.survey import RoomRun, room_run, summarize
from wallspec.sim.world import World, dump_world
from wallspec.spec import Spec, load
from wallspec.spec.jsonable import finite
from wallspec.spec.project import build_dir, generated_dir
from wallspec.verify.targets import Target, load_target

Plots = Literal["none", "failed", "all"]
PLOTS: tuple[Plots, ...] = ("none", "failed", "all")
FILES = "_files"  # a record's files (path in the output -> bytes), taken out before the summary
# All a campaign writes: SUMMARY, and in FAILURES and LAPS world files and plots (sim.plots.FORMATS).
SUMMARY, FAILURES, LAPS = "campaign.json", "failures", "laps"
OUTPUT_SUFFIXES = (".yaml", ".png", ".svg")


def not_written_by_a_campaign(out_dir: Path) -> list[str]:
    """Entries of an earlier campaign's output that no campaign writes (sorted), which writing
    the next one there would delete."""
    found = []
    for entry in sorted(out_dir.iterdir()):
        if entry.name == SUMMARY and entry.is_file():
            continue
        if entry.name in (FAILURES, LAPS) and entry.is_dir() and not entry.is_symlink():
            found += [
                str(f.relative_to(out_dir))
                for f in sorted(entry.rglob("*"))
                if f.is_symlink() or not (f.is_file() and f.suffix in OUTPUT_SUFFIXES and f.parent == entry)
            ]
            continue
        found.append(entry.name)
    return found


@dataclass(frozen=True)
class Faults:
    """The sensor faults of a run: by default the simulator's ordinary lidar imperfections."""

    noise_std_m: float = LIDAR_NOISE_M
    dropout: float = LIDAR_DROPOUT
    blind_sector: str | None = None  # blinded for one second, at a time drawn from the room seed
    latency_scans: int = 0

    def __post_init__(self) -> None:
        if not 0.0 <= self.noise_std_m <= 0.05:
            raise ValueError(f"noise {self.noise_std_m} m: use 0 to 0.05 m (sigma)")
        if not 0.0 <= self.dropout <= 0.5:
            raise ValueError(f"dropout {self.dropout}: use a fraction from 0 to 0.5")
        if self.latency_scans not in (0, 1, 2):
            raise ValueError(f"latency {self.latency_scans}: use 0, 1 or 2 scans")

    def config(self, seed: int) -> SimConfig:
        blind = Blind(self.blind_sector, at_s=10.0 + (seed * 7919) % 60) if self.blind_sector else None
        lidar = LidarConfig(noise_std_m=self.noise_std_m, dropout=self.dropout)
        return SimConfig(lidar=lidar, blind=blind, latency_scans=self.latency_scans)

    def replay_command(self, spec: str, world: str, impl: str, seed: int, max_time_s: float) -> str:
        """The `wallspec sim` command that runs the same room again under these faults."""
        return (
            f"wallspec sim --world {world} --impl {impl} --spec {spec} --seed {seed} --max-time {max_time_s:g} "
            f"--noise {self.noise_std_m:g} --dropout {self.dropout:g}"
            + (f" --blind {self.blind_sector}" if self.blind_sector else "")
            + (f" --latency {self.latency_scans}" if self.latency_scans else "")
        )


@dataclass(frozen=True)
class Job:
    spec_path: str
    impl: str
    seed: int
    faults: Faults
    max_time_s: float
    failures_dir: str | None  # where a failing room's world file will be, or None to keep none
    generated: str
    build: str
    plots: Plots = "none"
    caster: Literal["compiled", "numpy"] = "compiled"  # "numpy": the reference lidar (bench baseline)


@cache
def _worker_spec(path: str) -> Spec:
    """The spec, loaded once per worker process."""
    return load(path)


@cache
def _worker_target(impl: str, spec_path: str, generated: str, build: str) -> Target:
    """A target, loaded once per worker process; each job steps a fresh controller of it."""
    return load_target(impl, _worker_spec(spec_path), Path(generated), Path(build))


@cache
def room_ceiling(world: World, distance_m: float, reach_m: float, radius_m: float) -> Lappability:
    """The oracle's verdict on a room (computed once per worker and room: every target of a
    campaign runs the same room)."""
    return lappability(world, distance_m, reach_m, robot_radius_m=radius_m)


def spec_ceiling(spec: Spec, world: World) -> Lappability:
    """The oracle's verdict on a room at the spec's follow distance and coverage reach."""
    robot = robot_from_spec(spec)
    return room_ceiling(world, follow_distance(spec), coverage_reach(robot), robot.radius_m)


def worker_controller(impl: str, spec_path: str, generated: str, build: str) -> Controller | Ticker:
    """A fresh controller: the built-in follower, or an implementation of the spec."""
    spec = _worker_spec(spec_path)
    if impl == FOLLOWER:
        return WallFollower(follower_from_spec(spec, robot_from_spec(spec).radius_m))
    target = _worker_target(impl, spec_path, generated, build)
    return TargetController(target, target.controller())


def _plot(result: RunResult, world: World, folder: str, spec: Spec) -> dict[str, bytes]:
    """The run's plots as files under ``folder`` (relative), drawn in a scratch directory of
    this worker: a worker on another machine returns them instead of writing them."""
    from wallspec.sim.plots import plot_run  # matplotlib is imported only when plotting

    with tempfile.TemporaryDirectory(prefix="wallspec-plots-") as scratch:
        paths = plot_run(result, world, scratch, {a.code: a.name for a in spec.actions})
        return {f"{folder}/{p.name}": p.read_bytes() for p in paths}


def run_job(job: Job) -> dict[str, Any]:
    """One room with one target (runs in a worker process)."""
    spec = _worker_spec(job.spec_path)
    robot = robot_from_spec(spec)
    world, info = random_room_info(job.seed, robot_radius_m=robot.radius_m)
    config = job.faults.config(job.seed)
    config = replace(config, lidar=replace(config.lidar, caster=job.caster))
    result = simulate(
        world,
        robot,
        worker_controller(job.impl, job.spec_path, job.generated, job.build),
        impl=job.impl,
        seed=job.seed,
        max_time_s=job.max_time_s,
        config=config,
    )
    row = room_run(info, result, spec_ceiling(spec, world))
    # Files travel back with the record (FILES), so the parent writes them wherever the worker ran.
    record: dict[str, Any] = {"impl": job.impl, **asdict(row), FILES: {}}
    if result.lap_completed and job.plots == "all" and job.failures_dir is not None:
        record[FILES] |= _plot(result, world, LAPS, spec)
    if not result.lap_completed and job.failures_dir is not None:
        record[FILES][f"{FAILURES}/{world.name}.yaml"] = dump_world(world).encode()
        if job.plots != "none":
            record[FILES] |= _plot(result, world, FAILURES, spec)
        shown = Path(job.failures_dir) / f"{world.name}.yaml"
        record["world_file"] = str(shown)
        record["replay"] = job.faults.replay_command(job.spec_path, str(shown), job.impl, job.seed, job.max_time_s)
    return record


def run_campaign(
    spec_path: str,
    impls: Sequence[str],
    count: int,
    seed: int,
    faults: Faults,
    *,
    max_time_s: float = 1200.0,
    out_dir: Path | None = None,
    workers: int | None = None,
    executor: str | None = None,
    generated: Path | None = None,
    build: Path | None = None,
    progress: Callable[[int, int], None] | None = None,
    plots: Plots = "none",
    caster: Literal["compiled", "numpy"] = "compiled",
) -> dict[str, Any]:
    """Every room x target; returns the per-target summary and every run's row.  ``plots``:
    which runs get their plots drawn (into ``out_dir/failures`` and, for laps, ``out_dir/laps``).
    ``executor``: None for a local pool of ``workers`` processes (all cores by default), or a
    Dask scheduler address (see :mod:`sim.executor`)."""
    if plots not in PLOTS:
        raise ValueError(f"plots {plots!r}: use one of {', '.join(PLOTS)}")
    spec = load(spec_path)
    generated = generated_dir(spec_path) if generated is None else generated  # the spec's project's
    build = build_dir(spec_path) if build is None else build
    for impl in impls:  # build the native targets once, before the workers start
        if impl != FOLLOWER:
            controller(impl, spec, generated, build)
    failures = str(out_dir / FAILURES) if out_dir is not None else None
    jobs = [
        Job(spec_path, impl, seed + i, faults, max_time_s, failures, str(generated), str(build), plots, caster)
        for i in range(count)
        for impl in impls
    ]
    records = _run_jobs(jobs, executor, workers, progress)
    files: dict[str, bytes] = {}
    for r in records:
        files |= r.pop(FILES)
    result = _summary(spec.path, spec.sha256, impls, count, seed, faults, records)
    if out_dir is not None:  # written all at once: an interrupted campaign leaves the last one intact
        text = json.dumps(finite(result), indent=2, default=str, allow_nan=False)
        files[SUMMARY] = (text + "\n").encode()
        write_tree(out_dir, files, keep_foreign=False)
    return result


def _run_jobs(
    jobs: list[Job], executor: str | None, workers: int | None, progress: Callable[[int, int], None] | None
) -> list[dict[str, Any]]:
    records: list[dict[str, Any]] = []
    with open_executor(executor, workers) as pool:
        for done, record in enumerate(pool.map(run_job, jobs), start=1):
            records.append(record)
            if progress is not None:
                progress(done, len(jobs))
    return records


def _summary(
    spec_path: str,
    spec_sha256: str,
    impls: Sequence[str],
    count: int,
    seed: int,
    faults: Faults,
    records: list[dict[str, Any]],
) -> dict[str, Any]:
    per_impl = {}
    for impl in impls:
        rows = [
            RoomRun(**{k: v for k, v in r.items() if k in RoomRun.__dataclass_fields__})
            for r in records
            if r["impl"] == impl
        ]
        lap_times = [r.lap_time_s for r in rows if r.lap_completed and r.lap_time_s is not None]
        lappable = [r for r in rows if r.lappable]
        per_impl[impl] = {
            "rooms": len(rows),
            "lap_rate": sum(r.lap_completed for r in rows) / len(rows) if rows else math.nan,
            "lappable_rooms": len(lappable),
            "laps_in_lappable_rooms": sum(r.lap_completed for r in lappable),
            "lap_rate_of_lappable": sum(r.lap_completed for r in lappable) / len(lappable) if lappable else math.nan,
            "collisions": sum(r.collisions for r in rows),
            "guard_scans": sum(r.guard_scans for r in rows),
            "guard_rooms": [r.seed for r in rows if r.guard_scans],  # seeds where the guard slowed it
            "mean_lap_time_s": sum(lap_times) / len(lap_times) if lap_times else None,
            "survey": summarize(rows),
        }
    hashes: dict[int, set[str]] = {r["seed"]: set() for r in records}
    for r in records:
        hashes[r["seed"]].add(r["actions_sha256"])
    return {
        "spec": spec_path,
        "spec_sha256": spec_sha256,
        "count": count,
        "seed": seed,
        "faults": asdict(faults),
        "targets": per_impl,
        "identical_actions": all(len(h) == 1 for h in hashes.values()),
        "runs": records,
    }

"""Campaigns: many seeded random rooms, each run by every target under sensor faults.

Both cores are used (one process per core). Failing runs are saved as world files with
their plots, so each one can be replayed with ``wallspec sim --world FILE``.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from wallspec.sim.controllers import controller, robot_from_spec
from wallspec.sim.executor import open_executor
from wallspec.sim.lidar import LidarConfig
from wallspec.sim.plots import plot_run
from wallspec.sim.robot import LIDAR_DROPOUT, LIDAR_NOISE_M
from wallspec.sim.rooms import random_room_info
from wallspec.sim.run import Blind, SimConfig, simulate
from wallspec.sim.survey import RoomRun, room_run, summarize
from wallspec.sim.world import dump_world
from wallspec.spec import load
from wallspec.spec.jsonable import finite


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


@dataclass(frozen=True)
class Job:
    spec_path: str
    impl: str
    seed: int
    faults: Faults
    max_time_s: float
    failures_dir: str | None
    generated: str
    build: str


def run_job(job: Job) -> dict[str, Any]:
    """One room with one target (runs in a worker process)."""
    spec = load(job.spec_path)
    robot = robot_from_spec(spec)
    world, info = random_room_info(job.seed, robot_radius_m=robot.radius_m)
    ctl = controller(job.impl, spec, Path(job.generated), Path(job.build))
    result = simulate(
        world, robot, ctl, impl=job.impl, seed=job.seed, max_time_s=job.max_time_s, config=job.faults.config(job.seed)
    )
    row = room_run(info, result)
    record: dict[str, Any] = {"impl": job.impl, **asdict(row)}
    if not result.lap_completed and job.failures_dir is not None:
        out = Path(job.failures_dir)
        out.mkdir(parents=True, exist_ok=True)
        world_file = out / f"{world.name}.yaml"
        world_file.write_text(dump_world(world), encoding="utf-8")
        plot_run(result, world, out, {a.code: a.name for a in spec.actions})
        f = job.faults
        record["world_file"] = str(world_file)
        record["replay"] = (
            f"wallspec sim --world {world_file} --impl {job.impl} --spec {job.spec_path} "
            f"--seed {job.seed} --max-time {job.max_time_s:g} --noise {f.noise_std_m:g} "
            f"--dropout {f.dropout:g}"
            + (f" --blind {f.blind_sector}" if f.blind_sector else "")
            + (f" --latency {f.latency_scans}" if f.latency_scans else "")
        )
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
    generated: Path = Path("generated"),
    build: Path = Path("build"),
    progress: Callable[[int, int], None] | None = None,
) -> dict[str, Any]:
    """Every room x target; returns the per-target summary and every run's row.

    ``executor``: None for a local pool of ``workers`` processes (all cores by default), or a
    Dask scheduler address (see :mod:`sim.executor`).
    """
    spec = load(spec_path)
    for impl in impls:  # build the native targets once, before the workers start
        controller(impl, spec, generated, build)
    failures = str(out_dir / "failures") if out_dir is not None else None
    jobs = [
        Job(spec_path, impl, seed + i, faults, max_time_s, failures, str(generated), str(build))
        for i in range(count)
        for impl in impls
    ]
    records: list[dict[str, Any]] = []
    with open_executor(executor, workers) as pool:
        for done, record in enumerate(pool.map(run_job, jobs), start=1):
            records.append(record)
            if progress is not None:
                progress(done, len(jobs))
    per_impl = {}
    for impl in impls:
        rows = [
            RoomRun(**{k: v for k, v in r.items() if k in RoomRun.__dataclass_fields__})
            for r in records
            if r["impl"] == impl
        ]
        lap_times = [r.lap_time_s for r in rows if r.lap_completed and r.lap_time_s is not None]
        per_impl[impl] = {
            "rooms": len(rows),
            "lap_rate": sum(r.lap_completed for r in rows) / len(rows) if rows else math.nan,
            "collisions": sum(r.collisions for r in rows),
            "mean_lap_time_s": sum(lap_times) / len(lap_times) if lap_times else None,
            "survey": summarize(rows),
        }
    hashes: dict[int, set[str]] = {r["seed"]: set() for r in records}
    for r in records:
        hashes[r["seed"]].add(r["actions_sha256"])
    result = {
        "spec": spec.path,
        "spec_sha256": spec.sha256,
        "count": count,
        "seed": seed,
        "faults": asdict(faults),
        "targets": per_impl,
        "identical_actions": all(len(h) == 1 for h in hashes.values()),
        "runs": records,
    }
    if out_dir is not None:
        out_dir.mkdir(parents=True, exist_ok=True)
        text = json.dumps(finite(result), indent=2, default=str, allow_nan=False)
        (out_dir / "campaign.json").write_text(text + "\n", encoding="utf-8")
    return result

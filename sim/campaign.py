"""Campaigns: many seeded random rooms, each run by every target under sensor faults.

The rooms run on the executor the caller opened (sim.executor); each job carries the spec and
its target's code (sim.jobs), and a worker builds each target once. Failing runs are saved as
world files with a replay command, so each one can be replayed with ``wallspec sim --world
FILE``; their plots are drawn only when asked (``plots``: ``none``, the default, ``failed``, or
``all``, which also plots every lap), because drawing them costs about half as much as
simulating. The output directory is written all at once when the campaign ends (staged, then
swapped in), so an interrupted campaign leaves the previous one intact and rooms of two
campaigns never mix.
"""

from __future__ import annotations

import json
import math
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, replace
from functools import cache, partial
from pathlib import Path
from typing import Any, Literal

from wallspec.codegen.build import cache_dir
from wallspec.codegen.writer import write_tree
from wallspec.sim.controllers import follow_distance, robot_from_spec
from wallspec.sim.executor import Executor
from wallspec.sim.jobs import Place, RoomJob, prepared, run_room, target_code
from wallspec.sim.lidar import LidarConfig
from wallspec.sim.oracle import Lappability, lappability
from wallspec.sim.robot import LIDAR_DROPOUT, LIDAR_NOISE_M
from wallspec.sim.run import Blind, RunResult, SimConfig, coverage_reach
from wallspec.sim.survey import RoomRun, room_run, summarize
from wallspec.sim.world import World, dump_world
from wallspec.spec import Spec, load
from wallspec.spec.errors import Refusal
from wallspec.spec.jsonable import finite
from wallspec.spec.project import generated_dir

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


class FaultError(Refusal, ValueError):
    """A sensor fault outside what the simulator models (a ValueError too, as a bad value)."""


SETTING_KEYS = ("noise", "dropout", "latency", "blind")  # the faults of Faults.parse


@dataclass(frozen=True)
class Faults:
    """The sensor faults of a run: by default the simulator's ordinary lidar imperfections."""

    noise_std_m: float = LIDAR_NOISE_M
    dropout: float = LIDAR_DROPOUT
    blind_sector: str | None = None  # blinded for one second, at a time drawn from the room seed
    latency_scans: int = 0

    def __post_init__(self) -> None:
        if not 0.0 <= self.noise_std_m <= 0.05:
            raise FaultError(f"--noise {self.noise_std_m} m", "use 0 to 0.05 m (sigma)")
        if not 0.0 <= self.dropout <= 0.5:
            raise FaultError(f"--dropout {self.dropout}", "use a fraction from 0 to 0.5")
        if self.latency_scans not in (0, 1, 2):
            raise FaultError(f"--latency {self.latency_scans}", "use 0, 1 or 2 scans")

    @classmethod
    def parse(cls, text: str) -> Faults:
        """A fault setting as ``wallspec tune --setting`` takes it: ``none``, or comma-separated
        ``noise=SIGMA_M``, ``dropout=SHARE``, ``latency=SCANS``, ``blind=SECTOR``; a fault not
        named is absent. Bad text is a :class:`Refusal`."""
        fix = "give none, or noise=SIGMA_M,dropout=SHARE,latency=SCANS,blind=SECTOR (any of them)"
        what = f"--setting {text!r}"
        if text.strip() == "none":
            return cls(0.0, 0.0)
        fields: dict[str, str] = {}
        for part in text.split(","):
            key, eq, value = (p.strip() for p in part.partition("="))
            if not eq or not value or key not in SETTING_KEYS:
                raise Refusal(f"{what}: {part.strip() or 'an empty part'} is not a fault", fix)
            if key in fields:
                raise Refusal(f"{what}: {key} given twice", "give each fault once")
            fields[key] = value
        try:
            noise = float(fields.get("noise", "0"))
            dropout = float(fields.get("dropout", "0"))
            latency = int(fields.get("latency", "0"))
        except ValueError:
            raise Refusal(f"{what}: not a number", "noise and dropout take numbers, latency a whole number") from None
        try:
            return cls(noise, dropout, fields.get("blind"), latency)
        except FaultError as e:  # named as the option names it: --setting's key is without the dashes
            raise Refusal(f"{what}: {e.what.removeprefix('--')}", e.fix) from None

    def key(self) -> str:
        """The setting as :meth:`parse` reads it back (``none`` without faults)."""
        parts = [
            f"noise={self.noise_std_m:g}" if self.noise_std_m else "",
            f"dropout={self.dropout:g}" if self.dropout else "",
            f"latency={self.latency_scans}" if self.latency_scans else "",
            f"blind={self.blind_sector}" if self.blind_sector else "",
        ]
        return ",".join(p for p in parts if p) or "none"

    def label(self) -> str:
        """The setting in words, e.g. ``noise-free`` or ``noise 2 cm + 5 % dropouts``."""
        parts = [
            f"noise {100 * self.noise_std_m:g} cm" if self.noise_std_m else "",
            f"{100 * self.dropout:g} % dropouts" if self.dropout else "",
            f"{self.latency_scans}-scan latency" if self.latency_scans else "",
            f"{self.blind_sector} blinded 1 s" if self.blind_sector else "",
        ]
        return " + ".join(p for p in parts if p) or "noise-free"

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


@cache
def room_ceiling(world: World, distance_m: float, reach_m: float, radius_m: float) -> Lappability:
    """The oracle's verdict on a room (computed once per worker and room: every target of a
    campaign runs the same room)."""
    return lappability(world, distance_m, reach_m, robot_radius_m=radius_m)


def spec_ceiling(spec: Spec, world: World) -> Lappability:
    """The oracle's verdict on a room at the spec's follow distance and coverage reach."""
    robot = robot_from_spec(spec)
    return room_ceiling(world, follow_distance(spec), coverage_reach(robot), robot.radius_m)


def _plot(result: RunResult, world: World, folder: str, spec: Spec) -> dict[str, bytes]:
    """The run's plots as files under ``folder`` (relative), drawn in a scratch directory of
    this worker: a worker on another machine returns them instead of writing them."""
    from wallspec.sim.plots import plot_run  # matplotlib is imported only when plotting

    with tempfile.TemporaryDirectory(prefix="wallspec-plots-") as scratch:
        paths = plot_run(result, world, scratch, {a.code: a.name for a in spec.actions})
        return {f"{folder}/{p.name}": p.read_bytes() for p in paths}


def run_job(job: RoomJob, *, keep_failures: bool = False, plots: Plots = "none") -> dict[str, Any]:
    """One random room with one target (runs in a worker process). ``keep_failures``: a failing
    room's world file comes back with the record, and its plots unless ``plots`` is none."""
    ran = run_room(job)
    result, world, spec = ran.result, ran.world, job.spec
    assert ran.info is not None and job.place.room is not None  # a campaign's places are random rooms
    row = room_run(ran.info, result, spec_ceiling(spec, world))
    # Files travel back with the record (FILES), so the parent writes them wherever the worker ran.
    record: dict[str, Any] = {"impl": job.target.impl, **asdict(row), FILES: {}}
    if result.lap_completed and plots == "all" and keep_failures:
        record[FILES] |= _plot(result, world, LAPS, spec)
    if not result.lap_completed and keep_failures:
        record[FILES][f"{FAILURES}/{world.name}.yaml"] = dump_world(world).encode()
        if plots != "none":
            record[FILES] |= _plot(result, world, FAILURES, spec)
    return record


def campaign_jobs(
    spec: Spec,
    impls: Sequence[str],
    count: int,
    seed: int,
    faults: Faults,
    max_time_s: float,
    *,
    generated: Path,
    build: Path,
    caster: Literal["compiled", "numpy"] = "compiled",
) -> list[RoomJob]:
    """Every room x target, room by room, each target's code read once."""
    codes = {impl: target_code(impl, spec, generated, build) for impl in impls}
    jobs = []
    for s in range(seed, seed + count):
        config = faults.config(s)
        config = replace(config, lidar=replace(config.lidar, caster=caster))
        jobs += [RoomJob(spec, codes[impl], Place(room=s), s, max_time_s, config) for impl in impls]
    return jobs


def run_campaign(
    spec_path: str,
    impls: Sequence[str],
    count: int,
    seed: int,
    faults: Faults,
    *,
    executor: Executor,
    max_time_s: float = 1200.0,
    out_dir: Path | None = None,
    generated: Path | None = None,
    build: Path | None = None,
    progress: Callable[[int, int], None] | None = None,
    plots: Plots = "none",
    caster: Literal["compiled", "numpy"] = "compiled",
) -> dict[str, Any]:
    """Every room x target on ``executor`` (see :mod:`sim.executor`); returns the per-target
    summary and every run's row.  ``plots``: which runs get their plots drawn (into
    ``out_dir/failures`` and, for laps, ``out_dir/laps``)."""
    if plots not in PLOTS:
        raise ValueError(f"plots {plots!r}: use one of {', '.join(PLOTS)}")
    spec = load(spec_path)
    generated = generated_dir(spec_path) if generated is None else generated  # the spec's project's
    build = cache_dir(spec_path) if build is None else build
    jobs = prepared(campaign_jobs(spec, impls, count, seed, faults, max_time_s, generated=generated, build=build,
                                  caster=caster))
    work = partial(run_job, keep_failures=out_dir is not None, plots=plots)
    records: list[dict[str, Any]] = []
    for done, record in enumerate(executor.map(work, jobs), start=1):
        records.append(record)
        if progress is not None:
            progress(done, len(jobs))
    files: dict[str, bytes] = {}
    for r in records:
        files |= r.pop(FILES)
        if out_dir is not None and not r["lap_completed"]:
            shown = out_dir / FAILURES / f"room-{r['seed']}.yaml"
            r["world_file"] = str(shown)
            r["replay"] = faults.replay_command(spec_path, str(shown), r["impl"], r["seed"], max_time_s)
    result = _summary(spec.path, spec.sha256, impls, count, seed, faults, records)
    if out_dir is not None:  # written all at once: an interrupted campaign leaves the last one intact
        text = json.dumps(finite(result), indent=2, default=str, allow_nan=False)
        files[SUMMARY] = (text + "\n").encode()
        write_tree(out_dir, files, keep_foreign=False)
    return result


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

"""The one job type of every batch of rooms (campaign, review, report, tune), carried by value.

A ``RoomJob`` holds the spec as its loaded model and the generated files of the target it runs,
never a path to the spec, ``generated/`` or ``build/``: a worker needs only the installed
package, wherever it runs. It writes the files into its scratch cache (one folder per content,
shared by the workers of a machine), builds the target there once, and keeps it loaded for the
next jobs (``worker_target``). The batch's parent calls that first, so a build error is raised
before any job is sent and the workers of this machine find the target built.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import tempfile
from collections import OrderedDict
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

from wallspec.codegen import c, python, rust
from wallspec.codegen.build import CACHE_ENV
from wallspec.codegen.load import generated_for, load_built
from wallspec.codegen.targets import Target
from wallspec.codegen.view import build as view_of
from wallspec.codegen.writer import owned
from wallspec.spec.model import Spec

from .controllers import TargetController, robot_from_spec
from .follower import IMPL as FOLLOWER
from .follower import WallFollower, follower_from_spec
from .robot import Controller, Ticker
from .rooms import RoomInfo, random_room_info
from .run import RunResult, SimConfig, simulate
from .world import World, builtin_world, builtin_world_names, parse_world

EMITTERS = {"c": c, "python": python, "rust": rust}  # the targets built from generated files
TARGETS_KEPT = 8  # targets a worker keeps loaded (a tune's racing candidate comes back)


@dataclass(frozen=True)
class TargetCode:
    """An implementation and the generated files it is built from (path in the tree, bytes):
    none for the reference semantics and the built-in follower. ``kept``: built once into the
    scratch cache; else (a tune's candidates, thousands of them) in a folder removed once the
    target is loaded."""

    impl: str
    files: tuple[tuple[str, bytes], ...] = ()
    kept: bool = True

    @cached_property
    def key(self) -> str:
        """The content's name in a worker's cache."""
        h = hashlib.sha256(self.impl.encode())
        for rel, data in self.files:
            h.update(f"\0{rel}\0{len(data)}\0".encode())
            h.update(data)
        return f"{self.impl}-{h.hexdigest()[:24]}"


def target_code(impl: str, spec: Spec, generated: Path, build: Path) -> TargetCode:
    """The files ``impl`` is built from: ``generated``'s when it was made from ``spec`` (what
    ships), else a rendering of the spec under ``build`` (codegen.load.generated_for)."""
    if impl not in EMITTERS:
        return TargetCode(impl)
    tree = generated_for(spec, generated, build)
    names = sorted(p for p in owned(tree) if p.startswith(f"{impl}/"))
    return TargetCode(impl, tuple((p, (tree / p).read_bytes()) for p in names))


def rendered_code(impl: str, spec: Spec) -> TargetCode:
    """The files ``impl`` is built from, rendered in memory: for a tune's many candidate specs,
    which have no tree of their own."""
    if impl not in EMITTERS:
        return TargetCode(impl)
    texts = EMITTERS[impl].emit(view_of(spec))
    return TargetCode(impl, tuple((p, texts[p].encode("utf-8")) for p in sorted(texts)), kept=False)


@dataclass(frozen=True)
class Place:
    """Where a job runs: a built-in world (``world``), a world file the parent read (``world``
    names it, ``world_yaml`` is its text), or a random room (``room``, its seed)."""

    world: str | None = None
    room: int | None = None
    world_yaml: str | None = None

    @property
    def label(self) -> str:
        return self.world if self.world is not None else f"room-{self.room}"

    def resolve(self, robot_radius_m: float) -> tuple[World, RoomInfo | None]:
        """The world, and a random room's description."""
        if self.room is not None:
            return random_room_info(self.room, robot_radius_m=robot_radius_m)
        assert self.world is not None
        if self.world_yaml is not None:
            return parse_world(self.world_yaml, self.world, robot_radius_m=robot_radius_m), None
        return builtin_world(self.world, robot_radius_m=robot_radius_m), None  # a worker reads no file


def place_of(world: str) -> Place:
    """A built-in world by name, or a world file, read here: the job carries its text."""
    if world in builtin_world_names():
        return Place(world=world)
    return Place(world=world, world_yaml=Path(world).read_text(encoding="utf-8"))


@dataclass(frozen=True)
class RoomJob:
    """One run: the spec, the target's code, the place, the seed of the noise and faults, the
    simulated time, and the simulator's configuration (faults included)."""

    spec: Spec
    target: TargetCode
    place: Place
    seed: int
    max_time_s: float
    config: SimConfig = field(default_factory=SimConfig)


@dataclass(frozen=True)
class Ran:
    """A job's world and run (and a random room's description), for the batch's worker to read."""

    world: World
    info: RoomInfo | None
    result: RunResult


def scratch_cache() -> Path:
    """This machine's cache of the targets jobs carried: ``$WALLSPEC_CACHE_DIR/rooms`` when set
    (the build cache's own override), else in the temporary folder (per user): a worker may have
    no project to hold it."""
    explicit = os.environ.get(CACHE_ENV)
    if explicit:
        return Path(explicit).absolute() / "rooms"
    user = os.getuid() if hasattr(os, "getuid") else 0
    return Path(tempfile.gettempdir()) / f"wallspec-rooms-{user}"


_loaded: OrderedDict[tuple[str, str], Target] = OrderedDict()


def worker_target(code: TargetCode, spec: Spec) -> Target:
    """The target, built in the scratch cache and loaded once per process; the most recent
    TARGETS_KEPT stay loaded. Raises BuildError when it does not build."""
    key = (code.key, spec.sha256)
    target = _loaded.pop(key, None)
    if target is None and code.kept:
        tree = _materialized(code)
        target = load_built(code.impl, spec, tree, tree / "build")
    elif target is None:
        with tempfile.TemporaryDirectory(prefix="wallspec-target-") as scratch:  # the loaded library stays mapped
            tree = _written(code, Path(scratch))
            target = load_built(code.impl, spec, tree, tree / "build")
    _loaded[key] = target  # most recent last
    while len(_loaded) > TARGETS_KEPT:
        _loaded.popitem(last=False)
    return target


def _materialized(code: TargetCode) -> Path:
    """The code's files in the cache, written whole: two workers writing the same tree at once
    leave one complete copy."""
    cache = scratch_cache()
    tree = cache / code.key
    if not tree.is_dir():
        cache.mkdir(mode=0o700, parents=True, exist_ok=True)
        staging = _written(code, Path(tempfile.mkdtemp(prefix=f".{code.key}-", dir=cache)))
        try:
            staging.rename(tree)
        except OSError:  # another worker was first
            shutil.rmtree(staging, ignore_errors=True)
    return tree


def _written(code: TargetCode, tree: Path) -> Path:
    for rel, data in code.files:
        (tree / rel).parent.mkdir(parents=True, exist_ok=True)
        (tree / rel).write_bytes(data)
    return tree


def job_controller(job: RoomJob) -> Controller | Ticker:
    """A fresh controller (initial history) of the job's target."""
    if job.target.impl == FOLLOWER:
        return WallFollower(follower_from_spec(job.spec, robot_from_spec(job.spec).radius_m))
    target = worker_target(job.target, job.spec)
    return TargetController(target, target.controller())


def run_room(job: RoomJob) -> Ran:
    """The job's run (in a worker process)."""
    robot = robot_from_spec(job.spec)
    world, info = job.place.resolve(robot.radius_m)
    result = simulate(
        world,
        robot,
        job_controller(job),
        impl=job.target.impl,
        seed=job.seed,
        max_time_s=job.max_time_s,
        config=job.config,
    )
    return Ran(world, info, result)


def prepared(jobs: list[RoomJob]) -> list[RoomJob]:
    """The jobs, once each distinct target of them is built here (see the module's doc)."""
    for code, spec in {(j.target.key, j.spec.sha256): (j.target, j.spec) for j in jobs}.values():
        if code.impl != FOLLOWER:
            worker_target(code, spec)
    return jobs


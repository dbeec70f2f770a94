"""Scoring a candidate on seeded rooms, fast: reuse the parent's runs and race the best.

The score is the paper's goal measured strictly: the share of rooms with a strict lap
(the simulator's ``lap_completed``) and 0 collisions; ties go to the shorter mean lap time,
then to less repeated path.

*Reuse.* The simulator is deterministic, so a candidate's run in a room equals its parent's
whenever the parent's trace never fired a (k, k1, direction) entry the two disagree on: the
controller then takes the same action at every step. Such rooms are taken from the parent.

*Racing.* The remaining rooms are simulated in chunks; once the laps so far plus every room
left cannot reach the best's laps, the candidate stops there.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

from wallspec.review.cells import fired
from wallspec.sim.campaign import Faults, spec_ceiling
from wallspec.sim.controllers import TargetController, robot_from_spec
from wallspec.sim.executor import Executor
from wallspec.sim.rooms import random_room_info
from wallspec.sim.run import RunResult, simulate
from wallspec.spec.model import Spec
from wallspec.spec.semantics import valid_state
from wallspec.verify.targets import NativeLibrary, transient_c_target

from .space import trace_code

IMPL = "c"  # the generated C of each candidate: a tenth of the reference semantics' time per room
TARGETS_KEPT = 8  # candidates' libraries a worker keeps loaded (a racing candidate comes back)
_targets: dict[str, NativeLibrary] = {}


def _target(spec: Spec) -> NativeLibrary:
    """The candidate's generated C, built once per worker process."""
    lib = _targets.pop(spec.sha256, None) or transient_c_target(spec)
    _targets[spec.sha256] = lib  # most recent last
    while len(_targets) > TARGETS_KEPT:
        del _targets[next(iter(_targets))]
    return lib


@dataclass(frozen=True)
class RoomTask:
    spec: Spec
    seed: int
    max_time_s: float
    faults: Faults


@dataclass(frozen=True)
class RoomOutcome:
    """What the score reads from one run, and the entries the run fired."""

    seed: int
    lap: bool  # a strict lap (lap_completed) with 0 collisions
    collisions: int
    lap_time_s: float | None
    repeated_path: float
    wall_coverage: float
    actions_sha256: str
    fired: tuple[int, ...] = field(repr=False)
    lappable: bool = False  # the oracle's ceiling at the candidate's follow distance (sim.oracle)

    def as_json(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> RoomOutcome:
        return cls(**{**data, "fired": tuple(data["fired"])})


def fired_codes(spec: Spec, result: RunResult) -> tuple[int, ...]:
    """The (k, k1, direction) trace codes the run looked up, sorted (from its k, k1 and f_x logs)."""
    looked_up = [cell for cell in fired(result, spec) if valid_state(spec, cell[0]) and valid_state(spec, cell[1])]
    return tuple(sorted(trace_code(k, k1, way) for k, k1, way in looked_up))


def run_room(task: RoomTask) -> RoomOutcome:
    """One room with the candidate (runs in a worker)."""
    robot = robot_from_spec(task.spec)
    world, _ = random_room_info(task.seed, robot_radius_m=robot.radius_m)
    target = _target(task.spec)
    ctl = TargetController(target, target.controller())
    r = simulate(
        world, robot, ctl, impl=IMPL, seed=task.seed, max_time_s=task.max_time_s, config=task.faults.config(task.seed)
    )
    return RoomOutcome(
        seed=task.seed,
        lap=bool(r.lap_completed and r.collisions == 0),
        collisions=r.collisions,
        lap_time_s=r.lap_time_s,
        repeated_path=r.repeated_path,
        wall_coverage=r.wall_coverage,
        actions_sha256=r.actions_sha256,
        fired=fired_codes(task.spec, r),
        lappable=spec_ceiling(task.spec, world).lappable,
    )


Score = tuple[int, float, float]  # laps, -mean lap time, -mean repeated path: larger is better


def score(outcomes: Sequence[RoomOutcome]) -> Score:
    laps = [o for o in outcomes if o.lap]
    times = [o.lap_time_s for o in laps if o.lap_time_s is not None]
    mean_time = sum(times) / len(times) if times else math.inf
    mean_repeated = sum(o.repeated_path for o in outcomes) / len(outcomes) if outcomes else math.inf
    return (len(laps), -mean_time, -mean_repeated)


@dataclass
class Evaluation:
    outcomes: list[RoomOutcome]
    complete: bool  # False: stopped early, it could not beat the best
    simulated: int
    reused: int

    @property
    def score(self) -> Score:
        return score(self.outcomes)


@dataclass
class Evaluator:
    """Scores candidates on fixed rooms through one executor."""

    executor: Executor
    seeds: tuple[int, ...]
    max_time_s: float
    faults: Faults
    reuse: bool = True
    racing: bool = True
    chunk: int = 0  # rooms per racing round; 0: a fifth of the rooms, at least 4

    def evaluate(
        self,
        spec: Spec,
        parent: Sequence[RoomOutcome] | None = None,
        changed: set[int] | None = None,
        best_laps: int = 0,
    ) -> Evaluation:
        """Score ``spec``. ``parent`` holds its parent's outcomes in these rooms and ``changed``
        the trace codes whose action differs from the parent (None: anything may differ)."""
        results: dict[int, RoomOutcome] = {}
        if self.reuse and parent is not None and changed is not None:
            for o in parent:
                if changed.isdisjoint(o.fired):
                    results[o.seed] = o
        reused = len(results)
        todo = [s for s in self.seeds if s not in results]
        n = len(self.seeds)
        size = self.chunk or max(4, math.ceil(n / 5))
        if not self.racing:
            size = max(1, len(todo))
        simulated = 0
        complete = True
        while todo:
            laps = sum(o.lap for o in results.values())
            if self.racing and laps + len(todo) < best_laps:
                complete = False
                break
            batch, todo = todo[:size], todo[size:]
            tasks = [RoomTask(spec, s, self.max_time_s, self.faults) for s in batch]
            for o in self.executor.map(run_room, tasks):
                results[o.seed] = o
                simulated += 1
        outcomes = [results[s] for s in self.seeds if s in results]
        return Evaluation(outcomes, complete, simulated, reused)

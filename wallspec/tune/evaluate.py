"""Scoring a candidate on seeded rooms under every fault setting of the tune, fast: reuse the
parent's runs and race the best.

The score is robust: every room is run in every setting (by default noise-free, and 2 cm noise +
5 % dropouts), and a candidate is as good as its worst setting's honest laps (the simulator's
``lap_completed``, 0 collisions; a ``stuck`` run is a failure). Ties go to the laps summed over
the settings, then to the mean lap time, then to less repeated path, each by a difference that
matters (:data:`LAP_TIME_MARGIN_S`, :data:`REPEATED_PATH_MARGIN`): within it, it is a tie.

*Reuse*, per setting. The simulator is deterministic, so a candidate's run in a room and
setting equals its parent's in that room and setting whenever the parent's trace never fired
a (k, k1, direction) entry the two disagree on: the controller then takes the same action at
every step. Such runs are taken from the parent.

*Racing.* The remaining runs are simulated in chunks, every setting in each; once the laps so
far plus every room left of some setting cannot reach the best's worst setting, the candidate
stops there.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

from wallspec.review.cells import fired
from wallspec.sim import jobs
from wallspec.sim.campaign import Faults, spec_ceiling
from wallspec.sim.executor import Executor
from wallspec.sim.jobs import Place, RoomJob, TargetCode, rendered_code
from wallspec.sim.run import RunResult
from wallspec.spec.model import Spec
from wallspec.spec.semantics import valid_state

from .space import trace_code

#: The fault settings a tune scores under unless told otherwise: noise-free, and noisy.
DEFAULT_SETTINGS = (Faults(0.0, 0.0), Faults(0.02, 0.05))
#: Differences that matter in a tie on laps: a mean lap time this much shorter (s), or this
#: much less repeated path (a share of the path: 2 percentage points); less is a tie.
LAP_TIME_MARGIN_S = 1.0
REPEATED_PATH_MARGIN = 0.02

IMPL = "c"  # the generated C of each candidate: a tenth of the reference semantics' time per room


def room_job(
    spec: Spec, seed: int, max_time_s: float, faults: Faults, code: TargetCode | None = None
) -> RoomJob:
    """The candidate in the random room ``seed``; ``code``: its C, if rendered already."""
    code = rendered_code(IMPL, spec) if code is None else code
    return RoomJob(spec, code, Place(room=seed), seed, max_time_s, faults.config(seed))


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
    stuck: bool = False  # the run ended as stuck (sim.laps.StuckWatch)

    def as_json(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> RoomOutcome:
        return cls(**{**data, "fired": tuple(data["fired"])})


def fired_codes(spec: Spec, result: RunResult) -> tuple[int, ...]:
    """The (k, k1, direction) trace codes the run looked up, sorted (from its k, k1 and f_x logs)."""
    looked_up = [cell for cell in fired(result, spec) if valid_state(spec, cell[0]) and valid_state(spec, cell[1])]
    return tuple(sorted(trace_code(k, k1, way) for k, k1, way in looked_up))


def run_room(job: RoomJob) -> RoomOutcome:
    """One room with the candidate (runs in a worker)."""
    ran = jobs.run_room(job)
    r = ran.result
    return RoomOutcome(
        seed=job.seed,
        lap=bool(r.lap_completed and r.collisions == 0),
        collisions=r.collisions,
        lap_time_s=r.lap_time_s,
        repeated_path=r.repeated_path,
        wall_coverage=r.wall_coverage,
        actions_sha256=r.actions_sha256,
        fired=fired_codes(job.spec, r),
        lappable=spec_ceiling(job.spec, ran.world).lappable,
        stuck=r.stuck_at_s is not None,
    )


@dataclass(frozen=True)
class Score:
    """The robust score: honest laps per setting, and the tie-breaks over all of them."""

    laps: tuple[int, ...]  # per setting, in the tune's order
    mean_lap_time_s: float  # over every lap of every setting; inf without a lap
    mean_repeated_path: float  # over every run of every setting

    @property
    def worst(self) -> int:
        return min(self.laps)

    @property
    def total(self) -> int:
        return sum(self.laps)

    def beats(self, other: Score) -> bool:
        """Better than ``other``: more worst-setting laps; on a tie more laps in all; then a
        mean lap time shorter by LAP_TIME_MARGIN_S; then repeated path less by
        REPEATED_PATH_MARGIN. Anything within the margins is a tie, and a tie does not beat."""
        if self.worst != other.worst:
            return self.worst > other.worst
        if self.total != other.total:
            return self.total > other.total
        faster = other.mean_lap_time_s - self.mean_lap_time_s  # nan when neither lapped
        if abs(faster) >= LAP_TIME_MARGIN_S:
            return faster > 0
        return other.mean_repeated_path - self.mean_repeated_path >= REPEATED_PATH_MARGIN

    def no_worse_anywhere(self, other: Score) -> bool:
        """At least ``other``'s honest laps in every setting."""
        return all(a >= b for a, b in zip(self.laps, other.laps, strict=True))


def score(runs: Sequence[Sequence[RoomOutcome]]) -> Score:
    """The score of per-setting outcomes."""
    every = [o for outcomes in runs for o in outcomes]
    times = [o.lap_time_s for o in every if o.lap and o.lap_time_s is not None]
    return Score(
        tuple(sum(o.lap for o in outcomes) for outcomes in runs),
        sum(times) / len(times) if times else math.inf,
        sum(o.repeated_path for o in every) / len(every) if every else math.inf,
    )


@dataclass
class Evaluation:
    runs: tuple[list[RoomOutcome], ...]  # per setting, in the tune's order
    complete: bool  # False: stopped early, it could not beat the best
    simulated: int
    reused: int

    @property
    def score(self) -> Score:
        return score(self.runs)

    @property
    def outcomes(self) -> list[RoomOutcome]:
        """Every run of every setting."""
        return [o for outcomes in self.runs for o in outcomes]


@dataclass
class Evaluator:
    """Scores candidates on fixed rooms, in every setting, through one executor."""

    executor: Executor
    seeds: tuple[int, ...]
    max_time_s: float
    settings: tuple[Faults, ...] = DEFAULT_SETTINGS
    reuse: bool = True
    racing: bool = True
    chunk: int = 0  # rooms per racing round; 0: a fifth of the rooms, at least 4

    def evaluate(
        self,
        spec: Spec,
        parent: Sequence[Sequence[RoomOutcome]] | None = None,
        changed: set[int] | None = None,
        best_worst: int = 0,
    ) -> Evaluation:
        """Score ``spec``. ``parent`` holds its parent's outcomes in these rooms, per setting,
        and ``changed`` the trace codes whose action differs from the parent (None: anything
        may differ); ``best_worst`` is the worst-setting laps to race against."""
        results: list[dict[int, RoomOutcome]] = [{} for _ in self.settings]
        if self.reuse and parent is not None and changed is not None:
            for mine, theirs in zip(results, parent, strict=True):
                mine.update((o.seed, o) for o in theirs if changed.isdisjoint(o.fired))
        reused = sum(map(len, results))
        todo = [[s for s in self.seeds if s not in mine] for mine in results]
        size = self.chunk or max(4, math.ceil(len(self.seeds) / 5))
        if not self.racing:
            size = max(1, len(self.seeds))
        simulated = 0
        complete = True
        code = rendered_code(IMPL, spec) if any(todo) else None
        while any(todo):
            if self.racing and any(
                sum(o.lap for o in mine.values()) + len(left) < best_worst
                for mine, left in zip(results, todo, strict=True)
            ):
                complete = False
                break
            batch = [
                room_job(spec, seed, self.max_time_s, faults, code)
                for faults, left in zip(self.settings, todo, strict=True)
                for seed in left[:size]
            ]
            where = [i for i, left in enumerate(todo) for _ in left[:size]]
            todo = [left[size:] for left in todo]
            for i, o in zip(where, self.executor.map(run_room, batch), strict=True):
                results[i][o.seed] = o
                simulated += 1
        runs = tuple([mine[s] for s in self.seeds if s in mine] for mine in results)
        return Evaluation(runs, complete, simulated, reused)

"""The search: iterated local search guided by the incumbent's traces, or random search.

Local search changes one to three orbits of the incumbent at a time, drawn in proportion to
how many failed runs (rooms x settings) fired them (an entry no run fired cannot change any
score), or moves one tunable parameter by one step. A candidate replaces the incumbent when
its robust score beats the incumbent's (:meth:`evaluate.Score.beats`: beyond the minimum
differences). After ``patience`` candidates without improvement it restarts from the best
with a larger random perturbation. The best is only ever a candidate with no fewer laps than
the spec itself in every setting.

Every candidate is proved (every check the spec declares, except the narrated examples,
which best.yaml marks) before it is simulated; one that fails is recorded and never run.
The search is deterministic for a seed: the random generator is the only choice and the
evaluation does not depend on the executor or on timing. A resumed search replays itself,
taking every candidate already in the history instead of evaluating it again.
"""

from __future__ import annotations

import random
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

from wallspec.spec.errors import Refusal
from wallspec.spec.model import Spec
from wallspec.verify.checks import TUNE_GATE, run_checks

from .evaluate import Evaluation, Evaluator, RoomOutcome
from .history import History
from .space import Candidate, Space, entry_codes

Method = Literal["local", "random"]
MAX_MISSES = 500  # candidates in a row already seen or failing a proof: the space is exhausted

# Half the moves are parameter moves when the spec declares any, of one to three grid steps:
# the follow distance and its companions are a larger lever than any cell, and a one-step move
# of the distance alone rarely changes a lap (a search that drew them in proportion to the axes
# made one parameter move in twelve on the paper's 27 active cells and 7 axes).
PARAMETER_SHARE = 0.5
PARAMETER_STEPS = (-3, -2, -1, 1, 2, 3)


def prove(spec: Spec) -> list[str]:
    """The checks ``spec`` fails (empty: proved). The narrated examples are not a gate."""
    return [r.name for r in run_checks(spec, only=set(TUNE_GATE)) if not r.passed]


@dataclass
class Scored:
    candidate: Candidate
    evaluation: Evaluation
    index: int


@dataclass
class Stats:
    evaluated: int = 0
    rejected: int = 0
    simulated: int = 0
    reused: int = 0
    stopped_early: int = 0
    best_curve: list[tuple[int, int]] = field(default_factory=list)  # (evaluation, best's worst-setting laps)


class Search:
    def __init__(
        self,
        space: Space,
        evaluator: Evaluator,
        history: History,
        *,
        seed: int,
        budget: int | None,
        deadline: float | None,
        method: Method = "local",
        patience: int = 12,
        log: Callable[[str], None] = lambda _line: None,
    ) -> None:
        self.space = space
        self.evaluator = evaluator
        self.history = history
        self.rng = random.Random(seed)
        self.budget = budget
        self.deadline = deadline
        self.method = method
        self.patience = patience
        self.log = log
        self.stats = Stats()
        self.origin = space.origin()
        self.base_assignment = space.assignment(self.origin)
        self.seen: set[str] = set()
        self.parents: dict[str, str | None] = {}

    # -- one candidate ----------------------------------------------------------------
    def _record(self, c: Candidate, parent: Scored | None, failed: list[str], ev: Evaluation | None) -> dict[str, Any]:
        edits = [
            {"k": k, "k1": k1, "direction": way, "old": self.base_assignment[(k, k1, way)], "new": new}
            for (k, k1, way), new in self.space.assignment(c).items()
            if new != self.base_assignment[(k, k1, way)]
        ]
        origin_params = self.space.parameters(self.origin)
        params = [
            {"param": p, "old": origin_params[p], "new": v}
            for p, v in self.space.parameters(c).items()
            if v != origin_params[p]
        ]
        record: dict[str, Any] = {
            "n": self.stats.evaluated + self.stats.rejected,
            "key": c.key(),
            "parent": parent.candidate.key() if parent else None,
            "edits": edits,
            "parameters": params,
            "proof": "failed" if failed else "proved",
            "failed_checks": failed,
        }
        if ev is not None:
            sc = ev.score
            record |= {
                "rooms": len(self.evaluator.seeds),
                "complete": ev.complete,
                "simulated": ev.simulated,
                "reused": ev.reused,
                "laps": sc.worst,  # the worst setting's: the score
                "total_laps": sc.total,
                "score": sc.worst / len(self.evaluator.seeds),
                "mean_lap_time_s": sc.mean_lap_time_s,
                "mean_repeated_path": sc.mean_repeated_path,
                "settings": [
                    {"setting": faults.key(), "laps": laps, "outcomes": [o.as_json() for o in outcomes]}
                    for faults, laps, outcomes in zip(self.evaluator.settings, sc.laps, ev.runs, strict=True)
                ],
            }
        return record

    def evaluate(self, c: Candidate, parent: Scored | None, best_worst: int) -> Scored | None:
        """Prove, then score ``c``; None when it fails a proof (it is never simulated)."""
        key = c.key()
        self.seen.add(key)
        self.parents[key] = parent.candidate.key() if parent else None
        old = self.history.records.get(key)
        if old is not None:  # resumed: taken from the history, not evaluated again
            if old["proof"] != "proved":
                self.stats.rejected += 1
                return None
            runs = tuple([RoomOutcome.from_json(o) for o in part["outcomes"]] for part in old["settings"])
            ev = Evaluation(runs, old["complete"], old["simulated"], old["reused"])
        else:
            spec = self.space.materialize(c)
            failed = prove(spec)
            if failed:
                self.history.append(self._record(c, parent, failed, None))
                self.stats.rejected += 1
                return None
            changed = self.space.changed_codes(parent.candidate, c) if parent else None
            ev = self.evaluator.evaluate(spec, parent.evaluation.runs if parent else None, changed, best_worst)
            self.history.append(self._record(c, parent, [], ev))
        self.stats.evaluated += 1
        self.stats.simulated += ev.simulated
        self.stats.reused += ev.reused
        self.stats.stopped_early += not ev.complete
        return Scored(c, ev, self.stats.evaluated)

    # -- moves ------------------------------------------------------------------------
    def _weights(self, incumbent: Scored) -> list[float]:
        failed = [o for o in incumbent.evaluation.outcomes if not o.lap]
        fired_fail = [set(o.fired) for o in failed]
        fired_any = set().union(*(o.fired for o in incumbent.evaluation.outcomes))
        weights: list[float] = []
        for orbit in self.space.orbits:
            codes = {code for e in orbit.entries for code in entry_codes(e)}
            if len(orbit.allowed) < 2 or codes.isdisjoint(fired_any):
                weights.append(0.0)
            else:
                weights.append(0.1 + sum(not codes.isdisjoint(f) for f in fired_fail))
        return weights

    def _change_orbit(self, actions: list[str], i: int) -> None:
        options = [a for a in self.space.orbits[i].allowed if a != actions[i]]
        if options:
            actions[i] = self.rng.choice(options)

    def neighbour(self, incumbent: Scored, size: int | None = None) -> Candidate:
        c = incumbent.candidate
        actions, values = list(c.actions), list(c.values)
        weights = self._weights(incumbent)
        active = sum(w > 0 for w in weights)
        axes = self.space.axes
        if axes and (not active or self.rng.random() < PARAMETER_SHARE):
            a = self.rng.randrange(len(axes))
            return self.space.step(c, a, self.rng.choice(PARAMETER_STEPS))
        count = size or self.rng.choices((1, 2, 3), weights=(6, 3, 1))[0]
        if active:
            for i in self.rng.choices(range(len(weights)), weights=weights, k=count):
                self._change_orbit(actions, i)
        return Candidate(tuple(actions), tuple(values))

    def random_candidate(self) -> Candidate:
        actions = tuple(self.rng.choice(o.allowed) if o.allowed else a for o, a in zip(
            self.space.orbits, self.origin.actions, strict=True))
        values = tuple(self.rng.randrange(len(a.values)) for a in self.space.axes)
        return Candidate(actions, values)

    # -- the loop ---------------------------------------------------------------------
    def _more(self) -> bool:
        if self.budget is not None and self.stats.evaluated >= self.budget:
            return False
        return self.deadline is None or time.monotonic() < self.deadline

    def run(self) -> tuple[Scored, Scored]:
        """Search until the budget or deadline; returns (the spec itself, the best found).
        The best is the spec itself unless a candidate beats it (:meth:`Score.beats`) with
        no fewer laps than the spec in any setting."""
        paper = self.evaluate(self.origin, None, 0)
        if paper is None:
            raise Refusal("the spec itself fails its proofs", "fix it before tuning (see `wallspec check`)")
        best = incumbent = paper
        self.stats.best_curve.append((1, paper.evaluation.score.worst))
        stale = misses = 0
        while self._more() and misses < MAX_MISSES:
            restart = self.method == "local" and stale >= self.patience
            if self.method == "random":
                cand, parent = self.random_candidate(), paper
            elif restart:
                cand, parent = self.neighbour(best, size=4), best
            else:
                cand, parent = self.neighbour(incumbent), incumbent
            if cand.key() in self.seen:
                misses += 1
                continue
            bar = 0 if restart else (best if self.method == "random" else incumbent).evaluation.score.worst
            scored = self.evaluate(cand, parent, bar)
            if scored is None:
                misses += 1
                continue
            ev = scored.evaluation
            better = ev.complete and ev.score.beats(incumbent.evaluation.score)
            if restart or (self.method == "local" and better):
                incumbent, stale = scored, 0
            else:
                stale += 1
            misses = 0
            if ev.complete and ev.score.no_worse_anywhere(paper.evaluation.score) and ev.score.beats(
                best.evaluation.score
            ):
                best = scored
            self.stats.best_curve.append((self.stats.evaluated, best.evaluation.score.worst))
            n = len(self.evaluator.seeds)
            self.log(
                f"[{self.stats.evaluated}{'/' + str(self.budget) if self.budget else ''}] "
                f"worst-setting laps {ev.score.worst}/{n} ({', '.join(map(str, ev.score.laps))})"
                f"{'' if ev.complete else ' (stopped early)'}, "
                f"reused {ev.reused}/{ev.reused + ev.simulated}; best {best.evaluation.score.worst}/{n}, "
                f"rejected {self.stats.rejected}"
            )
        return paper, best

    def lineage(self, key: str) -> list[str]:
        """The keys from the spec itself to ``key``, through each candidate's parent."""
        chain = [key]
        while (parent := self.parents.get(chain[-1])) is not None:
            chain.append(parent)
        return chain[::-1]

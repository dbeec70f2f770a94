"""One tune, start to finish: search on the training rooms, then score the spec and the best
on held-out rooms from another seed, and write DIR/.

DIR/ holds ``tune.json`` (the settings; a resumed tune must match them), ``history.jsonl``
(every candidate), ``best.yaml`` (proved by ``wallspec check``), ``result.json`` (paper spec
vs best on training and held-out rooms, and the gap), ``progress.png`` (best score over
evaluations) and the review of SPEC against best.yaml on the held-out rooms.
"""

from __future__ import annotations

import itertools
import json
import os
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from wallspec.sim.campaign import Faults
from wallspec.sim.executor import Executor
from wallspec.spec import load
from wallspec.spec.errors import Refusal
from wallspec.spec.jsonable import finite
from wallspec.spec.model import Spec
from wallspec.verify.checks import run_checks

from .edit import write_spec
from .evaluate import Evaluation, Evaluator
from .history import History
from .plot import plot_progress
from .review import review
from .search import Method, Scored, Search
from .space import Candidate, Entry, Space

HOLDOUT_OFFSET = 1_000_000  # held-out rooms: seeds from seed + this, never a training seed


class TuneError(Refusal):
    """Bad settings or a DIR that does not match them: one line, exit 2."""


@dataclass(frozen=True)
class Settings:
    spec: str
    rooms: int
    holdout_rooms: int
    seed: int
    holdout_seed: int
    max_time_s: float
    method: Method
    noise_std_m: float
    dropout: float

    @property
    def train_seeds(self) -> tuple[int, ...]:
        return tuple(range(self.seed, self.seed + self.rooms))

    @property
    def holdout_seeds(self) -> tuple[int, ...]:
        return tuple(range(self.holdout_seed, self.holdout_seed + self.holdout_rooms))

    def validate(self) -> None:
        if self.rooms < 1 or self.holdout_rooms < 0:
            raise TuneError(
                f"--rooms {self.rooms} --holdout-rooms {self.holdout_rooms}", "use at least 1 training room"
            )
        if set(self.train_seeds) & set(self.holdout_seeds):
            train, held = self.train_seeds, self.holdout_seeds
            raise TuneError(
                f"the held-out rooms (seeds {held[0]}..{held[-1]}) overlap the training rooms (seeds "
                f"{train[0]}..{train[-1]})",
                f"give --holdout-seed {train[-1] + 1} or more, or at most {train[0] - len(held)}",
            )


def _write_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


def _settings_file(out: Path, settings: Settings, spec: Spec, resume: bool) -> None:
    path = out / "tune.json"
    mine = {**asdict(settings), "spec_sha256": spec.sha256}
    if path.exists() or (out / "history.jsonl").exists():
        if not resume:
            raise TuneError(f"{out} already holds a tune", "add --resume to go on with it, or choose another --out")
        theirs = json.loads(path.read_text(encoding="utf-8"))
        differ = sorted(k for k in mine if theirs.get(k) != mine[k])
        if differ:
            raise TuneError(
                f"the tune there used other settings ({', '.join(differ)})", "resume with the same ones", file=str(path)
            )
        return
    out.mkdir(parents=True, exist_ok=True)
    _write_atomic(path, json.dumps(mine, indent=2) + "\n")


def summary(ev: Evaluation, rooms: int) -> dict[str, Any]:
    laps, neg_time, neg_rep = ev.score
    return {
        "rooms": rooms,
        "laps": laps,
        "lap_rate": laps / rooms if rooms else None,
        # against the ceiling (sim.oracle): a failure in a lappable room is the rule base's own
        "lappable_rooms": sum(o.lappable for o in ev.outcomes),
        "laps_in_lappable_rooms": sum(o.lap and o.lappable for o in ev.outcomes),
        "collisions": sum(o.collisions for o in ev.outcomes),
        "mean_lap_time_s": -neg_time,
        "mean_repeated_path": -neg_rep,
        "mean_wall_coverage": sum(o.wall_coverage for o in ev.outcomes) / len(ev.outcomes) if ev.outcomes else None,
    }


def _seconds(value: float | None) -> str:
    return "none" if value is None else f"{value:.1f} s"


def _percent(share: float) -> str:
    return f"{100 * share:.1f} %"


def _evidence(search: Search, best: Scored, n_rooms: int) -> dict[Entry | str, str]:
    """For each change in best: the accepted step that made it, and what it did to the score."""
    records = search.history.records
    chain = search.lineage(best.candidate.key())
    space = search.space
    found: dict[Entry | str, str] = {}
    for a, b in itertools.pairwise(chain):
        ra, rb = records[a], records[b]
        text = (
            f"candidate {rb['n']}: training laps {ra['laps']} -> {rb['laps']} of {n_rooms}, "
            f"mean lap time {_seconds(ra['mean_lap_time_s'])} -> {_seconds(rb['mean_lap_time_s'])}"
        )
        if (ra["laps"], ra["mean_lap_time_s"]) == (rb["laps"], rb["mean_lap_time_s"]):  # won on the tie-break
            text += f", mean repeated path {_percent(ra['mean_repeated_path'])} -> {_percent(rb['mean_repeated_path'])}"
        ca, cb = Candidate.from_key(a), Candidate.from_key(b)
        ea, eb = space.assignment(ca), space.assignment(cb)
        for entry in ea:
            if ea[entry] != eb[entry]:
                found[entry] = text
        pa, pb = space.parameters(ca), space.parameters(cb)
        for p in pa:
            if pa[p] != pb[p]:
                found[p] = text
    return found


def tune(
    spec_path: Path,
    out: Path,
    settings: Settings,
    executor: Executor,
    *,
    budget: int | None,
    time_s: float | None,
    resume: bool = False,
    log: Callable[[str], None] = lambda _line: None,
    evaluator_options: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Run the tune; returns result.json's content. Raises TuneError on bad settings."""
    settings.validate()
    spec = load(spec_path)
    _settings_file(out, settings, spec, resume)
    faults = Faults(noise_std_m=settings.noise_std_m, dropout=settings.dropout)
    options = evaluator_options or {}
    evaluator = Evaluator(executor, settings.train_seeds, settings.max_time_s, faults, **options)
    history = History(out / "history.jsonl")
    if resume:
        log(f"resuming: {history.load()} candidates in {history.path}")
    space = Space(spec)
    deadline = time.monotonic() + time_s if time_s is not None else None
    search = Search(
        space, evaluator, history, seed=settings.seed, budget=budget, deadline=deadline, method=settings.method, log=log
    )
    paper, best = search.run()
    stats = search.stats

    best_spec = space.materialize(best.candidate)
    base, final = space.assignment(space.origin()), space.assignment(best.candidate)
    edits = {e: (base[e], final[e]) for e in base if base[e] != final[e]}
    p0, p1 = space.parameters(space.origin()), space.parameters(best.candidate)
    params = {p: (p0[p], p1[p]) for p in p0 if p0[p] != p1[p]}
    evidence = _evidence(search, best, settings.rooms)
    text = write_spec(spec_path.read_text(encoding="utf-8"), best_spec, edits, params, evidence)
    best_path = out / "best.yaml"
    _write_atomic(best_path, text)
    failed = [r.name for r in run_checks(load(best_path)) if not r.passed]
    if failed:
        raise RuntimeError(f"{best_path}: best.yaml fails {', '.join(failed)} — this is a bug in wallspec tune")

    holdout = Evaluator(executor, settings.holdout_seeds, settings.max_time_s, faults, racing=False)
    n_train, n_hold = settings.rooms, settings.holdout_rooms
    result: dict[str, Any] = {
        "spec": str(spec_path),
        "best": str(best_path),
        "settings": asdict(settings),
        "candidates": {
            "evaluated": stats.evaluated,
            "rejected": stats.rejected,
            "stopped_early": stats.stopped_early,
            "rooms_simulated": stats.simulated,
            "rooms_reused": stats.reused,
            "reused_share": stats.reused / (stats.reused + stats.simulated) if stats.simulated + stats.reused else 0.0,
        },
        "edits": [
            {"k": k, "k1": k1, "direction": way, "old": old, "new": new} for (k, k1, way), (old, new) in edits.items()
        ],
        "parameters": [{"param": p, "old": old, "new": new} for p, (old, new) in params.items()],
        "train": {"paper": summary(paper.evaluation, n_train), "best": summary(best.evaluation, n_train)},
    }
    if n_hold:
        log(f"held-out rooms: {n_hold} from seed {settings.holdout_seed}")
        held_paper = holdout.evaluate(spec)  # best reuses the rooms where no changed entry fired
        changed = space.changed_codes(space.origin(), best.candidate)
        held = {"paper": held_paper, "best": holdout.evaluate(best_spec, held_paper.outcomes, changed)}
        result["holdout"] = {name: summary(ev, n_hold) for name, ev in held.items()}
        result["gap"] = {
            "best_train_minus_holdout": result["train"]["best"]["lap_rate"] - result["holdout"]["best"]["lap_rate"],
            "paper_train_minus_holdout": result["train"]["paper"]["lap_rate"] - result["holdout"]["paper"]["lap_rate"],
        }
        log("review of the spec against best.yaml on the held-out rooms")
        result["review"] = str(
            review(spec_path, best_path, settings.holdout_seeds, faults, settings.max_time_s, executor, out)
        )
    plot_progress(stats.best_curve, n_train, out / "progress.png")
    _write_atomic(out / "result.json", json.dumps(finite(result), indent=2, allow_nan=False) + "\n")
    return result

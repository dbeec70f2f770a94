"""One tune, start to finish: search on the training rooms, then score the spec and the best
on held-out rooms from another seed, and write DIR/.

DIR/ holds ``tune.json`` (the settings; a resumed tune must match them), ``history.jsonl``
(every candidate), ``best.yaml`` (proved by ``wallspec check``), ``result.json`` (paper spec
vs best on training and held-out rooms in every fault setting, and the gap), ``progress.png``
(best score over evaluations) and the review of SPEC against best.yaml on the held-out rooms,
one per setting. When no candidate beats SPEC (no gain) there is no best.yaml, no held-out
runs and no review: ``result.json`` says ``"gain": false``.
"""

from __future__ import annotations

import itertools
import json
import math
import os
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from wallspec.sim.campaign import Faults
from wallspec.sim.controllers import robot_from_spec
from wallspec.sim.executor import Executor
from wallspec.spec import load
from wallspec.spec.errors import Refusal
from wallspec.spec.jsonable import finite
from wallspec.spec.model import Spec
from wallspec.verify.checks import run_checks

from .edit import write_spec
from .evaluate import DEFAULT_SETTINGS, LAP_TIME_MARGIN_S, Evaluation, Evaluator, Score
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
    faults: tuple[Faults, ...] = DEFAULT_SETTINGS  # every candidate is scored in each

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
        if not self.faults:
            raise TuneError("no fault setting", "give at least one --setting (or none for the default two)")
        keys = [f.key() for f in self.faults]
        twice = sorted({k for k in keys if keys.count(k) > 1})
        if twice:
            raise TuneError(f"--setting {twice[0]} is given twice", "give each setting once")

    def check_sectors(self, spec: Spec) -> None:
        """Every blinded sector is one of the spec's."""
        names = [s.name for s in robot_from_spec(spec).sectors]
        for f in self.faults:
            if f.blind_sector is not None and f.blind_sector not in names:
                raise TuneError(
                    f"--setting {f.key()}: the spec has no sector {f.blind_sector!r}",
                    f"blind one of {', '.join(names)}",
                )


def _write_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


def _settings_file(out: Path, settings: Settings, spec: Spec, resume: bool) -> None:
    path = out / "tune.json"
    mine = json.loads(json.dumps({**asdict(settings), "spec_sha256": spec.sha256}))  # as tune.json holds it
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


def summary(ev: Evaluation, rooms: int, settings: tuple[Faults, ...]) -> dict[str, Any]:
    """The robust score's figures, and each setting's."""
    sc = ev.score
    by_setting = []
    for faults, outcomes in zip(settings, ev.runs, strict=True):
        laps = [o for o in outcomes if o.lap]
        times = [o.lap_time_s for o in laps if o.lap_time_s is not None]
        by_setting.append({
            "setting": faults.key(),
            "label": faults.label(),
            "laps": len(laps),
            "lap_rate": len(laps) / rooms if rooms else None,
            # against the ceiling (sim.oracle): a failure in a lappable room is the rule base's own
            "lappable_rooms": sum(o.lappable for o in outcomes),
            "laps_in_lappable_rooms": sum(o.lap and o.lappable for o in outcomes),
            "collisions": sum(o.collisions for o in outcomes),
            "stuck": sum(o.stuck for o in outcomes),
            "mean_lap_time_s": sum(times) / len(times) if times else None,
            "mean_repeated_path": sum(o.repeated_path for o in outcomes) / len(outcomes) if outcomes else None,
            "mean_wall_coverage": sum(o.wall_coverage for o in outcomes) / len(outcomes) if outcomes else None,
        })
    return {
        "rooms": rooms,
        "laps": sc.worst,  # the worst setting's: the score
        "lap_rate": sc.worst / rooms if rooms else None,
        "total_laps": sc.total,
        "mean_lap_time_s": sc.mean_lap_time_s,
        "mean_repeated_path": sc.mean_repeated_path,
        "settings": by_setting,
    }


def _seconds(value: float | None) -> str:
    return "none" if value is None else f"{value:.1f} s"


def _percent(share: float) -> str:
    return f"{100 * share:.1f} %"


def step_evidence(a: dict[str, Any], b: dict[str, Any], n_rooms: int, settings: tuple[Faults, ...]) -> str:
    """What a step from history record ``a`` to ``b`` did, in every setting, with true figures."""
    pairs = zip(settings, a["settings"], b["settings"], strict=True)
    per = ", ".join(f"{f.label()} {pa['laps']} -> {pb['laps']}" for f, pa, pb in pairs)
    text = (
        f"candidate {b['n']}: worst-setting laps {a['laps']} -> {b['laps']} of {n_rooms}; {per}; "
        f"mean lap time {_seconds(a['mean_lap_time_s'])} -> {_seconds(b['mean_lap_time_s'])}"
    )
    ta, tb = a["mean_lap_time_s"], b["mean_lap_time_s"]  # None: no lap
    same_time = ta is None or tb is None or abs(ta - tb) < LAP_TIME_MARGIN_S
    if (a["laps"], a["total_laps"]) == (b["laps"], b["total_laps"]) and same_time:  # won on repeated path
        text += f", mean repeated path {_percent(a['mean_repeated_path'])} -> {_percent(b['mean_repeated_path'])}"
    if not _record_score(b).beats(_record_score(a)):
        text += "; a restart, taken without a gain, that later steps built on"
    return text


def _record_score(record: dict[str, Any]) -> Score:
    time_s = record["mean_lap_time_s"]
    return Score(
        tuple(part["laps"] for part in record["settings"]),
        math.inf if time_s is None else time_s,
        record["mean_repeated_path"],
    )


def _evidence(search: Search, best: Scored, n_rooms: int) -> dict[Entry | str, str]:
    """For each change in best: the accepted step that made it, and what it did to the score."""
    records = search.history.records
    chain = search.lineage(best.candidate.key())
    space = search.space
    found: dict[Entry | str, str] = {}
    for a, b in itertools.pairwise(chain):
        text = step_evidence(records[a], records[b], n_rooms, search.evaluator.settings)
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
    settings.check_sectors(spec)
    _settings_file(out, settings, spec, resume)
    options = evaluator_options or {}
    evaluator = Evaluator(executor, settings.train_seeds, settings.max_time_s, settings.faults, **options)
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
    n_train, n_hold = settings.rooms, settings.holdout_rooms
    gain = best.candidate != space.origin()
    result: dict[str, Any] = {
        "spec": str(spec_path),
        "gain": gain,
        "best": str(out / "best.yaml") if gain else None,
        "settings": asdict(settings),
        "candidates": {
            "evaluated": stats.evaluated,
            "rejected": stats.rejected,
            "stopped_early": stats.stopped_early,
            "rooms_simulated": stats.simulated,
            "rooms_reused": stats.reused,
            "reused_share": stats.reused / (stats.reused + stats.simulated) if stats.simulated + stats.reused else 0.0,
        },
        "edits": [],
        "parameters": [],
        "train": {
            "paper": summary(paper.evaluation, n_train, settings.faults),
            "best": summary(best.evaluation, n_train, settings.faults),
        },
    }
    if gain:
        _write_best(spec_path, out / "best.yaml", search, best, result, n_hold, executor, log)
    plot_progress(stats.best_curve, n_train, out / "progress.png")
    _write_atomic(out / "result.json", json.dumps(finite(result), indent=2, allow_nan=False) + "\n")
    return result


def _write_best(
    spec_path: Path,
    best_path: Path,
    search: Search,
    best: Scored,
    result: dict[str, Any],
    n_hold: int,
    executor: Executor,
    log: Callable[[str], None],
) -> None:
    """best.yaml, proved; then SPEC and best on the held-out rooms, and their reviews, into ``result``."""
    space, settings = search.space, search.evaluator.settings
    spec = space.spec
    best_spec = space.materialize(best.candidate)
    base, final = space.assignment(space.origin()), space.assignment(best.candidate)
    edits = {e: (base[e], final[e]) for e in base if base[e] != final[e]}
    p0, p1 = space.parameters(space.origin()), space.parameters(best.candidate)
    params = {p: (p0[p], p1[p]) for p in p0 if p0[p] != p1[p]}
    evidence = _evidence(search, best, len(search.evaluator.seeds))
    text = write_spec(spec_path.read_text(encoding="utf-8"), best_spec, edits, params, evidence)
    _write_atomic(best_path, text)
    failed = [r.name for r in run_checks(load(best_path)) if not r.passed]
    if failed:
        raise RuntimeError(f"{best_path}: best.yaml fails {', '.join(failed)} — this is a bug in wallspec tune")
    result["edits"] = [
        {"k": k, "k1": k1, "direction": way, "old": old, "new": new} for (k, k1, way), (old, new) in edits.items()
    ]
    result["parameters"] = [{"param": p, "old": old, "new": new} for p, (old, new) in params.items()]
    if not n_hold:
        return
    stored = result["settings"]
    holdout_seeds = tuple(range(stored["holdout_seed"], stored["holdout_seed"] + n_hold))
    holdout = Evaluator(executor, holdout_seeds, search.evaluator.max_time_s, settings, racing=False)
    log(f"held-out rooms: {n_hold} from seed {holdout_seeds[0]}, in {len(settings)} settings")
    held_paper = holdout.evaluate(spec)  # best reuses the runs where no changed entry fired
    changed = space.changed_codes(space.origin(), best.candidate)
    held = {"paper": held_paper, "best": holdout.evaluate(best_spec, held_paper.runs, changed)}
    result["holdout"] = {name: summary(ev, n_hold, settings) for name, ev in held.items()}
    train, hold = result["train"], result["holdout"]
    result["gap"] = {
        "best_train_minus_holdout": train["best"]["lap_rate"] - hold["best"]["lap_rate"],
        "paper_train_minus_holdout": train["paper"]["lap_rate"] - hold["paper"]["lap_rate"],
    }
    result["review"] = {}
    for faults in settings:
        log(f"review of the spec against best.yaml on the held-out rooms, {faults.label()}")
        folder = best_path.parent / "review" / faults.key()
        result["review"][faults.key()] = str(
            review(spec_path, best_path, holdout_seeds, faults, search.evaluator.max_time_s, executor, folder)
        )

"""`wallspec tune` end to end: proofs gate every simulation, determinism, reuse, a real Dask
cluster, resume after SIGKILL, and a small tune whose best.yaml checks and generates."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any, TypeVar

import pytest
from ruamel.yaml import YAML

from tests.conftest import PAPER, ROOT, WALLSPEC, run_cli
from wallspec.sim.campaign import Faults, run_campaign
from wallspec.sim.controllers import controller, robot_from_spec
from wallspec.sim.executor import DaskExecutor, LocalExecutor
from wallspec.sim.jobs import RoomJob
from wallspec.sim.rooms import random_room_info
from wallspec.sim.run import simulate
from wallspec.spec import Spec, load
from wallspec.spec.semantics import Controller as SemanticsController
from wallspec.spec.semantics import direction
from wallspec.tune.evaluate import Evaluator, room_job, run_room
from wallspec.tune.history import History
from wallspec.tune.run import Settings, tune
from wallspec.tune.search import Search, prove
from wallspec.tune.space import Candidate, Space, entry_codes, trace_code
from wallspec.verify.checks import run_checks

T = TypeVar("T")
R = TypeVar("R")
# The real tunes (a Dask cluster, a SIGKILL and resume, the small tune end to end) take tens of
# seconds each: they are marked slow (`make test-slow`), and the three that compare with the
# module's `reference` tune share one xdist worker there (--dist loadgroup): it is run once.
SMALL = Settings(str(PAPER), 6, 0, 3, 1_000_003, 200.0, "local")  # the default two fault settings
BUDGET = 8


class Recording(LocalExecutor):
    """The local pool, keeping every spec it was asked to simulate."""

    def __init__(self) -> None:
        super().__init__()
        self.specs: list[Spec] = []

    def map(self, fn: Callable[[T], R], items: Iterable[T]) -> Iterator[R]:
        batch = list(items)
        self.specs += [t.spec for t in batch if isinstance(t, RoomJob)]
        return super().map(fn, batch)


def _restrictive_spec(tmp_path: Path) -> Path:
    """The paper spec with invariants that leave almost every entry one action."""
    y = YAML(typ="rt")
    data = y.load(PAPER.read_text(encoding="utf-8"))
    extra = [
        ("only_left_when_right_and_front", {"front": True, "right": True, "left": False}, ["forward", "right"]),
        ("never_turn_in_corridor", {"front": False, "left": True, "right": True}, ["left", "right"]),
    ]
    every_side = {"front": True, "left": True, "right": True}
    for side, turn in (("left", "left"), ("right", "right")):  # the turn invariants the paper spec dropped
        data["properties"]["invariants"].append(
            {"name": f"no_{turn}_turn_into_{side}", "doc": "test", "when": {side: True}, "unless": dict(every_side),
             "forbid": [turn]}
        )
    del data["properties"]["mirror"]  # the invariants alone reject an unencoded edit often enough
    for name, when, forbid in extra:
        data["properties"]["invariants"].append({"name": name, "doc": "test", "when": when, "forbid": forbid})
    path = tmp_path / "restrictive.yaml"
    with path.open("w", encoding="utf-8") as f:
        y.dump(data, f)
    return path


def _search(spec: Spec, pool: LocalExecutor, out: Path, *, encode: bool, budget: int) -> Search:
    evaluator = Evaluator(pool, (3,), 60.0, (Faults(),))  # one short room: only what is simulated matters
    search = Search(Space(spec, encode=encode), evaluator, History(out), seed=1, budget=budget, deadline=None)
    search.run()
    return search


def test_no_unproved_candidate_is_simulated(tmp_path: Path) -> None:
    spec = load(_restrictive_spec(tmp_path))
    assert prove(spec) == []
    with Recording() as pool:
        naive = _search(spec, pool, tmp_path / "naive.jsonl", encode=False, budget=4)
        assert naive.stats.rejected >= 4  # without the encoding most edits break an invariant
        assert all(prove(s) == [] for s in pool.specs)
        rejected = [r for r in naive.history.records.values() if r["proof"] == "failed"]
        assert len(rejected) == naive.stats.rejected
        assert all("outcomes" not in r and "invariants" in r["failed_checks"] for r in rejected)
        simulated = {s.sha256 for s in pool.specs}
        space = Space(spec, encode=False)
        assert all(space.materialize(Candidate.from_key(r["key"])).sha256 not in simulated for r in rejected)
        pool.specs.clear()
        encoded = _search(spec, pool, tmp_path / "encoded.jsonl", encode=True, budget=4)
        assert encoded.stats.rejected == 0  # the constraints are never generated
        assert pool.specs and all(prove(s) == [] for s in pool.specs)


def test_reused_runs_equal_fresh_ones(paper: Spec) -> None:
    """Reuse is per setting: in each of the default two, a reused run equals a fresh one."""
    space = Space(paper)
    origin = space.origin()
    seeds = tuple(range(10, 14))  # some of them lapped within 200 s, so laps are reused too
    with LocalExecutor() as pool:
        parents = Evaluator(pool, seeds, 200.0).evaluate(space.materialize(origin)).runs
        parent = [o for outcomes in parents for o in outcomes]
        # the editable orbit fired in fewest rooms: most rooms can be reused
        fired = [
            sum(not {c for e in o.entries for c in entry_codes(e)}.isdisjoint(p.fired) for p in parent)
            for o in space.orbits
        ]
        i = min((n, i) for i, n in enumerate(fired) if n > 0 and len(space.orbits[i].allowed) > 1)[1]
        actions = list(origin.actions)
        actions[i] = next(a for a in space.orbits[i].allowed if a != actions[i])
        cand = Candidate(tuple(actions), origin.values)
        changed = space.changed_codes(origin, cand)
        assert changed
        fast = Evaluator(pool, seeds, 200.0, racing=False).evaluate(space.materialize(cand), parents, changed)
        fresh = Evaluator(pool, seeds, 200.0, reuse=False).evaluate(space.materialize(cand))
    assert fast.reused >= 1 and fast.simulated >= 1 and any(o.lap for o in fresh.outcomes)
    assert fast.runs == fresh.runs
    assert [o.actions_sha256 for o in parents[0]] != [o.actions_sha256 for o in parents[1]]  # two real settings


def _history(out: Path) -> list[dict[str, Any]]:
    return [json.loads(line) for line in (out / "history.jsonl").read_text(encoding="utf-8").splitlines()]


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("tune") / "ref"
    with LocalExecutor() as pool:
        tune(PAPER, out, SMALL, pool, budget=BUDGET, time_s=None)
    return out


@pytest.mark.slow
@pytest.mark.xdist_group("tune")
def test_deterministic_for_a_seed(reference: Path, tmp_path: Path) -> None:
    with LocalExecutor(workers=1) as pool:
        tune(PAPER, tmp_path / "again", SMALL, pool, budget=BUDGET, time_s=None)
    assert (tmp_path / "again" / "history.jsonl").read_bytes() == (reference / "history.jsonl").read_bytes()
    assert (tmp_path / "again" / "best.yaml").read_bytes() == (reference / "best.yaml").read_bytes()
    assert len(_history(reference)) == BUDGET


@pytest.mark.slow
@pytest.mark.xdist_group("tune")
def test_real_dask_cluster_equals_local(reference: Path, tmp_path: Path) -> None:
    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None) as c:  # type: ignore[no-untyped-call]
        with DaskExecutor(c.scheduler_address) as pool:
            assert "2 workers" in pool.description
            tune(PAPER, tmp_path / "dask", SMALL, pool, budget=BUDGET, time_s=None)
        with DaskExecutor(c.scheduler_address) as pool:
            remote = run_campaign(str(PAPER), ["reference"], 3, 40, Faults(), max_time_s=150.0, executor=pool)
    with LocalExecutor() as here:
        local = run_campaign(str(PAPER), ["reference"], 3, 40, Faults(), max_time_s=150.0, executor=here)
    assert (tmp_path / "dask" / "history.jsonl").read_bytes() == (reference / "history.jsonl").read_bytes()

    def stable(runs: list[dict[str, Any]]) -> list[dict[str, Any]]:
        return [{k: v for k, v in r.items() if k != "real_time_factor"} for r in runs]

    assert stable(remote["runs"]) == stable(local["runs"])


@pytest.mark.slow
@pytest.mark.xdist_group("tune")
def test_resume_after_sigkill(reference: Path, tmp_path: Path) -> None:
    out = tmp_path / "killed"
    s = SMALL
    args = [
        *WALLSPEC,
        "tune",
        str(PAPER),
        "--out",
        str(out),
        "--rooms",
        str(s.rooms),
        "--holdout-rooms",
        "0",
        "--seed",
        str(s.seed),
        "--holdout-seed",
        str(s.holdout_seed),
        "--max-time",
        f"{s.max_time_s:g}",
        "--budget",
        str(BUDGET),
    ]
    proc = subprocess.Popen(
        args, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    history = out / "history.jsonl"
    start = time.monotonic()
    while time.monotonic() - start < 120:
        if history.exists() and history.read_bytes().count(b"\n") >= 3:
            break
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    before = history.read_bytes()
    kept = before[: before.rfind(b"\n") + 1]
    assert kept.count(b"\n") >= 3
    assert run_cli(*args[1:]).returncode == 2  # without --resume the tune is not overwritten
    done = run_cli(*args[1:], "--resume")
    assert done.returncode == 0, done.stderr
    after = history.read_bytes()
    assert after.startswith(kept)  # no evaluated candidate lost
    assert after == (reference / "history.jsonl").read_bytes()  # and nothing evaluated twice
    assert (out / "best.yaml").read_bytes() == (reference / "best.yaml").read_bytes()


def test_small_tune_best_checks_and_generates(tmp_path: Path) -> None:
    """The small tune of make test: 20 rooms in the default two settings, 30 candidates (about
    a CPU-minute); it gains 4 -> 5 worst-setting laps."""
    out = tmp_path / "small"
    r = run_cli(
        "tune",
        str(PAPER),
        "--out",
        str(out),
        "--rooms",
        "20",
        "--holdout-rooms",
        "4",
        "--seed",
        "7",
        "--budget",
        "30",
        "--max-time",
        "120",
        timeout=900,  # the machine is shared: the wall time is not its cost
    )
    assert r.returncode == 0, r.stderr
    result = json.loads((out / "result.json").read_text(encoding="utf-8"))
    records = _history(out)
    assert result["candidates"]["evaluated"] == 30 == sum(rec["proof"] == "proved" for rec in records)
    assert result["gain"] and result["train"]["best"]["laps"] > result["train"]["paper"]["laps"]
    paper_laps, best_laps = ([s["laps"] for s in result["train"][n]["settings"]] for n in ("paper", "best"))
    assert all(b >= p for p, b in zip(paper_laps, best_laps, strict=True))  # no worse in any setting
    assert set(result["holdout"]) == {"paper", "best"} and "best_train_minus_holdout" in result["gap"]
    assert (out / "progress.png").stat().st_size > 0
    assert set(result["review"]) == {"none", "noise=0.02,dropout=0.05"}  # one review per setting
    for setting in result["review"]:
        folder = out / "review" / setting
        review_md = (folder / "review.md").read_text(encoding="utf-8")  # the real `wallspec review`
        verdicts = ("better", "worse", "not exercised", "no significant change")
        assert review_md.splitlines()[0].split(":")[0].strip("# *") in verdicts
        assert {"review.html", "review.json", "review.lcov"} <= {p.name for p in folder.iterdir()}
    assert all(r.passed for r in run_checks(load(out / "best.yaml")))
    assert run_cli("check", str(out / "best.yaml")).returncode == 0
    assert run_cli("generate", str(out / "best.yaml"), "--out", str(tmp_path / "gen")).returncode == 0
    assert (tmp_path / "gen" / "c" / "wallfollow.c").exists()


def test_bad_options_exit_2(tmp_path: Path) -> None:
    r = run_cli("tune", str(PAPER), "--out", str(tmp_path), "--budget", "3", "--executor", "ray://x")
    assert r.returncode == 2 and "tcp://HOST:8786" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    r = run_cli("tune", str(PAPER), "--out", str(tmp_path))
    assert r.returncode == 2 and "--budget" in r.stderr
    a_file = tmp_path / "file"
    a_file.write_text("kept\n")
    r = run_cli("tune", str(PAPER), "--out", str(a_file), "--budget", "2")
    assert r.returncode == 2 and r.stderr.strip().splitlines() == [
        f"--out {a_file}: exists and is not a directory — choose a directory"
    ]
    assert a_file.read_text() == "kept\n"
    for setting, line in (
        ("noise=0.2", "--setting 'noise=0.2': noise 0.2 m — use 0 to 0.05 m (sigma)"),
        ("dropout=0.9", "--setting 'dropout=0.9': dropout 0.9 — use a fraction from 0 to 0.5"),
        ("latency=3", "--setting 'latency=3': latency 3 — use 0, 1 or 2 scans"),
        ("noise=x", "--setting 'noise=x': not a number — noise and dropout take numbers, latency a whole number"),
        ("sigma=0.01", "--setting 'sigma=0.01': sigma=0.01 is not a fault — give none, or "
                       "noise=SIGMA_M,dropout=SHARE,latency=SCANS,blind=SECTOR (any of them)"),
        ("blind=back", "--setting blind=back: the spec has no sector 'back' — blind one of front, left, right"),
    ):
        r = run_cli("tune", str(PAPER), "--out", str(tmp_path / "t"), "--budget", "2", "--setting", setting)
        assert r.returncode == 2 and r.stderr.strip().splitlines() == [line], r.stderr
    r = run_cli("tune", str(PAPER), "--out", str(tmp_path / "t"), "--budget", "2", "--setting", "none",
                "--setting", "noise=0,dropout=0")
    assert r.returncode == 2 and r.stderr.strip().splitlines() == [
        "--setting none is given twice — give each setting once"
    ], r.stderr
    r = run_cli("tune", str(PAPER), "--out", str(tmp_path / "t"), "--budget", "2", "--rooms", "10",
                "--holdout-rooms", "5", "--holdout-seed", "8")
    assert r.returncode == 2 and r.stderr.strip().splitlines() == [
        "the held-out rooms (seeds 8..12) overlap the training rooms (seeds 0..9) — give --holdout-seed 10 or more, "
        "or at most -5"
    ], r.stderr
    assert not (tmp_path / "t").exists()


def test_run_room_is_deterministic(paper: Spec) -> None:
    task = room_job(paper, 11, 60.0, Faults())
    assert run_room(task) == run_room(task)


def test_fired_codes_and_the_c_run_equal_the_reference_semantics(paper: Spec) -> None:
    """A room of a candidate runs on its own generated C; its outcome and the trace it fired
    equal a run of the reference semantics, replayed step by step."""
    space = Space(paper)
    origin = space.origin()
    actions = list(origin.actions)
    i = next(j for j, o in enumerate(space.orbits) if len(o.allowed) > 1)
    actions[i] = next(a for a in space.orbits[i].allowed if a != actions[i])
    candidate = space.materialize(Candidate(tuple(actions), origin.values))
    robot = robot_from_spec(candidate)
    for seed in (11, 12):
        outcome = run_room(room_job(candidate, seed, 150.0, Faults()))
        world, _ = random_room_info(seed, robot_radius_m=robot.radius_m)
        ref = simulate(world, robot, controller("reference", candidate), impl="reference", seed=seed,
                       max_time_s=150.0, config=Faults().config(seed))
        assert outcome.actions_sha256 == ref.actions_sha256
        replay = SemanticsController(candidate)
        codes = set()
        for k in ref.k.tolist():
            codes.add(trace_code(k, replay.k1, direction(candidate, replay.fx)))
            replay.step(k)
        assert outcome.fired == tuple(sorted(codes))


def test_a_step_won_on_the_tie_break_says_so_in_its_evidence() -> None:
    """Two steps in best's lineage, scored in two settings: one that gained laps (no
    repeated-path note), one that tied on laps in every setting and on lap time and won on
    repeated path, which its comment must give; both with every setting's laps."""
    from types import SimpleNamespace

    from wallspec.tune.run import _evidence
    from wallspec.tune.space import Candidate

    def record(n: int, laps: tuple[int, int], time_s: float, path: float) -> dict[str, object]:
        return {"n": n, "laps": min(laps), "total_laps": sum(laps), "mean_lap_time_s": time_s,
                "mean_repeated_path": path, "settings": [{"laps": laps[0]}, {"laps": laps[1]}]}

    keys = ["forward|0", "left|0", "left|1"]
    records = {
        keys[0]: record(0, (40, 42), 170.0, 0.20),
        keys[1]: record(4, (44, 46), 175.6, 0.25),
        keys[2]: record(9, (44, 46), 175.6, 0.125),
    }
    space = SimpleNamespace(
        assignment=lambda c: {(1, 2, None): c.actions[0]},
        parameters=lambda c: {"gain": c.values[0]},
    )
    settings = (Faults(0.0, 0.0), Faults(0.02, 0.05))
    search = SimpleNamespace(history=SimpleNamespace(records=records), lineage=lambda key: keys, space=space,
                             evaluator=SimpleNamespace(settings=settings))
    best = SimpleNamespace(candidate=Candidate.from_key(keys[2]))
    found = _evidence(search, best, 100)  # type: ignore[arg-type]
    assert found[(1, 2, None)] == (
        "candidate 4: worst-setting laps 40 -> 44 of 100; noise-free 40 -> 44, noise 2 cm + 5 % dropouts 42 -> 46; "
        "mean lap time 170.0 s -> 175.6 s"
    )
    assert found["gain"] == (
        "candidate 9: worst-setting laps 44 -> 44 of 100; noise-free 44 -> 44, noise 2 cm + 5 % dropouts 46 -> 46; "
        "mean lap time 175.6 s -> 175.6 s, mean repeated path 25.0 % -> 12.5 %"
    )

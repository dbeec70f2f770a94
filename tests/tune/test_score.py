"""The robust score: the worst setting decides, ties need a difference that matters, a
candidate worse than the spec in any setting is never the best, and no gain is said so."""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from tests.conftest import PAPER, run_cli
from wallspec.sim.campaign import Faults
from wallspec.sim.executor import LocalExecutor
from wallspec.spec import Spec, load
from wallspec.tune import run as tune_run
from wallspec.tune.evaluate import (
    DEFAULT_SETTINGS,
    LAP_TIME_MARGIN_S,
    REPEATED_PATH_MARGIN,
    Evaluation,
    RoomOutcome,
    score,
)
from wallspec.tune.history import History
from wallspec.tune.search import Search
from wallspec.tune.space import Space, base_entries, entry_codes

SEEDS = tuple(range(10))
# every run fires every entry of the paper spec, so the search has every move to make
FIRED = tuple(sorted({code for entry in base_entries(load(PAPER)) for code in entry_codes(entry)}))


def first_candidate(spec: Spec) -> str:
    """The sha256 of the search's first candidate, the spec as its space materializes it."""
    space = Space(spec)
    return space.materialize(space.origin()).sha256


def outcome(seed: int, lap: bool, lap_time_s: float = 100.0, repeated: float = 0.1) -> RoomOutcome:
    return RoomOutcome(seed, lap, 0, lap_time_s if lap else None, repeated, 0.9, "0" * 64, FIRED)


def runs(*laps: int, lap_time_s: float = 100.0, repeated: float = 0.1) -> tuple[list[RoomOutcome], ...]:
    """Outcomes in len(laps) settings: the first laps[i] rooms lap in setting i."""
    return tuple([outcome(s, s < n, lap_time_s, repeated) for s in SEEDS] for n in laps)


def test_the_worst_setting_is_the_score() -> None:
    lopsided, even = score(runs(3, 9)), score(runs(5, 5))
    assert lopsided.laps == (3, 9) and lopsided.worst == 3 and lopsided.total == 12
    assert even.worst == 5
    assert even.beats(lopsided) and not lopsided.beats(even)  # 10 laps in all lose to 12 in all
    assert score(runs(9, 3)).worst == 3  # whichever setting it is


def test_ties_go_to_the_sum_then_lap_time_then_repeated_path_beyond_the_margins() -> None:
    base = score(runs(4, 6))
    assert score(runs(4, 7)).beats(base)  # the same worst setting, more laps in all
    assert not base.beats(score(runs(4, 7)))
    faster = LAP_TIME_MARGIN_S
    assert score(runs(4, 6, lap_time_s=100.0 - faster)).beats(base)
    assert not score(runs(4, 6, lap_time_s=100.0 - 0.05)).beats(base)  # 0.05 s: a tie
    assert not base.beats(score(runs(4, 6, lap_time_s=100.0 - 0.05)))  # both ways: the parent stays
    assert not score(runs(4, 6, lap_time_s=100.0 + faster)).beats(base)
    less = REPEATED_PATH_MARGIN
    assert score(runs(4, 6, repeated=0.1 - 1.5 * less)).beats(base)
    assert not score(runs(4, 6, repeated=0.1 - less / 2)).beats(base)
    assert not score(runs(0, 0)).beats(score(runs(0, 0)))  # no lap anywhere: no lap time to compare


@given(
    st.lists(st.integers(0, 10), min_size=2, max_size=2),
    st.lists(st.integers(0, 10), min_size=2, max_size=2),
    st.floats(50, 200),
    st.floats(50, 200),
)
def test_beats_is_a_strict_order_on_laps(a: list[int], b: list[int], ta: float, tb: float) -> None:
    sa, sb = score(runs(*a, lap_time_s=ta)), score(runs(*b, lap_time_s=tb))
    assert not (sa.beats(sb) and sb.beats(sa))
    assert not sa.beats(sa)
    if min(a) != min(b):
        assert sa.beats(sb) == (min(a) > min(b))


@dataclass
class Scripted:
    """An evaluator whose scores are given: the spec itself gets ``spec_laps`` per setting, the
    first candidates the next entries of ``candidates`` in turn, every later one no lap."""

    spec_sha256: str
    spec_laps: tuple[int, int]
    candidates: list[tuple[tuple[int, int], float]]  # laps per setting, mean lap time
    seeds: tuple[int, ...] = SEEDS
    max_time_s: float = 100.0
    settings: tuple[Faults, ...] = DEFAULT_SETTINGS

    def evaluate(
        self,
        spec: Spec,
        parent: Sequence[Sequence[RoomOutcome]] | None = None,
        changed: set[int] | None = None,
        best_worst: int = 0,
    ) -> Evaluation:
        if spec.sha256 == self.spec_sha256:
            laps, time_s = self.spec_laps, 100.0
        else:
            laps, time_s = self.candidates.pop(0) if self.candidates else ((0, 0), 100.0)
        return Evaluation(runs(*laps, lap_time_s=time_s), True, 2 * len(SEEDS), 0)


def _search(paper: Spec, evaluator: Scripted, history: Path, budget: int) -> Search:
    return Search(Space(paper), evaluator, History(history), seed=1, budget=budget,  # type: ignore[arg-type]
                  deadline=None)


def test_a_candidate_worse_than_the_spec_in_one_setting_is_never_best(paper: Spec, tmp_path: Path) -> None:
    # The first candidate helps noise-free and breaks noisy: 4 -> 8 noise-free, 6 -> 5 noisy.
    # Its worst setting (5) beats the spec's (4), so the search goes on from it, but it is not
    # the best; the second is better than the spec in both (5, 6) and is.
    regress = ((8, 5), 100.0)
    scripted = Scripted(first_candidate(paper), (4, 6), [regress, ((5, 6), 100.0)])
    search = _search(paper, scripted, tmp_path / "h.jsonl", budget=3)
    spec_itself, best = search.run()
    assert spec_itself.evaluation.score.laps == (4, 6)
    assert best.evaluation.score.laps == (5, 6) and best.index == 3
    alone = Scripted(first_candidate(paper), (4, 6), [regress])
    spec_itself, best = _search(paper, alone, tmp_path / "alone.jsonl", budget=4).run()
    assert best is spec_itself  # (8, 5) and the no-lap ones after it: nothing is best but the spec


def test_no_gain_within_the_margins_keeps_the_spec(paper: Spec, tmp_path: Path) -> None:
    tie = ((4, 6), 100.0 - LAP_TIME_MARGIN_S / 2)  # the same laps, half a second faster
    scripted = Scripted(first_candidate(paper), (4, 6), [tie, tie, tie])
    spec_itself, best = _search(paper, scripted, tmp_path / "h.jsonl", budget=4).run()
    assert best is spec_itself


def test_a_tune_with_no_gain_writes_no_best_yaml(
    paper: Spec, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Every edit scores within the margins of the spec: result.json says so, no best.yaml,
    no held-out runs."""
    tie = ((4, 6), 100.0 - LAP_TIME_MARGIN_S / 2)
    scripted = Scripted(first_candidate(paper), (4, 6), [tie] * 5)
    monkeypatch.setattr(tune_run, "Evaluator", lambda *_a, **_k: scripted)
    settings = tune_run.Settings(str(PAPER), len(SEEDS), 5, 0, 1_000_000, 100.0, "local")
    out = tmp_path / "t"
    with LocalExecutor(workers=1) as pool:
        result = tune_run.tune(PAPER, out, settings, pool, budget=5, time_s=None)
    assert result["gain"] is False and result["best"] is None and "holdout" not in result
    assert not (out / "best.yaml").exists()
    assert json.loads((out / "result.json").read_text(encoding="utf-8"))["gain"] is False
    assert [s["laps"] for s in result["train"]["best"]["settings"]] == [4, 6]


def test_no_gain_exits_3_with_one_line(tmp_path: Path) -> None:
    """A budget of one is the spec alone: nothing can beat it."""
    out = tmp_path / "t"
    r = run_cli("tune", str(PAPER), "--out", str(out), "--rooms", "2", "--holdout-rooms", "0", "--budget", "1",
                "--max-time", "20")
    assert r.returncode == 3, r.stderr
    lines = [line for line in r.stderr.splitlines() if line.startswith("tune: no gain")]
    assert len(lines) == 1 and "the spec is unchanged and no best.yaml was written" in lines[0]
    assert not (out / "best.yaml").exists() and (out / "result.json").exists()
    assert load(PAPER).sha256 == json.loads((out / "tune.json").read_text(encoding="utf-8"))["spec_sha256"]


def test_evidence_states_every_setting() -> None:
    a = {"n": 0, "laps": 4, "total_laps": 10, "mean_lap_time_s": 120.0, "mean_repeated_path": 0.2,
         "settings": [{"laps": 4}, {"laps": 6}]}
    b = {"n": 7, "laps": 5, "total_laps": 11, "mean_lap_time_s": 118.0, "mean_repeated_path": 0.2,
         "settings": [{"laps": 6}, {"laps": 5}]}
    assert tune_run.step_evidence(a, b, 10, DEFAULT_SETTINGS) == (
        "candidate 7: worst-setting laps 4 -> 5 of 10; noise-free 4 -> 6, noise 2 cm + 5 % dropouts 6 -> 5; "
        "mean lap time 120.0 s -> 118.0 s"
    )
    tied = {**a, "n": 9, "mean_lap_time_s": 119.5, "mean_repeated_path": 0.1}
    assert tune_run.step_evidence(a, tied, 10, DEFAULT_SETTINGS).endswith(
        "mean lap time 120.0 s -> 119.5 s, mean repeated path 20.0 % -> 10.0 %"
    )
    restart = {**b, "n": 12, "laps": 3, "total_laps": 9, "settings": [{"laps": 3}, {"laps": 6}]}
    assert tune_run.step_evidence(b, restart, 10, DEFAULT_SETTINGS) == (
        "candidate 12: worst-setting laps 5 -> 3 of 10; noise-free 6 -> 3, noise 2 cm + 5 % dropouts 5 -> 6; "
        "mean lap time 118.0 s -> 118.0 s; a restart, taken without a gain, that later steps built on"
    )


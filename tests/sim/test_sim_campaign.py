"""Campaign jobs: plots only when asked, one spec and target load per worker."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from tests.conftest import PAPER, run_cli
from wallspec.sim import campaign
from wallspec.sim.campaign import Faults, Job, run_campaign
from wallspec.spec import Spec, load
from wallspec.verify.targets import Target, load_target


def test_by_default_failures_are_saved_without_plots(tmp_path: Path) -> None:
    result = run_campaign(str(PAPER), ["python"], 2, 5, Faults(), max_time_s=20.0, out_dir=tmp_path, workers=1)
    assert [r["lap_completed"] for r in result["runs"]] == [False, False]  # 20 s is too short for a lap
    failures = tmp_path / "failures"
    assert sorted(p.name for p in failures.iterdir()) == ["room-5.yaml", "room-6.yaml"]
    assert all("replay" in r for r in result["runs"])


def test_plots_all_draws_laps_too(tmp_path: Path) -> None:
    # Room 1009 is lapped in about 69 s; room 1010 is not lapped within 100 s.
    result = run_campaign(
        str(PAPER), ["python"], 2, 1009, Faults(), max_time_s=100.0, out_dir=tmp_path, workers=1, plots="all"
    )
    laps = {r["seed"]: r["lap_completed"] for r in result["runs"]}
    assert laps == {1009: True, 1010: False}
    assert (tmp_path / "laps" / "room-1009_python_trajectory.png").exists()
    assert (tmp_path / "failures" / "room-1010_python_k.svg").exists()
    assert not (tmp_path / "laps" / "room-1010_python_trajectory.png").exists()
    assert not (tmp_path / "failures" / "room-1009.yaml").exists()


def test_a_worker_loads_the_spec_and_target_once(monkeypatch: pytest.MonkeyPatch) -> None:
    loads: list[str] = []
    targets: list[str] = []

    def counted_load(path: str) -> Spec:
        loads.append(path)
        return load(path)

    def counted_target(impl: str, *args: Any) -> Target:
        targets.append(impl)
        return load_target(impl, *args)

    monkeypatch.setattr(campaign, "load", counted_load)
    monkeypatch.setattr(campaign, "load_target", counted_target)
    campaign._worker_spec.cache_clear()
    campaign._worker_target.cache_clear()
    try:
        records = [
            campaign.run_job(Job(str(PAPER), impl, seed, Faults(), 3.0, None, "generated", "build"))
            for seed in (1, 2, 3)
            for impl in ("python", "reference")
        ]
    finally:
        campaign._worker_spec.cache_clear()
        campaign._worker_target.cache_clear()
    assert loads == [str(PAPER)]
    assert targets == ["python", "reference"]
    # Each job still starts from the initial history: the same room gives the same actions.
    by_seed = {(r["seed"], r["impl"]): r["actions_sha256"] for r in records}
    assert all(by_seed[(s, "python")] == by_seed[(s, "reference")] for s in (1, 2, 3))


def test_unknown_plots_choice_exits_2(tmp_path: Path) -> None:
    result = run_cli("sim", "--campaign", "1", "--plots", "some", "--out", str(tmp_path))
    assert result.returncode == 2 and "'--plots': 'some' is not one of 'none', 'failed', 'all'" in result.stderr

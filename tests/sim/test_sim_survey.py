"""Random-room statistics: every run lands in exactly one class, and the summary counts them.
The full 200-room measurement is `wallspec sim --campaign 200` (see docs/simulation.md)."""

from __future__ import annotations

from tests.conftest import PAPER
from wallspec.sim.campaign import Faults, run_campaign
from wallspec.sim.executor import LocalExecutor
from wallspec.sim.survey import FAILURE_MODES


def test_campaign_rows_are_classified_and_summarized() -> None:
    with LocalExecutor(1) as pool:
        result = run_campaign(str(PAPER), ["reference"], 3, 1000, Faults(), max_time_s=120.0, executor=pool)
    runs = result["runs"]
    assert len(runs) == 3 and all(r["mode"] == "lap" or r["mode"] in FAILURE_MODES for r in runs)
    assert all(r["lap_completed"] == (r["mode"] == "lap") for r in runs)
    summary = result["targets"]["reference"]["survey"]
    assert summary["rooms"] == 3 and set(summary["lap_rate_by_group"]) >= {"all", "with notch"}
    assert sum(summary["modes"].values()) == 3


def test_campaign_rows_say_where_the_guard_fired() -> None:
    with LocalExecutor(1) as pool:
        result = run_campaign(str(PAPER), ["reference"], 2, 1000, Faults(), max_time_s=40.0, executor=pool)
    runs, target = result["runs"], result["targets"]["reference"]
    assert all(isinstance(r["guard_scans"], int) and r["guard_scans"] >= 0 for r in runs)
    assert target["guard_rooms"] == [r["seed"] for r in runs if r["guard_scans"] > 0]
    assert target["guard_scans"] == sum(r["guard_scans"] for r in runs)

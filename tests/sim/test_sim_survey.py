"""Random-room survey.  The full survey is a measurement, not a test: it runs only when
``WALLSPEC_SIM_SURVEY=<rooms>`` is set (and writes JSON to ``WALLSPEC_SIM_SURVEY_OUT`` if
given); by default a three-room smoke test checks the machinery."""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from pathlib import Path

import pytest

from sim.robot import Controller
from sim.survey import FAILURE_MODES, summarize, survey_rooms, to_records
from tests.sim.conftest import paper_robot


def test_survey_smoke(rule_controller: Callable[[], Controller]) -> None:
    rows = survey_rooms(rule_controller, paper_robot(), impl="stand-in", count=3,
                        first_seed=1000, max_time_s=120.0)
    assert len(rows) == 3
    assert all(r.mode == "lap" or r.mode in FAILURE_MODES for r in rows)
    s = summarize(rows)
    assert s["rooms"] == 3 and set(s["lap_rate_by_group"]) >= {"all", "with notch"}


@pytest.mark.skipif(
    not os.environ.get("WALLSPEC_SIM_SURVEY"),
    reason="set WALLSPEC_SIM_SURVEY=<rooms> to run the random-room survey",
)
def test_random_room_survey(rule_controller: Callable[[], Controller]) -> None:
    count = int(os.environ["WALLSPEC_SIM_SURVEY"])
    rows = survey_rooms(rule_controller, paper_robot(), impl="stand-in", count=count)
    summary = summarize(rows)
    out = os.environ.get("WALLSPEC_SIM_SURVEY_OUT")
    if out:
        Path(out).write_text(json.dumps({"summary": summary, "rooms": to_records(rows)}, indent=1))
    print(json.dumps(summary, indent=1))
    assert summary["rooms"] == count

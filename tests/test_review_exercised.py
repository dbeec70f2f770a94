"""Whether a review's runs exercised each changed entry, and the verdict when they did not."""

from __future__ import annotations

from typing import Any

import pytest

from wallspec.review.outcome import NOT_EXERCISED, judged, parameters_not_exercised
from wallspec.spec import Spec
from wallspec.spec.semantics import resolve
from wallspec.verify.diff import Change, SpecDiff


def _records(paper: Spec, action: str) -> list[dict[str, Any]]:
    """One run per side in which only cells resolving to ``action`` decided."""
    cells = [[k, k1, w, 3] for k in paper.state_ids for k1 in paper.state_ids for w in ("cw", "ccw")
             if resolve(paper, k, k1, w) == action]  # fmt: skip
    assert cells
    return [{"world": "w", "old": {"cells": cells}, "new": {"cells": cells}}]


def _silent(paper: Spec, decided: str, *names: str) -> set[str]:
    d = SpecDiff([], [], [Change(n, 0, 1) for n in names])
    return {p["name"] for p in parameters_not_exercised(_records(paper, decided), (paper, paper), d)}


@pytest.mark.parametrize(
    ("name", "decided", "silent"),
    [
        ("motion.follow_distance_m", "forward", False),  # the follow action drove
        ("motion.follow_distance_m", "right", True),  # only turns: the law never ran
        ("motion.sides.cw.bearing_deg", "left", True),
        ("actions.left.omega_radps", "left", False),
        ("actions.left.omega_radps", "right", True),
        ("invalid_input.action", "forward", True),  # the simulator never feeds an invalid state
        ("sensing.threshold_m", "right", False),  # read at every scan
        ("counter.width_bits", "right", False),
        ("initial.k1", "right", False),
    ],
)
def test_a_parameter_is_exercised_when_what_reads_it_decided(
    paper: Spec, name: str, decided: str, silent: bool
) -> None:
    assert (name in _silent(paper, decided, name)) is silent


def test_a_silent_entry_turns_any_verdict_but_worse_into_not_exercised() -> None:
    d = SpecDiff([], [], [Change("invalid_input.action", "stop", "left"), Change("sensing.threshold_m", 0.7, 0.5)])
    silent = [{"name": "invalid_input.action", "reason": "never"}]
    for word in ("better", "no significant change"):
        verdict, reasons = judged(word, ["outcome"], d, [], silent)
        assert verdict == NOT_EXERCISED
        assert reasons == ["cannot judge: 1 of 2 changed entries took effect in no run", "outcome"]
    assert judged("worse", ["regression"], d, [], silent) == ("worse", ["regression"])
    assert judged("better", ["outcome"], d, [], []) == ("better", ["outcome"])

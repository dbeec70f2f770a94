"""The guard's z3 property can fail: a guard whose contact width is below radius + margin lets
a forward command through, and the proof finds the return that shows it."""

from __future__ import annotations

from dataclasses import replace

import pytest

from tests.conftest import PAPER
from wallspec.spec import load, semantics
from wallspec.verify import guard


def test_the_paper_guard_is_proved() -> None:
    assert guard.contact_counterexample(load(PAPER)) is None
    assert guard.passthrough_counterexample(load(PAPER)) is None


def test_a_guard_narrower_than_the_body_is_caught(monkeypatch: pytest.MonkeyPatch) -> None:
    spec = load(PAPER)
    real = semantics.guard(spec)
    assert real is not None
    narrow = replace(real, margin_mm=real.margin_mm + 40, bend_mm=-60)  # width 40 mm short of radius + margin
    monkeypatch.setattr(semantics, "guard", lambda _spec: narrow)
    with pytest.raises(AssertionError):  # the proof refuses a width below radius + margin outright
        guard.contact_counterexample(spec)

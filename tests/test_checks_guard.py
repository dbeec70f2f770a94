"""The guard's z3 property can fail. A guard whose contact width is below radius + margin (the
bug of a sign slip in the arc's bend) lets a return inside radius + margin through, and
`guard_stops_at_contact` fails with that return. The proof's encoding of a beam's clearance
agrees with the semantics the targets are generated from, so a change to either shows."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest
import z3
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.conftest import PAPER
from wallspec.commands.common import check_problems
from wallspec.spec import load, semantics
from wallspec.verify import guard
from wallspec.verify.checks import run_checks


def test_the_paper_guard_is_proved() -> None:
    assert guard.contact_counterexample(load(PAPER)) is None
    assert guard.passthrough_counterexample(load(PAPER)) is None


def test_a_guard_narrower_than_the_body_fails_the_check_with_a_counterexample(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    spec = load(PAPER)
    real = semantics.guard(spec)
    assert real is not None
    narrow = replace(real, bend_mm=-40)  # width 40 mm short of radius + margin
    contact_mm = real.radius_mm + real.margin_mm
    # the mutation is a real bug: a return straight ahead inside radius + margin no longer stops forward
    inside = contact_mm - 1
    assert semantics.clearance(real, [(inside, 0)]) == 0
    assert semantics.guarded_v(narrow, 200, semantics.clearance(narrow, [(inside, 0)])) > 0
    monkeypatch.setattr(semantics, "guard", lambda _spec: narrow)
    result = next(r for r in run_checks(spec) if r.name == "guard_stops_at_contact")
    assert result.status == "failed", result.message
    cx = result.counterexample
    assert cx is not None
    assert 1 <= cx["range_mm"] < contact_mm  # a return inside radius + margin ...
    assert abs(cx["bearing_mdeg"]) <= semantics.QUARTER_TURN_MDEG  # ... ahead ...
    assert cx["guarded_v_mmps"] > 0  # ... and forward survives the guard
    width = contact_mm - 40  # the width is radius + margin + bend
    assert f"the guard's width is {width} mm against radius + margin {contact_mm} mm" in result.message
    assert result.location == [f"{spec.path}:1:1"]  # the paper has no safety block: the spec's start
    line = check_problems(spec, [result])[0][1]
    assert line.startswith(f"{spec.path}:1:1: guard_stops_at_contact failed: ")
    assert "generator defect" in line.partition(" — ")[2]  # no safety block can break it


def _encoded(g: semantics.Guard, r: int, a: int) -> int:
    """The proof's beam clearance with the sines and the root the semantics computes."""
    rv = z3.Int("r")
    clear, defined = guard.beam_clearance(g, rv)
    bearing = abs(a)
    sin_y = semantics.sin_q(bearing)
    sin_x = semantics.sin_q(semantics.QUARTER_TURN_MDEG - bearing)
    y = r * sin_y >> semantics.SIN_Q
    root = math.isqrt(max(0, g.width_mm * g.width_mm - y * y))  # unused beside the area (y >= width)
    solver = z3.Solver()
    solver.add(defined, rv == r, z3.Int("sin_lateral") == sin_y, z3.Int("sin_ahead") == sin_x, z3.Int("isqrt") == root)
    assert solver.check() == z3.sat
    return int(solver.model().eval(clear).as_long())


@settings(max_examples=150, deadline=None)
@given(st.data())
def test_the_proof_encodes_the_semantics_beam_clearance(data: st.DataObject) -> None:
    g = semantics.guard(load(PAPER))
    assert g is not None
    r = data.draw(st.one_of(st.integers(1, g.reach_mm - 1), st.sampled_from([g.width_mm - 1, g.width_mm])))
    a = data.draw(st.integers(-semantics.QUARTER_TURN_MDEG, semantics.QUARTER_TURN_MDEG))
    meant = semantics.beam_clearance(g, r, a)
    # a return beside the swept area (None) leaves the lookahead free, as the encoding says
    assert _encoded(g, r, a) == (g.lookahead_mm if meant is None else min(meant, g.lookahead_mm))

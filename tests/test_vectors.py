"""Conformance vectors for any counter width: the closed-form run-length expectations equal
the reference stepped one step at a time, width 32 never expands its 2^31-step runs, and
a counter set from outside its range is clamped before a step counts, in every target."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.conftest import ROOT
from tests.support.specgen import general, write
from wallspec.codegen.python.target import load_python
from wallspec.codegen.vectors import run_sequence, vectors
from wallspec.spec import Spec, load
from wallspec.spec.semantics import Controller

_SPECS: dict[tuple[int, bool], Spec] = {}


def _spec(tmp: Path, width: int, saturate: bool) -> Spec:
    if (width, saturate) not in _SPECS:
        _SPECS[(width, saturate)] = load(write(general(2, width, saturate), tmp / f"w{width}{saturate}.yaml"))
    return _SPECS[(width, saturate)]


@settings(max_examples=150, deadline=None)
@given(
    width=st.integers(1, 6),
    saturate=st.booleans(),
    steps=st.lists(st.tuples(st.integers(0, 5), st.integers(0, 90)), max_size=8),
    k1=st.integers(0, 5),
    fx=st.integers(-100, 100),
)
def test_closed_form_equals_the_reference_step_by_step(
    tmp_path_factory: pytest.TempPathFactory, width: int, saturate: bool, steps: list[tuple[int, int]], k1: int, fx: int
) -> None:
    spec = _spec(tmp_path_factory.getbasetemp(), width, saturate)  # 4 states: k = 0 and 5 are invalid
    ctl = Controller(spec)
    ctl.k1, ctl.fx = k1, fx
    stepped = [ctl.step(k) for k, n in steps for _ in range(n)]
    actions, k1_end, fx_end = run_sequence(spec, steps, k1, fx)
    assert [a for a, n in actions for _ in range(n)] == stepped
    assert (k1_end, fx_end) == (ctl.k1, ctl.fx)


def _sequence(data: dict[str, Any], key: str, name: str) -> dict[str, Any]:
    found: dict[str, Any] = next(s for s in data[key] if s["name"] == name)
    return found


def test_a_32_bit_counter_gets_vectors_that_reach_its_bounds(tmp_path: Path) -> None:
    spec = load(write(general(3, 32), tmp_path / "w32.yaml"))
    data = vectors(spec)  # used to build a 2^31-step list and die with MemoryError
    up = _sequence(data, "from_state", "near_max_up_then_every_state")
    assert up["start"] == {"k1": 1, "fx": 2**31 - 3} and up["steps"][0] == [1, 6 + 1]  # k = 1 six times, then 1..8
    assert sum(n for _, n in up["actions"]) == 6 + 8
    # k1 = 1 counts up and k1 = 2 down: saturated at 2^31 - 1, then k = 3 after k1 = 2 counts down once.
    assert up["final"] == {"k1": 8, "fx": 2**31 - 2}
    down = _sequence(data, "from_state", "near_min_down_then_every_state")
    assert down["final"] == {"k1": 8, "fx": -(2**31)}  # saturated; 1..8 then count up once and down once
    # No from-initial run to the bounds of a 32-bit counter: 2^31 steps are left out.
    assert not any(s["name"].startswith("saturate") for s in data["sequences"])


def test_a_16_bit_counter_saturates_from_the_initial_state(tmp_path: Path) -> None:
    spec = load(write(general(2, 16), tmp_path / "w16.yaml"))
    up = _sequence(vectors(spec), "sequences", "saturate_up_then_every_state")
    assert up["steps"][0] == [1, 32767 + 3 + 1]  # then k = 1..4
    assert up["final"]["fx"] == 32767 - 1  # saturated, then k = 3 after k1 = 2 counts down once


def test_the_python_controller_clamps_a_counter_set_outside_its_range(paper: Spec) -> None:
    """fx = 1000 on an 8-bit counter: clamped to 127 before the step counts, as the
    reference does (the generated Controller used to count from 1000)."""
    module = load_python(paper, ROOT / "generated")
    for k1, expected in ((2, 127), (4, 126), (1, 127)):  # k1 = 2 counts up, 4 down, 1 leaves it
        ctl, ref = module.Controller(), Controller(paper)
        ctl.k1 = ref.k1 = k1
        ctl.fx = ref.fx = 1000
        assert ctl.step(3) == ref.step(3)
        assert ctl.fx == ref.fx == expected


def test_the_vectors_hold_counters_set_outside_their_range(paper: Spec) -> None:
    data = vectors(paper)
    outside = [s for s in data["from_state"] if s["name"].startswith("fx_set_outside_range_")]
    assert {s["start"]["fx"] for s in outside} == {128, -129, 1000, -1000, 2**31 - 1, -(2**31)}
    # The int8_t of C and Rust can hold none of them: those runners skip them, Python runs all.
    assert all(s["start_bits"] > 8 for s in outside)
    assert all(paper.counter.min <= s["final"]["fx"] <= paper.counter.max for s in outside)

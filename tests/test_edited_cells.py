"""`check` names an edited cell first only for a copy of the default spec being edited: a spec
with other states is not one (at 7 sensors every one of its 32 768 cells differs, and the mirror
proof was asked about each), and the state lookup classify uses is the states' own predicates."""

from __future__ import annotations

from itertools import product
from pathlib import Path

import pytest

from tests.conftest import PAPER, run_cli
from tests.support.specgen import synthetic, write
from wallspec.commands.check import edited_cells
from wallspec.spec import load
from wallspec.spec.semantics import classify


def test_a_spec_with_other_states_has_no_edited_cells(tmp_path: Path) -> None:
    assert edited_cells(load(write(synthetic(4), tmp_path / "four.yaml"))) == frozenset()


def test_an_edited_copy_names_its_edited_cells(tmp_path: Path) -> None:
    text = PAPER.read_text(encoding="utf-8")
    row = "    1: [forward, left, fx, right, left, right, fx, fx]"
    assert row in text, "the paper's Table 1 row 1 moved"
    edited = tmp_path / "edited.yaml"
    edited.write_text(text.replace(row, row.replace("left", "forward", 1)), encoding="utf-8")
    assert edited_cells(load(edited)) == {(1, 2, "cw"), (1, 2, "ccw")}


@pytest.mark.parametrize("sensors", [3, 4, 5, 6])
def test_classify_is_the_first_state_whose_predicate_holds(tmp_path: Path, sensors: int) -> None:
    spec = load(write(synthetic(sensors), tmp_path / "spec.yaml"))
    names = [s.name for s in spec.sensors]
    for flags in product((False, True), repeat=sensors):
        values = dict(zip(names, flags, strict=True))
        first = next((state.id for state in spec.states if state.holds(values)), 0)
        assert classify(spec, flags) == first


def test_generate_names_the_same_edited_cell_as_check(tmp_path: Path) -> None:
    text = PAPER.read_text(encoding="utf-8")
    row = "    1: [forward, left, fx, right, left, right, fx, fx]"
    edited = tmp_path / "edited.yaml"  # k=1, k1=6 goes forward, its mirror partner k1=5 still turns
    edited.write_text(text.replace(row, "    1: [forward, left, fx, right, left, forward, fx, fx]"), encoding="utf-8")
    checked = run_cli("check", str(edited))
    generated = run_cli("generate", str(edited), "--out", str(tmp_path / "gen"))
    assert checked.returncode == generated.returncode == 1
    said = [next(line for line in r.stderr.splitlines() if "mirror failed" in line) for r in (checked, generated)]
    assert said[1].startswith(said[0].partition(" — ")[0]), said  # the same place, cell and counterexample
    assert "k=1, k1=6" in said[0], said[0]

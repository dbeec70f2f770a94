"""Loader limits from the second hostile-input campaign: floods under the size cap are
refused with a capped list of problems (and a count of the rest), list sizes are capped in
the schema, only YAML 1.2 is read, integers are integers, and sectors are half-open arcs
whose empty and beamless forms never reach the simulator as a crash."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from tests.conftest import PAPER
from tests.support import floods
from wallspec.spec import SpecError, load
from wallspec.spec.model import Sensor
from wallspec.spec.semantics import perceive_scan
from wallspec.spec.yamlsafe import MAX_BYTES, MAX_PROBLEMS


def _paper_with(old: str, new: str) -> str:
    """The paper spec with one edit; an edit that no longer matches the spec fails here."""
    text = PAPER.read_text(encoding="utf-8")
    assert text.count(old) == 1, f"{old!r} is not in the paper spec once"
    return text.replace(old, new)


def _refused(tmp_path: Path, text: str | bytes) -> SpecError:
    path = tmp_path / "spec.yaml"
    if isinstance(text, str):
        path.write_text(text, encoding="utf-8")
    else:
        path.write_bytes(text)
    with pytest.raises(SpecError) as caught:
        load(path)
    return caught.value


def test_a_flood_of_unknown_keys_is_refused_with_capped_problems_and_a_count(tmp_path: Path) -> None:
    raw = floods.unknown_keys()
    assert MAX_BYTES - 100 < len(raw) <= MAX_BYTES
    keys = raw.count(b"\n  x")
    error = _refused(tmp_path, raw)
    assert len(error.problems) == MAX_PROBLEMS and error.omitted == keys - MAX_PROBLEMS
    # The first ones in file order: meta starts on line 8, so x0 is on line 9.
    first = error.problems[0]
    assert (first.location.line, first.location.col) == (9, 3) and first.what == "unknown key 'x0'"


@pytest.mark.parametrize(
    ("flood", "words"),
    [
        ("invariants", "'invariants' has"),
        ("examples", "'examples' has"),
        ("when_list", "'when' has"),
    ],
)
def test_a_flood_of_entries_is_one_problem_at_the_list(tmp_path: Path, flood: str, words: str) -> None:
    error = _refused(tmp_path, floods.FLOODS[flood]())
    assert len(error.problems) == 1 and words in error.problems[0].what, error.problems
    assert "use at most" in error.problems[0].fix


def test_a_thousand_invariants_load(tmp_path: Path) -> None:
    text = PAPER.read_text(encoding="utf-8")
    extra = "".join(f"    - {{name: i{i}, doc: d, when: {{front: true}}, forbid: [forward]}}\n" for i in range(999))
    path = tmp_path / "spec.yaml"
    path.write_text(text.replace("  invariants:\n", "  invariants:\n" + extra, 1), encoding="utf-8")
    assert len(load(path).invariants) == 1000


@pytest.mark.parametrize("version", ["1.1", "1.0", "2.0"])
def test_a_yaml_version_other_than_1_2_is_refused_with_a_position(tmp_path: Path, version: str) -> None:
    error = _refused(tmp_path, f"# a comment\n%YAML {version}\n---\n" + PAPER.read_text(encoding="utf-8"))
    assert [(p.location.line, p.location.col) for p in error.problems] == [(2, 1)]
    assert f"declares YAML '{version}'" in error.problems[0].what


def test_a_yaml_1_2_directive_is_read(tmp_path: Path) -> None:
    path = tmp_path / "spec.yaml"
    path.write_text("%YAML 1.2\n---\n" + PAPER.read_text(encoding="utf-8"), encoding="utf-8")
    assert load(path).states[0].name == "clear"


def test_a_float_counter_width_is_refused_like_other_integers(tmp_path: Path) -> None:
    error = _refused(tmp_path, PAPER.read_text(encoding="utf-8").replace("width_bits: 8", "width_bits: 8.0"))
    assert len(error.problems) == 1 and "'width_bits' must be a whole number" in error.problems[0].what


@pytest.mark.parametrize(("low", "high"), [(180, -180), (30, 30), (-90, -90)])
def test_an_empty_sector_is_refused_at_its_end(tmp_path: Path, low: int, high: int) -> None:
    text = _paper_with("from_deg: -25, to_deg: 25", f"from_deg: {low}, to_deg: {high}")
    error = _refused(tmp_path, text)
    assert len(error.problems) == 1 and "is empty" in error.problems[0].what
    line = next(i for i, row in enumerate(text.splitlines(), 1) if f"to_deg: {high}" in row and "front" in row)
    assert error.problems[0].location.line == line


def test_sectors_are_half_open_arcs_that_wrap() -> None:
    front = Sensor("front", -30, 30, 0)
    assert front.contains(-30) and front.contains(29.9) and not front.contains(30) and front.contains(330)
    back = Sensor("back", 150, -150, 0)  # wraps through 180
    assert back.span_deg == 60 and back.contains(180) and back.contains(-170) and not back.contains(-150)
    whole = Sensor("all", -180, 180, 0)
    assert whole.span_deg == 360 and all(whole.contains(a) for a in (-180, 0, 179.9, 180, 540))
    assert Sensor("none", 180, -180, 0).span_deg == 0


def test_a_sector_narrower_than_a_beam_is_blocked_not_a_crash(tmp_path: Path) -> None:
    text = _paper_with("{name: front, from_deg: -25, to_deg: 25}", "{name: front, from_deg: 0.2, to_deg: 0.8}")
    (tmp_path / "thin.yaml").write_text(text, encoding="utf-8")
    spec = load(tmp_path / "thin.yaml")
    clear = [5.0] * 360  # one beam per degree: none lies in [0.2, 0.8)
    percept = perceive_scan(spec, clear, 0.0, 2 * math.pi / 360)
    assert percept.flags == (True, False, False)  # no valid beam: blocked, like a blind sector

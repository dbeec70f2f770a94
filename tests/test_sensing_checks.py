"""The sensing checks: declared sectors never share a beam, and a blind sector reads blocked."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from tests.conftest import PAPER
from wallspec.spec import load, semantics
from wallspec.spec.model import Sensor
from wallspec.verify.checks import run_checks
from wallspec.verify.sensing import blind_sector_not_blocked, sectors_gap, sectors_overlap


def _variant(tmp_path: Path, old: str, new: str) -> Path:
    text = PAPER.read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / "variant.yaml"
    path.write_text(text.replace(old, new), encoding="utf-8")
    return path


def test_the_paper_sensing_is_proved() -> None:
    results = {r.name: r.status for r in run_checks(load(PAPER), {"sectors_disjoint", "blind_sector_blocked"})}
    assert results == {"sectors_disjoint": "proved", "blind_sector_blocked": "proved"}


def test_overlapping_sectors_are_found_with_a_shared_angle(tmp_path: Path) -> None:
    spec = load(
        _variant(tmp_path, "{name: left, from_deg: 25, to_deg: 180}", "{name: left, from_deg: 20, to_deg: 180}")
    )
    finding = sectors_overlap(spec)
    assert finding is not None and finding.counterexample["sectors"] == ["front", "left"]
    angle = finding.counterexample["angle_mdeg"]
    assert all(semantics.in_arc(angle, *semantics.sensor_arc(s)) for s in spec.sensors[:2])


def test_sectors_that_only_touch_or_wrap_do_not_overlap() -> None:
    # The paper's left [25, 180) and right [-180, -25) meet straight back, where 180 wraps to -180.
    paper = load(PAPER)
    assert sectors_overlap(paper) is None
    # Sides cut back to 120 deg and a rear sector through 180 deg, touching both at their ends.
    front, left, right = paper.sensors
    sides = (front, replace(left, to_deg=120.0), replace(right, from_deg=-120.0))
    rear = replace(paper, sensors=(*sides, Sensor("rear", 120.0, -120.0, 3)))
    assert sectors_overlap(rear) is None
    wide = replace(paper, sensors=(*sides, Sensor("rear", 119.0, -120.0, 3)))
    finding = sectors_overlap(wide)
    assert finding is not None and finding.counterexample["sectors"] == ["left", "rear"]


def test_a_policy_that_reads_blind_as_clear_fails(tmp_path: Path) -> None:
    spec = load(_variant(tmp_path, "    empty_sector: blocked ", "    empty_sector: clear "))
    finding = blind_sector_not_blocked(spec)
    assert finding is not None
    case = finding.counterexample
    percept = semantics.perceive(spec, case["ranges_mm"], case["angle_min_mdeg"], case["angle_increment_mdeg"])
    assert not percept.flags[[s.name for s in spec.sensors].index(case["sector"])]
    assert blind_sector_not_blocked(load(PAPER)) is None


def test_the_paper_declares_and_proves_that_its_sectors_cover_the_circle() -> None:
    paper = load(PAPER)
    assert paper.sectors_cover_circle is not None
    assert [r.status for r in run_checks(paper, {"sectors_cover_circle"})] == ["proved"]


def test_coverage_is_checked_only_where_declared(tmp_path: Path) -> None:
    declared = "  sectors_cover_circle: true"
    gap = _variant(tmp_path, "{name: left, from_deg: 25, to_deg: 180}", "{name: left, from_deg: 25, to_deg: 170}")
    text = gap.read_text(encoding="utf-8")
    gap.write_text("\n".join(line for line in text.splitlines() if not line.startswith(declared)) + "\n")
    assert run_checks(load(gap), {"sectors_cover_circle"}) == []


ANGLE = st.integers(min_value=-180, max_value=180)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(ANGLE, ANGLE).filter(lambda a: a[0] != a[1] and a != (180, -180)), min_size=1, max_size=4))
def test_a_gap_is_found_exactly_when_some_whole_degree_lies_in_no_sector(arcs: list[tuple[int, int]]) -> None:
    paper = load(PAPER)
    sensors = tuple(Sensor(f"s{i}", float(a), float(b), i) for i, (a, b) in enumerate(arcs))
    spec = replace(paper, sensors=sensors)
    # Integer-degree arcs: a gap, if any, holds a whole degree (each arc ends where a degree begins).
    uncovered = [d for d in range(-180, 180) if not any(s.contains(d) for s in sensors)]
    finding = sectors_gap(spec)
    assert (finding is None) == (not uncovered)
    if finding is not None:
        angle = finding.counterexample["angle_mdeg"]
        assert not any(semantics.in_arc(angle, *semantics.sensor_arc(s)) for s in sensors)

"""Each z3 check proves on the paper spec and fails, with the expected counterexample and
locations, on a fixture broken in exactly the way it guards against."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from tests.conftest import FIXTURES, run_cli
from tests.support.specgen import synthetic, write
from wallspec.spec import Spec, load
from wallspec.verify.checks import CHECKS, run_checks

BROKEN: dict[str, tuple[str, dict[str, Any], list[int]]] = {
    # fixture -> (check that fails, counterexample subset, spec lines it must point at)
    "encoding_gap": ("encoding", {"sensors": {"front": True, "left": True, "right": True}}, [29]),
    "encoding_overlap": (
        "encoding",
        {"sensors": {"front": True, "left": False, "right": False}, "states": [3, 8]},
        [32, 37],
    ),
    "completeness_missing_tiebreak": ("completeness", {"k": 3, "k1": 1, "direction": "cw"}, [55, 69]),
    "disjointness_dead_rule": ("disjointness", {"k": 1, "k1": 1, "direction": "cw"}, [53, 67]),
    "update_order": ("update_order", {"k": 2, "k1": 4, "before": "forward", "after": "right"}, [54, 68, 76]),
    "invariant_forward_into_front": (
        "invariants",
        {"invariant": "no_forward_into_front_obstacle", "k": 3, "k1": 2, "action": "forward"},
        [55],
    ),
    "invariant_turn_into_left": (
        "invariants",
        {"invariant": "no_left_turn_into_left_obstacle", "k": 2, "k1": 1, "action": "left"},
        [54],
    ),
    "mirror_broken": ("mirror", {"k": 1}, [53]),
    "counter_overflow": ("counter_safety", {"width_bits": 16}, [83]),
    "examples_unmarked": ("examples", {"k": 5, "k1": 7, "narrated": "forward", "tables": "right"}, [57, 140]),
    "examples_stale_mark": ("examples", {"k": 2, "k1": 1, "narrated": "forward"}, [54, 125]),
    "sectors_overlap": ("sectors_disjoint", {"sectors": ["front", "left"]}, [21]),
    "blind_sector_clear": ("blind_sector_blocked", {"sector": "front"}, [21]),
    "sectors_gap": ("sectors_cover_circle", {}, [26, 156]),
    "motion_distances": (
        "motion_distances",
        {
            "parameter": "motion.centre_below_m",
            "below": "motion.follow_distance_m",
            "clearance_mm": 230,
            "short_mm": 130,
        },
        [120],
    ),
    "opposite_turn_cycles": (
        "no_opposite_turn_cycles",
        {
            "pairs": [
                {"direction": way, "cells": [{"k": 3, "k1": 5, "action": "left"}, {"k": 5, "k1": 3, "action": "right"}]}
                for way in ("cw", "ccw")
            ]
        },
        [56, 58, 118],
    ),
}


def by_name(spec: Spec) -> dict[str, Any]:
    return {r.name: r for r in run_checks(spec)}


def test_every_check_proves_on_the_paper_spec(paper: Spec) -> None:
    results = by_name(paper)
    assert set(results) == {c.name for c in CHECKS}
    for r in results.values():
        # The dithering pairs are findings (listed, not failed); everything else is proved.
        assert r.status == ("findings" if r.name == "no_opposite_turn_cycles" else "proved"), r.message


def test_paper_contradiction_is_listed(paper: Spec) -> None:
    notes = by_name(paper)["examples"].notes
    assert len(notes) == 1
    assert "Fig. 21 (k=5, k1=7, cw)" in notes[0] and "tables win" in notes[0]


# The guard's property holds for every valid safety block: its width is radius + margin + bend,
# and the bend is never negative, so no spec can break it. tests/test_checks_guard.py breaks the
# guard itself instead (a width short of radius + margin) and the check fails with the return.
UNBREAKABLE_BY_A_SPEC = {"guard_stops_at_contact"}


def test_every_check_has_a_breaking_fixture() -> None:
    assert {check for check, _, _ in BROKEN.values()} == {c.name for c in CHECKS} - UNBREAKABLE_BY_A_SPEC
    assert {p.stem for p in (FIXTURES / "broken").glob("*.yaml")} == set(BROKEN)


@pytest.mark.parametrize("fixture", sorted(BROKEN))
def test_broken_fixture_fails_with_counterexample(fixture: str) -> None:
    check, expected, lines = BROKEN[fixture]
    result = by_name(load(FIXTURES / "broken" / f"{fixture}.yaml"))[check]
    assert result.status == "failed", result.message
    assert result.counterexample is not None
    for key, value in expected.items():
        assert result.counterexample[key] == value, (key, result.counterexample)
    pointed = {int(loc.split(":")[1]) for loc in result.location}
    assert set(lines) <= pointed, result.location


def test_mirror_counterexample_names_the_broken_pair() -> None:
    result = by_name(load(FIXTURES / "broken" / "mirror_broken.yaml"))["mirror"]
    assert result.counterexample is not None
    cx = result.counterexample
    pair = {(cx["k"], cx["k1"], cx["action"]), (cx["mirror"]["k"], cx["mirror"]["k1"], cx["mirror"]["action"])}
    assert pair == {(1, 2, "forward"), (1, 4, "right")}


def test_counter_overflow_counterexample_is_at_a_bound() -> None:
    result = by_name(load(FIXTURES / "broken" / "counter_overflow.yaml"))["counter_safety"]
    assert result.counterexample is not None
    cx = result.counterexample
    assert (cx["fx"], cx["k1"]) in {(32767, 2), (-32768, 4)}  # the fixture keeps the 16-bit counter


@pytest.mark.parametrize(
    ("fixture", "code"),
    [
        ("completeness_missing_tiebreak", 2),
        ("encoding_gap", 2),
        ("disjointness_dead_rule", 2),
        ("mirror_broken", 1),
        ("counter_overflow", 1),
        ("examples_unmarked", 1),
    ],
)
def test_check_exit_codes(fixture: str, code: int) -> None:
    result = run_cli("check", f"tests/fixtures/broken/{fixture}.yaml")
    assert result.returncode == code
    assert "Traceback" not in result.stderr
    assert result.stderr.startswith(f"tests/fixtures/broken/{fixture}.yaml:")


def test_check_json_contract() -> None:
    result = run_cli("check", "--json")
    assert result.returncode == 0
    data = json.loads(result.stdout)
    assert set(data) == {"wallspec", "spec", "spec_sha256", "checks"}
    assert data["spec"] == "spec/wall_following.yaml" and len(data["spec_sha256"]) == 64
    for c in data["checks"]:
        assert {"name", "status", "counterexample", "location", "seconds"} <= set(c)
        assert c["status"] in ("proved", "findings", "failed", "error")


def test_failed_check_json_carries_counterexample() -> None:
    result = run_cli("check", "--json", "tests/fixtures/broken/mirror_broken.yaml")
    assert result.returncode == 1
    mirror = next(c for c in json.loads(result.stdout)["checks"] if c["name"] == "mirror")
    assert mirror["status"] == "failed"
    assert {mirror["counterexample"]["k1"], mirror["counterexample"]["mirror"]["k1"]} == {2, 4}


def test_well_formedness_failure_skips_table_properties() -> None:
    results = by_name(load(FIXTURES / "broken" / "completeness_missing_tiebreak.yaml"))
    assert results["mirror"].skipped and results["mirror"].status == "error"
    assert results["counter_safety"].status == "proved"


def test_four_sensor_spec_loads_and_proves(tmp_path: Path) -> None:
    spec = load(write(synthetic(4), tmp_path / "four.yaml"))
    assert len(spec.sensors) == 4 and len(spec.states) == 16
    for r in run_checks(spec):
        assert r.passed, (r.name, r.message)


def test_four_sensor_spec_with_a_broken_cell_fails(tmp_path: Path) -> None:
    doc = synthetic(4)
    k = next(
        k
        for k, st in doc["states"].items()
        if st["when"] == {"front": True, "left": False, "right": False, "aux0": True}
    )
    doc["table"]["rows"][k][0] = "forward"  # front blocked, yet forward
    doc["tiebreak"]["cw"]["rows"][k][0] = None
    doc["tiebreak"]["ccw"]["rows"][k][0] = None
    result = by_name(load(write(doc, tmp_path / "four.yaml")))["invariants"]
    assert result.status == "failed" and result.counterexample["k"] == k

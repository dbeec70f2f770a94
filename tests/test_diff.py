"""`wallspec diff`: the semantic diff a reviewer reads on a rule change."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

from tests.conftest import run_cli
from tests.test_paper_tables import paper_action

CURRENT_ONLY = {1: "forward", 2: "forward", 3: "right", 4: "forward", 5: "right", 6: "left", 7: "forward", 8: "right"}


def test_diff_against_current_only_lists_exactly_the_changed_cells() -> None:
    result = run_cli("diff", "spec/wall_following.yaml", "spec/current_only.yaml", "--json")
    assert result.returncode == 1
    data = json.loads(result.stdout)
    assert set(data) == {
        "wallspec", "spec", "spec_sha256", "old_spec", "old_spec_sha256", "changes", "properties", "parameters"
    }
    assert (data["old_spec"], data["spec"]) == ("spec/wall_following.yaml", "spec/current_only.yaml")
    expected = {
        (k, k1, w): (paper_action(k, k1, w), CURRENT_ONLY[k])
        for k in range(1, 9)
        for k1 in range(1, 9)
        for w in ("cw", "ccw")
        if paper_action(k, k1, w) != CURRENT_ONLY[k]
    }
    got = {(c["k"], c["k1"], c["direction"]): (c["old"], c["new"]) for c in data["changes"]}
    assert got == expected
    assert {"name": "mirror", "old": "proved", "new": "not declared"} in data["properties"]


def test_identical_specs_have_no_behavioural_change(edited_spec: Callable[..., Path]) -> None:
    recommented = edited_spec(("# Check with `wallspec check`", "# A reworded comment only"))
    result = run_cli("diff", "spec/wall_following.yaml", str(recommented))
    assert result.returncode == 0 and "no behavioural change" in result.stdout


def test_one_cell_edit_is_reported_by_row_with_property_verdicts(edited_spec: Callable[..., Path]) -> None:
    edited = edited_spec(
        (
            "    3: [fx, left, fx, right, left, right, fx, fx]",
            "    3: [fx, forward, fx, right, left, right, fx, fx]",
        )
    )
    result = run_cli("diff", "spec/wall_following.yaml", str(edited))
    assert result.returncode == 1
    assert "  k=3 front_wall: k1=2: left -> forward" in result.stdout.splitlines()
    assert "  invariants: proved -> failed" in result.stdout


def test_parameter_changes_are_listed(edited_spec: Callable[..., Path]) -> None:
    edited = edited_spec(("  threshold_m: 0.7 ", "  threshold_m: 0.5 "), ("  width_bits: 8", "  width_bits: 16"))
    data = json.loads(run_cli("diff", "spec/wall_following.yaml", str(edited), "--json").stdout)
    assert {"name": "sensing.threshold_m", "old": 0.7, "new": 0.5} in data["parameters"]
    assert {"name": "counter.width_bits", "old": 8, "new": 16} in data["parameters"]
    assert data["changes"] == []


def test_invalid_input_exits_2() -> None:
    result = run_cli("diff", "spec/wall_following.yaml", "tests/fixtures/invalid/unknown_action.yaml")
    assert result.returncode == 2 and "unknown action 'forwrd'" in result.stderr


def test_a_spec_with_holes_is_invalid_input() -> None:
    result = run_cli("diff", "spec/wall_following.yaml", "tests/fixtures/broken/completeness_missing_tiebreak.yaml")
    assert result.returncode == 2 and "completeness failed" in result.stderr


def test_table_refuses_a_broken_encoding() -> None:
    result = run_cli("table", "tests/fixtures/broken/encoding_overlap.yaml")
    assert result.returncode == 2 and "encoding failed" in result.stderr

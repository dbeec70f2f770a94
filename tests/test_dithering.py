"""The dithering property: opposite-turn pairs k -> k' -> k, listed or failing when declared."""

from __future__ import annotations

import json
import re
from pathlib import Path

from tests.conftest import PAPER, run_cli
from tests.test_paper_tables import paper_action
from wallspec.spec import Spec, load
from wallspec.verify.checks import CheckResult, run_checks
from wallspec.verify.dithering import opposite_turn_pairs
from wallspec.verify.verdict import exit_code, problem_lines

NAME = "no_opposite_turn_cycles"
TURNS = {"left": 1, "right": -1, "forward": 0}  # the sign of omega in the paper's motion


def paper_pairs() -> set[tuple[str, int, int]]:
    """Counted from the paper's Tables 1-3 as typed in by tests/test_paper_tables.py."""
    return {
        (way, k, k2)
        for way in ("cw", "ccw")
        for k in range(1, 9)
        for k2 in range(k + 1, 9)
        if TURNS[paper_action(k, k2, way)] * TURNS[paper_action(k2, k, way)] < 0
    }


def result(spec: Spec) -> CheckResult:
    return next(r for r in run_checks(spec) if r.name == NAME)


def declared(tmp_path: Path, text: str) -> Spec:
    path = tmp_path / "declared.yaml"
    path.write_text(text.replace("properties:\n", f"properties:\n  {NAME}: true\n", 1), encoding="utf-8")
    return load(path)


def test_the_paper_tables_hold_22_pairs() -> None:
    expected = paper_pairs()
    assert len(expected) == 22
    found = {(p.direction, p.k, p.k_other) for p in opposite_turn_pairs(load(PAPER))}
    assert found == expected
    # The two loops seen in the simulator are among them, in both directions.
    assert {("cw", 3, 5), ("ccw", 3, 5), ("cw", 3, 6), ("ccw", 3, 6)} <= found


def test_undeclared_the_pairs_are_findings_with_positions(paper: Spec) -> None:
    r = result(paper)
    # Findings are not a proof of their absence, nor a failure.
    assert r.status == "findings" and r.passed and r.counterexample is None
    assert len(r.findings) == 22 and r.notes == []
    assert str(len(r.findings)) in r.message
    assert exit_code(run_checks(paper)) == 0
    lines = PAPER.read_text(encoding="utf-8").splitlines()
    row = {k: 1 + next(i for i, line in enumerate(lines) if line.startswith(f"    {k}: [")) for k in range(1, 9)}
    # (k=3, k1=5) is left and (k=5, k1=3) right, in both directions: Table 1 rows 3 and 5.
    finding = next(n for n in r.findings if n.startswith("cw: (k=3, k1=5)"))
    assert "left" in finding and "right" in finding
    assert re.search(rf"wall_following\.yaml:{row[3]}:\d+", finding)
    assert re.search(rf"wall_following\.yaml:{row[5]}:\d+", finding)


def test_check_summarises_findings_in_one_line_and_lists_them_on_request() -> None:
    plain = run_cli("check")
    assert plain.returncode == 0, plain.stderr
    mentions = [line for line in plain.stdout.splitlines() if NAME in line]
    # The table row and one summary line; no line per pair.
    assert len(mentions) == 2, mentions
    summary = next(line for line in mentions if line.startswith(f"findings ({NAME}):"))
    row = next(line for line in mentions if line != summary)
    assert "findings" in row and "proved" not in row
    assert "22" in summary and "--verbose" in summary
    expected = {(way, k, k2) for way, k, k2 in paper_pairs()}
    verbose = run_cli("check", "--verbose")
    assert verbose.returncode == 0, verbose.stderr
    listed = re.findall(rf"^finding \({NAME}\): (cw|ccw): \(k=(\d+), k1=(\d+)\)", verbose.stdout, re.M)
    assert {(way, int(k), int(k2)) for way, k, k2 in listed} == expected and len(listed) == len(expected)
    data = json.loads(run_cli("check", "--json").stdout)
    entry = next(c for c in data["checks"] if c["name"] == NAME)
    assert entry["status"] == "findings" and len(entry["findings"]) == len(expected)


def test_declared_the_pairs_fail_as_the_counterexample(tmp_path: Path) -> None:
    text = PAPER.read_text(encoding="utf-8")
    spec = declared(tmp_path, text)
    r = result(spec)
    assert r.status == "failed"
    assert r.counterexample is not None
    pairs = r.counterexample["pairs"]
    got = {(p["direction"], p["cells"][0]["k"], p["cells"][1]["k"]) for p in pairs}
    assert got == paper_pairs()
    for p in pairs:
        a, b = p["cells"]
        assert (a["k1"], b["k1"]) == (b["k"], a["k"])
        assert {a["action"], b["action"]} == {"left", "right"}
    decl = 1 + text.splitlines().index("properties:") + 1
    assert f"declared.yaml:{decl}:" in r.location[-1]
    assert exit_code(run_checks(spec)) == 1
    assert any(line.split(": ")[1].startswith(f"{NAME} failed") for line in problem_lines(run_checks(spec)))


def test_a_spec_without_pairs_proves_it(tmp_path: Path) -> None:
    # Every turn of Tables 1-3 made a right turn (and the mirror declaration dropped): a rule
    # base that can never undo a turn.
    text = PAPER.read_text(encoding="utf-8")
    head, rest = text.split("\ntable:\n", 1)
    tables, tail = rest.split("\ncounter:\n", 1)
    tail = re.sub(r"  mirror:\n(    .*\n)+", "", tail)
    one_way = head + "\ntable:\n" + tables.replace("left", "right") + "\ncounter:\n" + tail
    spec = declared(tmp_path, one_way)
    assert spec.mirror is None and spec.no_opposite_turn_cycles is not None
    assert opposite_turn_pairs(spec) == []
    r = result(spec)
    assert r.status == "proved" and r.findings == []

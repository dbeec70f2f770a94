"""The check registry (verify/checks.py CHECKS) is the one table of checks: every check has a
spec that fails it, and `check` and `generate` refuse that spec in one positioned line that
carries the registry's fix, never a traceback. A check added without a failing spec here fails
this test."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from tests.conftest import FIXTURES, ROOT
from tests.support.cli_server import CliServer
from wallspec.verify.checks import CHECKS, TUNE_GATE, WELL_FORMEDNESS, fix_of
from wallspec.verify.verdict import exit_code

BROKEN = FIXTURES / "broken"
HOSTILE = FIXTURES / "hostile"
# check -> a spec that fails it (the fixture of tests/test_checks.py that breaks it first)
FAILING: dict[str, Path] = {
    "encoding": BROKEN / "encoding_gap.yaml",
    "completeness": BROKEN / "completeness_missing_tiebreak.yaml",
    "disjointness": BROKEN / "disjointness_dead_rule.yaml",
    "update_order": BROKEN / "update_order.yaml",
    "invariants": BROKEN / "invariant_forward_into_front.yaml",
    "mirror": BROKEN / "mirror_broken.yaml",
    "counter_safety": BROKEN / "counter_overflow.yaml",
    "examples": BROKEN / "examples_unmarked.yaml",
    "sectors_disjoint": BROKEN / "sectors_overlap.yaml",
    "sectors_cover_circle": BROKEN / "sectors_gap.yaml",
    "blind_sector_blocked": BROKEN / "blind_sector_clear.yaml",
    "motion_distances": BROKEN / "motion_distances.yaml",
    "no_opposite_turn_cycles": BROKEN / "opposite_turn_cycles.yaml",
}
# Checks that no valid spec can fail, each with the test that breaks the generated logic itself
# instead: the guard's width is radius + margin + bend, never below radius + margin.
UNBREAKABLE_BY_A_SPEC: dict[str, str] = {
    "guard_stops_at_contact": "tests/test_checks_guard.py (a guard patched narrower than the body fails it)",
}
# The held-out hostile specs that crashed `check` and `generate` with KeyError: 'sectors_disjoint'.
HOSTILE_SPECS = {
    "left_from_15": ("sectors_disjoint", HOSTILE / "left_from_15.yaml"),
    "front_inverted_wrap": ("sectors_disjoint", HOSTILE / "front_inverted_wrap.yaml"),
}
PROBLEM = re.compile(r"^(?P<file>[^\s:]+):(?P<line>\d+):(?P<col>\d+): (?P<check>\w+) failed: .+ — (?P<fix>.+)$")


def _refused_in_one_positioned_line(cli: CliServer, check: str, spec: Path, tmp_path: Path) -> None:
    relative = str(spec.relative_to(ROOT))
    expected = 2 if check in WELL_FORMEDNESS else 1
    out = tmp_path / "out"
    for args in (["check", relative], ["generate", relative, "--out", str(out)]):
        result = cli.run(*args, cwd=ROOT)
        assert "Traceback" not in result.stderr, result.stderr
        assert result.returncode == expected, (args, result.returncode, result.stderr)
        lines = result.stderr.splitlines()
        assert lines and all(PROBLEM.match(line) for line in lines), result.stderr
        mine = [m for m in map(PROBLEM.match, lines) if m and m["check"] == check]
        assert len(mine) == 1, result.stderr
        assert mine[0]["file"] == relative and int(mine[0]["line"]) >= 1
        assert mine[0]["fix"].startswith(fix_of(check))
        assert not out.exists(), "a refused generate wrote its output"


@pytest.mark.parametrize("check", [c.name for c in CHECKS])
def test_every_registered_check_has_a_failing_spec_refused_in_one_line(
    check: str, cli: CliServer, tmp_path: Path
) -> None:
    if check in UNBREAKABLE_BY_A_SPEC:
        assert (ROOT / UNBREAKABLE_BY_A_SPEC[check].split()[0]).is_file()
        return
    assert check in FAILING, f"check '{check}' is registered without a failing spec in FAILING"
    _refused_in_one_positioned_line(cli, check, FAILING[check], tmp_path)


@pytest.mark.parametrize("name", sorted(HOSTILE_SPECS))
def test_hostile_overlapping_sectors_are_refused_in_one_line(name: str, cli: CliServer, tmp_path: Path) -> None:
    check, spec = HOSTILE_SPECS[name]
    _refused_in_one_positioned_line(cli, check, spec, tmp_path)


def test_the_failing_specs_name_only_registered_checks() -> None:
    assert set(FAILING) | set(UNBREAKABLE_BY_A_SPEC) == {c.name for c in CHECKS}
    assert not set(FAILING) & set(UNBREAKABLE_BY_A_SPEC)


def test_the_gates_are_drawn_from_the_registry() -> None:
    # The sensing checks gate a tune candidate; the narrated examples do not (best.yaml marks them).
    assert {"sectors_disjoint", "blind_sector_blocked"} <= TUNE_GATE
    assert "examples" not in TUNE_GATE
    assert {c.name for c in CHECKS if c.wellformedness} == WELL_FORMEDNESS
    assert WELL_FORMEDNESS <= TUNE_GATE
    assert all(c.fix and c.title for c in CHECKS)


def test_a_registered_failure_sets_the_exit_code_its_gate_implies() -> None:
    from wallspec.spec import load
    from wallspec.verify.checks import run_checks

    for check, spec in FAILING.items():
        results = run_checks(load(spec), {check})
        assert [r.status for r in results] == ["failed"], (check, [r.message for r in results])
        assert exit_code(results) == (2 if check in WELL_FORMEDNESS else 1)


DOCS = (ROOT / "docs" / "checks.md").read_text(encoding="utf-8")
DOC_BLOCKS = [m.group(1) for m in re.finditer(r"(?m)^```\n(\$ wallspec .*?\n)```", DOCS, re.S)]


def test_the_docs_table_lists_every_registered_check_with_its_gates() -> None:
    table = DOCS[DOCS.index("## The checks") : DOCS.index("The gates:")]
    rows = dict(re.findall(r"(?m)^\| `(\w+)` \| [^|]+ \| ([^|]+) \|", table))
    assert set(rows) == {c.name for c in CHECKS}
    for c in CHECKS:
        gates = set() if rows[c.name].strip() == "—" else {g.strip() for g in rows[c.name].split(",")}
        assert gates == {g.replace("wellformedness", "well-formedness") for g in c.gates}, c.name


@pytest.mark.parametrize("block", DOC_BLOCKS, ids=[b.splitlines()[0] for b in DOC_BLOCKS])
def test_a_docs_example_prints_what_it_shows(block: str, cli: CliServer) -> None:
    from tests.test_readme import pattern

    command, *expected = block.splitlines()
    result = cli.run(*shlex.split(command.removeprefix("$ "))[1:], cwd=ROOT)
    assert "Traceback" not in result.stderr
    wanted = pattern(expected)
    assert any(wanted.fullmatch(text) for text in (result.stdout, result.stderr, result.stdout + result.stderr)), (
        f"{command}\n{result.stdout}{result.stderr}"
    )


def test_the_tune_gate_rejects_a_candidate_whose_sectors_overlap_or_leave_a_gap() -> None:
    from tests.conftest import PAPER
    from wallspec.spec import load
    from wallspec.tune.search import prove

    assert prove(load(PAPER)) == []  # the dithering findings are no failure
    for name in sorted(HOSTILE_SPECS):
        assert prove(load(HOSTILE_SPECS[name][1])) == ["sectors_disjoint"]
    assert prove(load(FAILING["sectors_cover_circle"])) == ["sectors_cover_circle"]

"""`wallspec report`: four files that agree with each other, and failures that show in all four."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from junitparser import JUnitXml

from tests.conftest import FIXTURES, PAPER, ROOT, run_cli
from wallspec.spec import load
from wallspec.verify.checks import CHECKS

FAST = ("--worlds", "simple_room", "--max-time", "60")


def junit_cases(path: Path) -> list[Any]:
    return [case for suite in JUnitXml.fromfile(str(path)) for case in suite]


def test_a_passing_report_writes_four_consistent_files(tmp_path: Path) -> None:
    result = run_cli("report", "--out", str(tmp_path), "--worlds", "simple_room")
    assert result.returncode == 0, result.stdout + result.stderr
    assert "report PASS: wrote" in result.stdout and str(tmp_path / "report.md") in result.stdout
    data = json.loads((tmp_path / "report.json").read_text())
    assert data["verdict"] == "pass"
    assert set(data["sections"]) == {"checks", "drift", "conformance", "laps", "baseline"}
    cases = junit_cases(tmp_path / "junit.xml")
    checks = sum(c.applies(load(PAPER)) for c in CHECKS)  # those the paper spec declares
    assert len(cases) == data["junit"]["tests"] == checks + 5 + 3  # checks, conformance targets, 1 world x 3 targets
    assert sum(1 for c in cases if not c.is_passed) == data["junit"]["failures"] == 0
    md = (tmp_path / "report.md").read_text()
    assert md.splitlines()[0] == "# wallspec report: PASS"
    assert "Fig. 21 (k=5, k1=7, cw)" in md  # the paper's contradiction is listed
    assert all(lap["guard_scans"] == 0 for lap in data["sections"]["laps"]["items"])
    assert "Collision guard (scans where it lowered the forward speed): it never fired." in md
    html = (tmp_path / "report.html").read_text()
    assert "data:image/png;base64," in html and "<script" not in html and "http" not in html.split("<body>")[1]


@pytest.mark.slow
def test_a_failing_proof_shows_in_all_four_files(tmp_path: Path) -> None:
    result = run_cli("report", str(FIXTURES / "broken" / "mirror_broken.yaml"), "--out", str(tmp_path), *FAST)
    assert result.returncode == 1
    data = json.loads((tmp_path / "report.json").read_text())
    mirror = next(c for c in data["sections"]["checks"]["items"] if c["name"] == "mirror")
    assert data["verdict"] == "fail" and mirror["status"] == "failed"
    md = (tmp_path / "report.md").read_text()
    assert md.startswith("# wallspec report: FAIL") and "| mirror | **failed** |" in md
    assert "counterexample: `{" in md
    assert (
        "mirror" in (tmp_path / "report.html").read_text()
        and "counterexample" in (tmp_path / "report.html").read_text()
    )
    failed = {c.name: c for c in junit_cases(tmp_path / "junit.xml") if not c.is_passed}
    assert "mirror" in failed and "counterexample" in failed["mirror"].result[0].text
    assert len(failed) == data["junit"]["failures"]


def test_a_failing_lap_shows_in_all_four_files(tmp_path: Path, edited_spec: Callable[..., Path]) -> None:
    frozen = edited_spec(
        ("  forward: {code: 0, v_mps: 0.2, omega_radps: 0.0}", "  forward: {code: 0, v_mps: 0.0, omega_radps: 0.0}")
    )
    result = run_cli("report", str(frozen), "--out", str(tmp_path), *FAST)
    assert result.returncode == 1
    data = json.loads((tmp_path / "report.json").read_text())
    laps = data["sections"]["laps"]["items"]
    assert all(not lap["lap_completed"] for lap in laps) and data["sections"]["laps"]["verdict"] == "fail"
    assert "| simple_room | c | **no** |" in (tmp_path / "report.md").read_text()
    assert 'class="fail">no<' in (tmp_path / "report.html").read_text()
    failed = [c for c in junit_cases(tmp_path / "junit.xml") if not c.is_passed]
    lap_failures = [c for c in failed if c.classname == "wallspec.laps"]
    assert len(lap_failures) == 3 and "lap_completed=False" in lap_failures[0].result[0].text
    assert len(failed) == data["junit"]["failures"]


def test_a_rule_base_that_leans_on_the_guard_shows_it(tmp_path: Path, edited_spec: Callable[..., Path]) -> None:
    # at a 0.3 m threshold the rules turn only inside the guard's swept area, so the guard slows forward
    near = edited_spec(("  threshold_m: 0.7 ", "  threshold_m: 0.3 "))
    run_cli("report", str(near), "--out", str(tmp_path), *FAST)
    data = json.loads((tmp_path / "report.json").read_text())
    laps = data["sections"]["laps"]["items"]
    assert laps and all(lap["guard_scans"] > 0 for lap in laps)
    shown = ", ".join(f"simple_room x {lap['impl']} {lap['guard_scans']}" for lap in laps)
    md = (tmp_path / "report.md").read_text()
    assert f"Collision guard (scans where it lowered the forward speed): {shown}." in md
    assert shown in (tmp_path / "report.html").read_text()


def test_an_invalid_spec_exits_2_without_writing(tmp_path: Path) -> None:
    result = run_cli("report", str(FIXTURES / "invalid" / "unknown_action.yaml"), "--out", str(tmp_path / "r"))
    assert result.returncode == 2 and not (tmp_path / "r").exists()


@pytest.mark.parametrize("bad", [("--worlds", "atlantis"), ("--max-time", "-1")])
def test_bad_options_exit_2(tmp_path: Path, bad: tuple[str, str]) -> None:
    result = run_cli("report", "--out", str(tmp_path / "r"), *bad)
    assert result.returncode == 2 and "Traceback" not in result.stderr


def test_report_never_overwrites_a_generated_tree(tmp_path: Path) -> None:
    import shutil

    target = shutil.copytree(ROOT / "generated", tmp_path / "gen")
    before = sorted(p.relative_to(target).as_posix() for p in target.rglob("*"))
    result = run_cli("report", "--out", str(target), *FAST)
    assert result.returncode == 2 and "is a generated tree" in result.stderr
    assert sorted(p.relative_to(target).as_posix() for p in target.rglob("*")) == before

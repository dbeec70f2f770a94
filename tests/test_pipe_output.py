"""Output to a pipe (a CI log, 80 columns as CI sets COLUMNS) is never cut or wrapped: every
table row is one line, hashes are printed in full, and JSON keeps its characters (§, not
\\u00a7)."""

from __future__ import annotations

import json
import os
import re
import subprocess

from tests.conftest import ROOT, WALLSPEC

CI = {**os.environ, "COLUMNS": "80", "TERM": "dumb"}


def _piped(*args: str) -> subprocess.CompletedProcess[str]:
    result = subprocess.run(
        [*WALLSPEC, *args], cwd=ROOT, env=CI, capture_output=True, text=True, timeout=300, check=False
    )
    assert "Traceback" not in result.stderr, result.stderr
    return result


def _cells(stdout: str, first: str) -> list[str]:
    """The cells of the table row whose first cell is ``first``."""
    row = next(line for line in stdout.splitlines() if re.match(rf"^│ {re.escape(first)}\s+│", line))
    return [cell.strip() for cell in row.strip("│").split("│")]


def test_check_counterexamples_are_one_line_of_json_with_their_characters() -> None:
    spec = "tests/fixtures/broken/mirror_broken.yaml"
    table = _piped("check", spec)
    expected = {c["name"]: c["counterexample"] for c in json.loads(_piped("check", "--json", spec).stdout)["checks"]}
    for name in ("mirror", "examples"):
        assert json.loads(_cells(table.stdout, name)[3]) == expected[name]
    assert "§" in table.stdout and "\\u00a7" not in table.stdout
    assert "…" not in table.stdout


def test_sim_table_prints_the_full_actions_hash_and_uncut_cells() -> None:
    args = ("sim", "--world", "corners", "--impl", "python", "--max-time", "20")
    table = _piped(*args)
    summary = json.loads(_piped(*args, "--json").stdout)["runs"][0]
    cells = _cells(table.stdout, "corners")
    assert cells[:2] == ["corners", "python"]
    assert cells[-1] == summary["actions_sha256"] and len(cells[-1]) == 64
    header = next(line for line in table.stdout.splitlines() if "world" in line and "impl" in line)
    assert "collisions" in header and "actions sha256" in header
    assert "…" not in table.stdout

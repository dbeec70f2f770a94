"""Every command the README shows with its output (a fenced block starting `$ wallspec`)
prints exactly that today. `...` in a block stands for any number of lines."""

from __future__ import annotations

import re
import shlex
import shutil
import textwrap
from pathlib import Path

import pytest

from tests.conftest import ROOT
from tests.support.cli_server import CliServer

README = (ROOT / "README.md").read_text(encoding="utf-8")
BLOCKS = [
    textwrap.dedent(m.group(2))
    for m in re.finditer(r"(?m)^( *)```\n(\1\$ wallspec .*?\n)\1```", README, re.S)
]
PAPER_ROW_3 = "    3: [fx, left, fx, right, left, right, fx, fx]\n"


def my_rules(edit_row_3: bool) -> str:
    """``my_rules.yaml`` as "Editing a rule" makes it: row 1 as its step 1 shows it, and for
    the failing check, row 3 with forward into the wall ahead (`3: [fx, forward, fx, ...]`)."""
    row_1 = re.search(r"# row 1 of `table`(?::| becomes) +(1: \[.*\])", README)
    assert row_1 is not None
    text = (ROOT / "spec" / "wall_following.yaml").read_text(encoding="utf-8")
    text = re.sub(r"(?m)^    1: \[.*\]$", "    " + row_1.group(1), text, count=1)
    return text.replace(PAPER_ROW_3, PAPER_ROW_3.replace("[fx, left,", "[fx, forward,")) if edit_row_3 else text


def pattern(expected: list[str]) -> re.Pattern[str]:
    parts = ["(?:.*\n)*?" if line == "..." else re.escape(line) + "\n" for line in expected]
    return re.compile("".join(parts))


def test_the_readme_shows_commands_with_output() -> None:
    assert len(BLOCKS) >= 5


@pytest.mark.parametrize("block", BLOCKS, ids=[b.splitlines()[0] for b in BLOCKS])
def test_a_readme_example_prints_what_it_shows(block: str, tmp_path: Path, cli: CliServer) -> None:
    command, *expected = block.splitlines()
    args = shlex.split(command.removeprefix("$ "))[1:]
    for folder in ("spec", "tests/fixtures"):
        shutil.copytree(ROOT / folder, tmp_path / folder, ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    if "my_rules.yaml" in args:
        failing = "my_rules.yaml:61:13" in block
        (tmp_path / "my_rules.yaml").write_text(my_rules(edit_row_3=failing), encoding="utf-8")
    if args[0] == "replay":  # replays the recording the README makes just before
        record = re.search(r"(?m)^\$ (wallspec sim .*--record run\.mcap)$", README)
        assert record is not None
        assert cli.run(*shlex.split(record.group(1))[1:], cwd=tmp_path).returncode == 0
    result = cli.run(*args, cwd=tmp_path)
    assert "Traceback" not in result.stderr
    wanted = pattern(expected)
    outputs = (result.stdout, result.stderr, result.stdout + result.stderr)
    assert any(wanted.fullmatch(text) for text in outputs), f"{command}\n{result.stdout}{result.stderr}"

"""A mirror failure names the edited cell first, not its unedited partner."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from tests.conftest import run_cli

ROW_1 = "    1: [forward, left, fx, right, left, right, fx, fx]"
ROW_4 = "    4: [forward, left, forward, forward, left, forward, fx, fx]"


@pytest.mark.parametrize(
    ("row", "edited", "first"),
    [
        (ROW_1, "    1: [forward, left, fx, right, forward, right, fx, fx]", "(k=1, k1=5,"),
        (ROW_1, "    1: [forward, left, fx, right, left, forward, fx, fx]", "(k=1, k1=6,"),
        (ROW_4, "    4: [forward, left, forward, forward, left, right, fx, fx]", "(k=4, k1=6,"),
    ],
)
def test_the_edited_cell_comes_first(edited_spec: Callable[..., Path], row: str, edited: str, first: str) -> None:
    proc = run_cli("check", str(edited_spec((row, edited))))
    assert proc.returncode == 1
    line = next(line for line in proc.stderr.splitlines() if "mirror failed:" in line)
    assert line.split("mirror failed: ", 1)[1].startswith(first), line

"""Shared fixtures: the project root, the paper spec, and a CLI runner."""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

from tests.support.cli_server import CliServer
from wallspec.spec import Spec, load

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "spec" / "wall_following.yaml"
FIXTURES = ROOT / "tests" / "fixtures"
# The installed console script, as a user runs it (``python -m`` would put the cwd on sys.path).
WALLSPEC = [str(Path(sys.executable).with_name("wallspec"))]


@pytest.fixture(scope="session")
def paper() -> Spec:
    return load(PAPER)


def run_cli(*args: str, cwd: Path = ROOT, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    """Run ``wallspec`` as a user would, in a subprocess."""
    return subprocess.run([*WALLSPEC, *args], cwd=cwd, capture_output=True, text=True, timeout=timeout, check=False)


@pytest.fixture(scope="module")
def cli() -> Iterator[CliServer]:
    """A fork server that runs CLI commands without paying the start-up each time."""
    server = CliServer()
    yield server
    server.close()


@pytest.fixture
def edited_spec(tmp_path: Path) -> Callable[..., Path]:
    """A copy of the paper spec with text replacements applied (each must match once)."""

    def make(*edits: tuple[str, str], name: str = "edited.yaml") -> Path:
        text = PAPER.read_text(encoding="utf-8")
        for old, new in edits:
            assert text.count(old) == 1, f"edit target not unique: {old!r}"
            text = text.replace(old, new)
        path = tmp_path / name
        path.write_text(text, encoding="utf-8")
        return path

    return make

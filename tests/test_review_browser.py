"""review.html and report.html in a real headless Chromium: the page renders with the verdict,
the rule grids and the plots (elements, not pixels)."""

from __future__ import annotations

import re
import shutil
import subprocess
from collections.abc import Callable
from pathlib import Path

import pytest

from tests.conftest import PAPER, run_cli

CHROMIUM = shutil.which("chromium")
pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed (.ci/run installs it)")


def _dom(page: Path) -> str:
    assert CHROMIUM is not None
    proc = subprocess.run(
        [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--dump-dom", page.as_uri()],
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    return proc.stdout


def test_review_html_renders_verdict_grid_and_plots(tmp_path: Path, edited_spec: Callable[..., Path]) -> None:
    edit = edited_spec(
        (
            "    2: [forward, forward, forward, right, forward, right, fx, fx]",
            "    2: [right, right, right, right, right, right, fx, fx]",
        )
    )
    out = tmp_path / "r"
    proc = run_cli("review", str(PAPER), str(edit), "--rooms", "1", "--max-time", "200", "--out", str(out))
    assert proc.returncode == 1, proc.stderr
    dom = _dom(out / "review.html")
    assert re.search(r'<div id="verdict" class="v-worse">worse:', dom)
    for way in ("cw", "ccw"):
        grid = re.search(rf'<table class="rule-grid" id="grid-{way}">(.*?)</table>', dom, re.S)
        assert grid is not None
        assert len(re.findall(r'<td class="cell', grid.group(1))) == 64
        assert len(re.findall(r"<td class=\"cell changed\"", grid.group(1))) == 4  # k=2 after k1 = 1, 2, 3, 5
    assert len(re.findall(r'<img class="plot"[^>]*src="data:image/png;base64,', dom)) >= 2


def test_report_html_renders_grid_plots_and_fig26(tmp_path: Path) -> None:
    out = tmp_path / "rep"
    proc = run_cli("report", str(PAPER), "--worlds", "corners", "--max-time", "300", "--out", str(out))
    assert proc.returncode in (0, 1), proc.stderr
    dom = _dom(out / "report.html")
    assert len(re.findall(r'<table class="rule-grid" id="grid-c?cw">', dom)) == 2
    alts = re.findall(r'<img class="plot" alt="([^"]+)" src="data:image/png;base64,', dom)
    assert {"trajectory corners", "k(t) corners", "decisions corners", "f_x(t) corners"} <= set(alts)
    assert re.search(r'<p id="fig26">History (beat|did not beat) current-only', dom)
    assert '<p id="made-from">generated/ was made from this spec.</p>' in dom
    assert (out / "report.lcov").read_text(encoding="utf-8").startswith("TN:report\n")

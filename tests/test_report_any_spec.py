"""`wallspec report SPEC` for a candidate spec: built outside generated/, the drift section says
so, a failed lap carries its reason, and the Fig. 26 section states its test plainly."""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from pathlib import Path

from tests.conftest import ROOT, run_cli
from wallspec.report.collect import history_statement


def _tree_digest(root: Path) -> str:
    h = hashlib.sha256()
    for p in sorted(root.rglob("*")):
        if p.is_file() and "target" not in p.relative_to(root).parts:
            h.update(str(p.relative_to(root)).encode() + p.read_bytes())
    return h.hexdigest()


def test_report_of_a_candidate_spec(tmp_path: Path, edited_spec: Callable[..., Path]) -> None:
    edit = edited_spec(
        (
            "    2: [forward, forward, forward, right, forward, right, fx, fx]",
            "    2: [right, right, right, right, right, right, fx, fx]",
        )
    )
    before = _tree_digest(ROOT / "generated")
    out = tmp_path / "rep"
    proc = run_cli("report", str(edit), "--worlds", "corners", "--max-time", "120", "--out", str(out))
    assert proc.returncode == 1, proc.stderr  # its proofs and laps fail, the input is fine
    assert _tree_digest(ROOT / "generated") == before
    data = json.loads((out / "report.json").read_text(encoding="utf-8"))
    drift = data["sections"]["drift"]
    assert drift["verdict"] == "pass" and drift["made_from_this_spec"] is False
    assert drift["generated_from"].startswith("spec/wall_following.yaml (sha256 ")
    md = (out / "report.md").read_text(encoding="utf-8")
    assert "generated/ was not made from this spec" in md
    failed = [lap for lap in data["sections"]["laps"]["items"] if not lap["lap_completed"]]
    assert failed and all(lap["failure"]["reason"] for lap in failed)
    assert f"{failed[0]['failure']['reason']} at {failed[0]['failure']['at_s']} s" in md


def _pair(world: str, history: float | None, current: float | None) -> list[dict[str, object]]:
    return [
        {
            "world": world,
            "rule_base": "history (this spec)",
            "lap_completed": history is not None,
            "lap_time_s": history,
        },
        {"world": world, "rule_base": "current only", "lap_completed": current is not None, "lap_time_s": current},
    ]


def test_fig26_statement_by_hand() -> None:
    items = _pair("a", 100.0, 110.0) + _pair("b", 50.0, None) + _pair("c", 70.0, None) + _pair("d", None, None)
    text = history_statement(items)
    # 3/4 against 1/4; 2 discordant, both for history: p = 2 * (1/2)^2 = 0.5; world a: 10 s shorter
    assert text == (
        "History beat current-only in these 4 worlds: strict laps 3/4 against 1/4 (2 lapped only with "
        "history, 0 only without); McNemar's exact test p = 0.5, not significant at 5 % over this few "
        "worlds; where both lapped, history's lap was 10.0 s shorter on average."
    )
    assert history_statement(_pair("a", None, 90.0)).startswith("History did not beat current-only in this world:")

"""The review of SPEC against best.yaml on the held-out rooms, written into DIR.

This is the one place that calls the review: when ``wallspec review`` exists, its
report replaces the body below (same arguments, same output path).
"""

from __future__ import annotations

from pathlib import Path

from wallspec.spec import load
from wallspec.verify.diff import diff, render

from .evaluate import Evaluation


def review(spec_path: Path, best_path: Path, paper: Evaluation, best: Evaluation, out: Path) -> Path:
    """DIR/review.md: the rule changes, and every held-out room whose lap the change decided."""
    old, new = load(spec_path), load(best_path)
    lines = [f"# review: {spec_path} -> {best_path}", "", "```", *render(diff(old, new), old, new), "```", ""]
    rooms = len(paper.outcomes)
    lines += [
        f"held-out rooms: {rooms}; laps {sum(o.lap for o in paper.outcomes)} -> {sum(o.lap for o in best.outcomes)}",
        "",
        "| room seed | spec | best |",
        "| --- | --- | --- |",
    ]
    for a, b in zip(paper.outcomes, best.outcomes, strict=True):
        if a.lap != b.lap:
            lines.append(f"| {a.seed} | {'lap' if a.lap else 'no lap'} | {'lap' if b.lap else 'no lap'} |")
    path = out / "review.md"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path

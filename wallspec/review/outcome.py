"""The paired outcome of a review and its verdict.

Over the same worlds: OLD's and NEW's strict lap rate, each with a 95 % Wilson interval;
McNemar's exact test on the paired pass/fail; the worlds NEW fixed and broke. The verdict is
``worse`` on a significant regression at 5 %, any new collision, or a proof that held before and
fails now; ``better`` on a significant improvement with none of those; else
``no significant change``.
"""

from __future__ import annotations

from collections import Counter, defaultdict
from typing import Any

from wallspec.verify.diff import SpecDiff

from .cells import Cell, from_rows
from .stats import mcnemar_exact, wilson

ALPHA = 0.05
VERDICTS = ("better", "worse", "no significant change")


def paired(records: list[dict[str, Any]]) -> dict[str, Any]:
    n = len(records)
    out: dict[str, Any] = {"worlds": n}
    for side in ("old", "new"):
        laps = sum(r[side]["lap_completed"] for r in records)
        lo, hi = wilson(laps, n)
        guarded = [r for r in records if r[side]["guard_scans"]]
        out[side] = {
            "laps": laps,
            "rate": laps / n if n else None,
            "wilson95": [lo, hi],
            # how much the rule base leans on the collision guard: where and how often it slowed forward
            "guard_worlds": [r["world"] for r in guarded],
            "guard_scans": sum(r[side]["guard_scans"] for r in guarded),
        }
    out["fixed"] = [r["world"] for r in records if r["new"]["lap_completed"] and not r["old"]["lap_completed"]]
    out["broken"] = [r["world"] for r in records if r["old"]["lap_completed"] and not r["new"]["lap_completed"]]
    out["mcnemar_p"] = mcnemar_exact(len(out["fixed"]), len(out["broken"]))
    out["new_collisions"] = [r["world"] for r in records if r["new"]["collisions"] and not r["old"]["collisions"]]
    return out


def verdict(outcome: dict[str, Any], diff: SpecDiff) -> tuple[str, list[str]]:
    """The verdict and the reasons for it, each one line."""
    fixed, broken, p = len(outcome["fixed"]), len(outcome["broken"]), outcome["mcnemar_p"]
    proofs = [c.name for c in diff.properties if c.old == "proved" and c.new != "proved"]
    why = []
    if p < ALPHA and broken > fixed:
        why.append(f"significant regression: NEW breaks {broken} and fixes {fixed} worlds (McNemar exact p = {p:.3g})")
    if outcome["new_collisions"]:
        why.append(f"new collisions in {', '.join(outcome['new_collisions'])}")
    if proofs:
        why.append(f"proofs that held and now fail: {', '.join(proofs)}")
    if why:
        return "worse", why
    if p < ALPHA and fixed > broken:
        return "better", [f"significant improvement: NEW fixes {fixed} and breaks {broken} (McNemar exact p = {p:.3g})"]
    return "no significant change", [f"NEW fixes {fixed} and breaks {broken} worlds (McNemar exact p = {p:.3g})"]


def not_exercised(records: list[dict[str, Any]], changed: set[Cell]) -> list[dict[str, Any]]:
    """Changed cells that fired in no run; each with the worlds that reach its (k, k1) in the
    other direction, where it would fire if the counter pointed the other way."""
    total: Counter[Cell] = Counter()
    pairs: dict[tuple[int, int], set[str]] = defaultdict(set)
    for r in records:
        for side in ("old", "new"):
            counts = from_rows(r[side]["cells"])
            total.update(counts)
            for k, k1, _ in counts:
                pairs[(k, k1)].add(r["world"])
    return [
        {"k": k, "k1": k1, "direction": way, "would_fire_in": sorted(pairs.get((k, k1), set()))}
        for (k, k1, way) in sorted(changed)
        if total[(k, k1, way)] == 0
    ]

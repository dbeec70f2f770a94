"""The paired outcome of a review and its verdict.

Over the same worlds: OLD's and NEW's strict lap rate, each with a 95 % Wilson interval, of all
worlds and of the lappable ones (the oracle's ceiling, :mod:`sim.oracle`: a failure there is the
rule base's own), and the built-in follower's when it ran;
McNemar's exact test on the paired pass/fail; the worlds NEW fixed and broke. The verdict is
``worse`` on a significant regression at 5 %, any new collision, or a proof that held before and
fails now; else ``not exercised`` when some changed entry never took effect in any run (the
review cannot judge it); else ``better`` on a significant improvement, or
``no significant change``.
"""

from __future__ import annotations

from collections import Counter, defaultdict
from typing import Any

from wallspec.spec import Spec
from wallspec.spec.semantics import resolve
from wallspec.verify.checks import PASSING
from wallspec.verify.diff import SpecDiff

from .cells import Cell, from_rows
from .stats import mcnemar_exact, wilson

ALPHA = 0.05
NOT_EXERCISED = "not exercised"
VERDICTS = ("better", "worse", "no significant change", NOT_EXERCISED)
NEVER_SIMULATED = "the simulator feeds only valid states, so no run reaches it"


def paired(records: list[dict[str, Any]]) -> dict[str, Any]:
    n = len(records)
    lappable = [r for r in records if r["lappable"]]
    out: dict[str, Any] = {"worlds": n, "lappable": len(lappable)}
    for side in ("old", "new"):
        laps = sum(r[side]["lap_completed"] for r in records)
        lo, hi = wilson(laps, n)
        guarded = [r for r in records if r[side]["guard_scans"]]
        out[side] = {
            "laps": laps,
            "rate": laps / n if n else None,
            "wilson95": [lo, hi],
            "laps_lappable": sum(r[side]["lap_completed"] for r in lappable),
            "rate_lappable": sum(r[side]["lap_completed"] for r in lappable) / len(lappable) if lappable else None,
            # how much the rule base leans on the collision guard: where and how often it slowed forward
            "guard_worlds": [r["world"] for r in guarded],
            "guard_scans": sum(r[side]["guard_scans"] for r in guarded),
        }
    if records and all("follower" in r for r in records):
        laps = sum(r["follower"]["lap_completed"] for r in records)
        in_lappable = sum(r["follower"]["lap_completed"] for r in lappable)
        out["follower"] = {
            "laps": laps,
            "rate": laps / n,
            "laps_lappable": in_lappable,
            "rate_lappable": in_lappable / len(lappable) if lappable else None,
        }
    out["fixed"] = [r["world"] for r in records if r["new"]["lap_completed"] and not r["old"]["lap_completed"]]
    out["broken"] = [r["world"] for r in records if r["old"]["lap_completed"] and not r["new"]["lap_completed"]]
    out["mcnemar_p"] = mcnemar_exact(len(out["fixed"]), len(out["broken"]))
    out["new_collisions"] = [r["world"] for r in records if r["new"]["collisions"] and not r["old"]["collisions"]]
    return out


def verdict(outcome: dict[str, Any], diff: SpecDiff) -> tuple[str, list[str]]:
    """The verdict and the reasons for it, each one line."""
    fixed, broken, p = len(outcome["fixed"]), len(outcome["broken"]), outcome["mcnemar_p"]
    proofs = [c.name for c in diff.properties if c.old in PASSING and c.new not in PASSING]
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


def _decided(records: list[dict[str, Any]], specs: tuple[Spec, Spec]) -> set[str]:
    """The actions that decided some scan, in OLD's or NEW's runs."""
    names: set[str] = set()
    for r in records:
        for side, spec in zip(("old", "new"), specs, strict=True):
            names |= {resolve(spec, k, k1, way) for k, k1, way in from_rows(r[side]["cells"])}
    return names


def _follow_actions(specs: tuple[Spec, Spec]) -> set[str]:
    return {s.motion.follow_action for s in specs if s.motion is not None}


def parameters_not_exercised(
    records: list[dict[str, Any]], specs: tuple[Spec, Spec], diff: SpecDiff
) -> list[dict[str, str]]:
    """Changed parameters that took effect in no run, each with why: an action's values take
    effect when that action decides a scan, the motion and safety blocks' when the follow action does,
    invalid_input's never in simulation; the rest (sensing, states, counter, initial) at
    every scan, so any run exercises them."""
    decided = _decided(records, specs)
    follow = _follow_actions(specs)
    silent = []
    for change in diff.parameters:
        block, _, rest = change.name.partition(".")
        if block == "invalid_input":
            silent.append({"name": change.name, "reason": NEVER_SIMULATED})
        elif block == "actions" and (action := rest.partition(".")[0]) not in decided:
            silent.append({"name": change.name, "reason": f"no run decided '{action}'"})
        elif block in ("motion", "safety") and not follow & decided:  # the guard acts on the forward command
            why = f"no run decided the follow action {', '.join(sorted(follow))}"
            silent.append({"name": change.name, "reason": why})
    return silent


def judged(
    word: str, reasons: list[str], diff: SpecDiff, silent_cells: list[dict[str, Any]], silent: list[dict[str, str]]
) -> tuple[str, list[str]]:
    """The verdict once it is known what the runs exercised: a regression stays ``worse``; any
    other verdict on an edit with a changed entry that fired in no run becomes ``not exercised``."""
    missing = len(silent_cells) + len(silent)
    if word == "worse" or not missing:
        return word, reasons
    total = len(diff.changes) + len(diff.parameters)
    return NOT_EXERCISED, [
        f"cannot judge: {missing} of {total} changed entries took effect in no run", *reasons
    ]

"""From check results to an exit code and one-line problems."""

from __future__ import annotations

from collections.abc import Sequence

from .checks import CheckResult

FIXES = {
    "encoding": "make the state predicates cover every sensor combination exactly once",
    "completeness": "add the missing tie-break entry",
    "disjointness": "blank (~) the tie-break entry, or make the Table 1 cell fx",
    "update_order": "make every fx cell independent of the counter step that k1 triggers",
    "invariants": "change the cell, or the invariant if the rule is intended",
    "mirror": "make the mirrored cells agree, or drop the mirror declaration",
    "counter_safety": "set counter.saturate: true or widen counter.width_bits",
    "examples": "fix the cell, or mark the example `contradicts:` with the reason",
    "no_opposite_turn_cycles": "make one cell of each pair go forward or turn the same way, or drop the declaration",
}


def exit_code(results: Sequence[CheckResult]) -> int:
    """2 when a well-formedness check fails (the spec is invalid), 1 for a property, else 0."""
    if any(r.wellformedness and r.status != "proved" for r in results):
        return 2
    return 1 if any(r.status != "proved" for r in results) else 0


def problem_lines(results: Sequence[CheckResult]) -> list[str]:
    """``file:line:col: what — fix`` for every failed or errored check."""
    lines = []
    for r in results:
        if r.status == "proved" or r.skipped:
            continue
        where = r.location[0] if r.location else "?"
        lines.append(f"{where}: {r.name} {r.status}: {r.message} — {FIXES[r.name]}")
    return lines

"""From check results to an exit code and one-line problems."""

from __future__ import annotations

from collections.abc import Sequence

from .checks import CheckResult, fix_of


def exit_code(results: Sequence[CheckResult]) -> int:
    """2 when a well-formedness check fails (the spec is invalid), 1 for a property, else 0
    (findings are not a failure)."""
    if any(r.wellformedness and not r.passed for r in results):
        return 2
    return 1 if any(not r.passed for r in results) else 0


def problem_lines(results: Sequence[CheckResult]) -> list[str]:
    """``file:line:col: what — fix`` for every failed or errored check."""
    lines = []
    for r in results:
        if r.passed or r.skipped:
            continue
        where = r.location[0] if r.location else "?"
        lines.append(f"{where}: {r.name} {r.status}: {r.message} — {fix_of(r.name)}")
    return lines

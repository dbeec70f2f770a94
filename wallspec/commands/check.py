"""`wallspec check`: prove the spec's well-formedness and properties with z3."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table

from wallspec.console import out, problem
from wallspec.spec import Spec, SpecError, load
from wallspec.spec.model import Direction

from .common import DEFAULT_SPEC_PATH, JsonOpt, SpecArg, check_problems, emit, envelope, load_or_exit, run_checks


def edited_cells(model: Spec) -> frozenset[tuple[int, int, Direction]]:
    """The cells in which a spec other than the default one differs from it (a copy being
    edited), so that a failed check names the edited cell first; empty without a default spec
    or when the spec has other states than the default."""
    from wallspec.verify.diff import changed_cells

    if not DEFAULT_SPEC_PATH.is_file() or DEFAULT_SPEC_PATH.resolve() == Path(model.path).resolve():
        return frozenset()
    try:
        base = load(DEFAULT_SPEC_PATH)
    except SpecError:
        return frozenset()
    if [st.name for st in base.states] != [st.name for st in model.states]:
        return frozenset()  # other states: not a copy being edited, and every cell would differ
    return frozenset((c.k, c.k1, c.direction) for c in changed_cells(base, model))


def check(
    spec: SpecArg = DEFAULT_SPEC_PATH,
    as_json: JsonOpt = False,
    verbose: Annotated[bool, typer.Option("--verbose", help="list every finding, not just their count")] = False,
) -> None:
    """Prove the spec's well-formedness and properties with z3."""
    from wallspec.verify.checks import CHECKS
    from wallspec.verify.verdict import exit_code

    model = load_or_exit(spec)
    results = run_checks(model, edited=edited_cells(model))
    if as_json:
        emit(envelope(model, checks=[r.as_json() for r in results]))
    else:
        grid = Table(title=f"wallspec check {model.path}  (sha256 {model.sha256[:12]})")
        for column in ("check", "verdict", "seconds", "counterexample"):
            grid.add_column(column)
        colours = {"proved": "green", "findings": "yellow", "failed": "red", "error": "magenta"}
        for r in results:
            shown = "" if r.counterexample is None else json.dumps(r.counterexample, ensure_ascii=False)
            grid.add_row(r.name, f"[{colours[r.status]}]{r.status}[/]", f"{r.seconds:.3f}", shown.replace("[", r"\["))
        out.print(grid)
        declared = {r.name for r in results}
        for c in CHECKS:
            if c.name not in declared:
                out.print(f"{c.name}: not declared in this spec, nothing to prove", markup=False)
        for r in results:
            for note in r.notes:
                out.print(f"note ({r.name}): {note}", markup=False)
            if r.status == "findings":
                listed = "" if verbose else "; `wallspec check --verbose` lists them"
                out.print(f"findings ({r.name}): {r.message}{listed}", markup=False)
            for finding in r.findings if verbose else ():
                out.print(f"finding ({r.name}): {finding}", markup=False)
    for _, line in check_problems(model, results):
        problem(line)
    raise typer.Exit(exit_code(results))

"""`wallspec generate`: prove the spec, then render every target into one output tree."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from wallspec.console import out, problem
from wallspec.spec.loader import display_path
from wallspec.spec.project import project_dir

from .check import edited_cells
from .common import DEFAULT_SPEC_PATH, SpecArg, check_problems, load_or_exit, run_checks, writes_or_exit


def generate(
    spec: SpecArg = DEFAULT_SPEC_PATH,
    out_dir: Annotated[
        Path | None, typer.Option("--out", help="output directory [default: generated/ in the spec's project]")
    ] = None,
    check_only: Annotated[bool, typer.Option("--check", help="write nothing; exit 1 if DIR is stale")] = False,
    allow_failed_proofs: Annotated[
        bool, typer.Option("--allow-failed-proofs", help="generate even when a property fails")
    ] = False,
) -> None:
    """Prove the spec, then render C, Python, Rust and the conformance vectors."""
    from wallspec.codegen.generate import render_all
    from wallspec.codegen.writer import stale, write_tree
    from wallspec.verify.verdict import exit_code

    model = load_or_exit(spec)
    if out_dir is None:
        out_dir = Path(display_path(project_dir(model.path) / "generated"))
    results = run_checks(model, edited=edited_cells(model))  # a failure names the edited cell first, as check does
    verdict = exit_code(results)
    refused = verdict == 2 or (verdict == 1 and not allow_failed_proofs)
    override = "" if verdict == 2 else " (or --allow-failed-proofs)"
    for _, line in check_problems(model, results):
        # Each problem line says that nothing was written; no separate, unpositioned line.
        problem(line + (f"; {out_dir}: nothing written{override}" if refused else ""))
    if refused:
        raise typer.Exit(verdict)
    files = render_all(model, [r.name for r in results if not (r.passed or r.skipped)])
    if check_only:
        wrong = stale(out_dir, files)
        for path in wrong:
            problem(f"{out_dir / path}: stale — run `wallspec generate {model.path}`")
        if not wrong:
            out.print(f"{out_dir}: up to date with {model.path} ({len(files)} files)", markup=False)
        raise typer.Exit(1 if wrong else 0)
    with writes_or_exit(out_dir):
        changed = write_tree(out_dir, files)
    out.print(
        f"{out_dir}: {len(changed)} of {len(files)} files changed" + (f": {', '.join(changed)}" if changed else ""),
        markup=False,
    )

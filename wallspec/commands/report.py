"""`wallspec report`: every verification stage, written as four report files at once."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer

from wallspec.codegen.build import cache_dir
from wallspec.console import err, out, problem
from wallspec.sim.robot import MAX_LAP_TIME_S
from wallspec.spec.loader import display_path
from wallspec.spec.project import generated_dir

from .common import DEFAULT_SPEC_PATH, SpecArg, load_or_exit, out_dir_or_exit, refuse, writes_or_exit


def report(
    spec: SpecArg = DEFAULT_SPEC_PATH,
    out_dir: Annotated[Path, typer.Option("--out", help="where the four report files go")] = Path("reports"),
    worlds: Annotated[str, typer.Option(help="comma-separated built-in worlds (default: all)")] = "",
    max_time: Annotated[float, typer.Option("--max-time", help="simulated seconds per lap run")] = MAX_LAP_TIME_S,
    strict: Annotated[
        bool, typer.Option("--strict", help="fail (exit 1) when a stage was skipped, as CI does")
    ] = False,
) -> None:
    """Run every verification stage and write report.md, report.html, junit.xml, report.json.
    Exit 0 if everything passes, 1 if anything fails (or, with --strict, was skipped), 2 on
    invalid input."""
    from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    from wallspec.report.collect import Options, collect, junit_counts
    from wallspec.report.render import write
    from wallspec.sim.executor import open_executor
    from wallspec.sim.world import builtin_world_names

    model = load_or_exit(spec)
    known = builtin_world_names()
    chosen = tuple(w.strip() for w in worlds.split(",") if w.strip()) or known
    unknown = [w for w in chosen if w not in known]
    if unknown:
        refuse(f"--worlds: unknown world {', '.join(unknown)}", f"use {', '.join(known)}")
    if not (math.isfinite(max_time) and max_time > 0):
        refuse(f"--max-time: {max_time} is not a positive number of seconds", "e.g. --max-time 900")
    out_dir_or_exit(out_dir)
    import z3

    z3.set_param("ctrl_c", False)  # Ctrl-C is the user's: exit 130, never a failed proof
    generated = Path(display_path(generated_dir(model.path)))  # the spec's project's, shown as before
    options = Options(generated=generated, build=cache_dir(model.path), worlds=chosen, max_time_s=max_time)
    with open_executor() as pool, Progress(
        SpinnerColumn(), TextColumn("{task.description}"), TimeElapsedColumn(), console=err, transient=False
    ) as bar:
        task = bar.add_task("report", total=None)
        result = collect(model, options, lambda what: bar.update(task, description=f"report: {what}"), pool)
        bar.update(task, description="report: writing")
    with writes_or_exit(out_dir):
        paths = write(result, out_dir)
    out.print(f"report {'PASS' if result.passed else 'FAIL'}: wrote {', '.join(str(p) for p in paths)}", markup=False)
    for reason in result.skipped:
        problem(f"{model.path}: {reason}" + ("" if strict else " (report --strict fails on this)"))
    counts = junit_counts(result)
    skipped = len(result.skipped)
    out.print(
        f"report: {counts['tests'] - counts['failures'] - skipped} passed, {counts['failures']} failed"
        + (f", {skipped} skipped" if skipped else ""),
        markup=False,
    )
    raise typer.Exit(0 if result.passed and not (strict and skipped) else 1)

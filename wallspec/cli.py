"""The ``wallspec`` command. Exit codes: 0 ok, 1 a property or lap failed, 2 bad input."""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from functools import partial
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.table import Table

from wallspec.console import err, out
from wallspec.sim.robot import MAX_LAP_TIME_S
from wallspec.spec import DEFAULT_SPEC, Spec, SpecError, load
from wallspec.spec.model import DIRECTIONS
from wallspec.spec.semantics import resolve

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    help="Keep a wall-following rule base in one checked YAML spec; prove it, "
    "generate C, Python and Rust from it, and simulate it.",
)

SpecArg = Annotated[Path, typer.Argument(help="the spec file", show_default=True)]
JsonOpt = Annotated[bool, typer.Option("--json", help="machine-readable output on stdout")]
WELL_FORMEDNESS = {"encoding", "completeness", "disjointness"}  # a spec failing these is invalid


def load_or_exit(path: Path) -> Spec:
    """Load a spec; on failure print one line per problem and exit 2."""
    try:
        return load(path)
    except SpecError as e:
        for problem in e.problems[:20]:
            err.print(str(problem), markup=False)
        if len(e.problems) > 20:
            err.print(f"... and {len(e.problems) - 20} more problems", markup=False)
        raise typer.Exit(2) from None


@contextmanager
def writes_or_exit(out_dir: Path) -> Iterator[None]:
    """Writing an output tree: a refused or failed write is one line and exit 2."""
    from wallspec.codegen.writer import Refused

    try:
        yield
    except Refused as e:
        err.print(f"--out {out_dir}: {e}; nothing was written", markup=False)
        raise typer.Exit(2) from None
    except OSError as e:
        err.print(
            f"--out {out_dir}: cannot write ({e.strerror}) — check the directory and its permissions; "
            "nothing was written",
            markup=False,
        )
        raise typer.Exit(2) from None


def emit_json(data: Any) -> None:
    sys.stdout.write(json.dumps(data, indent=2, ensure_ascii=False) + "\n")


@app.command()
def check(spec: SpecArg = Path(DEFAULT_SPEC), as_json: JsonOpt = False) -> None:
    """Prove the spec's well-formedness and properties with z3."""
    from wallspec.verify.checks import run_checks
    from wallspec.verify.verdict import exit_code, problem_lines

    model = load_or_exit(spec)
    results = run_checks(model)
    if as_json:
        emit_json({"spec": model.path, "sha256": model.sha256, "checks": [r.as_json() for r in results]})
    else:
        grid = Table(title=f"wallspec check {model.path}  (sha256 {model.sha256[:12]})")
        for column in ("check", "status", "seconds", "result"):
            grid.add_column(column)
        colours = {"proved": "green", "failed": "red", "error": "magenta"}
        for r in results:
            grid.add_row(r.name, f"[{colours[r.status]}]{r.status}[/]", f"{r.seconds:.3f}", r.message)
        out.print(grid)
        from wallspec.verify.checks import CHECKS

        for c in CHECKS:
            if c.name not in {r.name for r in results}:
                out.print(f"{c.name}: not declared in this spec, nothing to prove")
        for r in results:
            for note in r.notes:
                out.print(f"note ({r.name}): {note}", markup=False)
            if r.counterexample is not None:
                out.print(f"counterexample ({r.name}): {json.dumps(r.counterexample)}", markup=False)
    for line in problem_lines(results):
        err.print(line, markup=False)
    raise typer.Exit(exit_code(results))


@app.command()
def table(spec: SpecArg = Path(DEFAULT_SPEC), as_json: JsonOpt = False) -> None:
    """Print the fully resolved table: Table 1 and its cw and ccw resolutions."""
    model = load_or_exit(spec)
    from wallspec.verify.checks import run_checks
    from wallspec.verify.verdict import problem_lines

    broken = problem_lines([r for r in run_checks(model, WELL_FORMEDNESS)])
    if broken:
        for line in broken:
            err.print(line, markup=False)
        raise typer.Exit(2)
    ids = list(model.state_ids)
    if as_json:
        emit_json(
            [
                {"k": k, "k1": k1, "direction": way, "action": (a := resolve(model, k, k1, way)), "code": model.code(a)}
                for k in ids
                for k1 in ids
                for way in DIRECTIONS
            ]
        )
        return
    grids: list[tuple[str, Callable[[int, int], str]]] = [
        ("Table 1 (fx = the counter decides)", lambda k, k1: model.table[(k, k1)].value),
        *[(f"Resolved, {way}", partial(resolve, model, way=way)) for way in DIRECTIONS],
    ]
    for title, cell in grids:
        grid = Table(title=title)
        grid.add_column("k \\ k1")
        for k1 in ids:
            grid.add_column(str(k1))
        for k in ids:
            grid.add_row(f"{k} {model.state(k).name}", *[cell(k, k1) for k1 in ids])
        out.print(grid)


@app.command()
def generate(
    spec: SpecArg = Path(DEFAULT_SPEC),
    out_dir: Annotated[Path, typer.Option("--out", help="output directory")] = Path("generated"),
    check_only: Annotated[bool, typer.Option("--check", help="write nothing; exit 1 if DIR is stale")] = False,
    allow_failed_proofs: Annotated[
        bool, typer.Option("--allow-failed-proofs", help="generate even when a property fails")
    ] = False,
) -> None:
    """Prove the spec, then render C, Python, Rust and the conformance vectors."""
    from wallspec.codegen.generate import render_all
    from wallspec.codegen.writer import stale, write_tree
    from wallspec.verify.checks import run_checks
    from wallspec.verify.verdict import exit_code, problem_lines

    model = load_or_exit(spec)
    results = run_checks(model)
    verdict = exit_code(results)
    for line in problem_lines(results):
        err.print(line, markup=False)
    if verdict == 2 or (verdict == 1 and not allow_failed_proofs):
        err.print("nothing written" + ("" if verdict == 2 else " (--allow-failed-proofs overrides)"))
        raise typer.Exit(verdict)
    files = render_all(model)
    if check_only:
        wrong = stale(out_dir, files)
        for path in wrong:
            err.print(f"{out_dir / path}: stale — run `wallspec generate {model.path}`", markup=False)
        if not wrong:
            out.print(f"{out_dir}: up to date with {model.path} ({len(files)} files)")
        raise typer.Exit(1 if wrong else 0)
    with writes_or_exit(out_dir):
        changed = write_tree(out_dir, files)
    out.print(
        f"{out_dir}: {len(changed)} of {len(files)} files changed" + (f": {', '.join(changed)}" if changed else "")
    )


@app.command("diff")
def diff_specs(
    old: Annotated[Path, typer.Argument(help="the spec before the edit")],
    new: Annotated[Path, typer.Argument(help="the spec after the edit")],
    as_json: JsonOpt = False,
) -> None:
    """Semantic diff: changed (k, k1, direction) actions, property verdicts and parameters.
    Exit 0 without behavioural change, 1 with changes, 2 on invalid input."""
    from wallspec.verify.diff import diff, render

    before, after = load_or_exit(old), load_or_exit(new)
    from wallspec.verify.checks import run_checks
    from wallspec.verify.verdict import problem_lines

    broken = [line for spec in (before, after) for line in problem_lines(run_checks(spec, WELL_FORMEDNESS))]
    if broken:
        for line in broken:
            err.print(line, markup=False)
        raise typer.Exit(2)
    result = diff(before, after)
    if as_json:
        emit_json(result.as_json())
    else:
        sys.stdout.write("\n".join(render(result, before, after)) + "\n")  # unwrapped, for PR comments
    raise typer.Exit(0 if result.empty else 1)


@app.command()
def report(
    spec: SpecArg = Path(DEFAULT_SPEC),
    out_dir: Annotated[Path, typer.Option("--out", help="where the four report files go")] = Path("reports"),
    worlds: Annotated[str, typer.Option(help="comma-separated built-in worlds (default: all)")] = "",
    max_time: Annotated[float, typer.Option("--max-time", help="simulated seconds per lap run")] = MAX_LAP_TIME_S,
) -> None:
    """Run every verification stage and write report.md, report.html, junit.xml, report.json.
    Exit 0 if everything passes, 1 if anything fails, 2 on invalid input."""
    from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    from wallspec.report.collect import Options, collect
    from wallspec.report.render import write
    from wallspec.sim.world import builtin_world_names

    model = load_or_exit(spec)
    chosen = tuple(w.strip() for w in worlds.split(",") if w.strip()) or builtin_world_names()
    unknown = [w for w in chosen if w not in builtin_world_names()]
    if unknown:
        err.print(f"--worlds: unknown world {', '.join(unknown)} — use {', '.join(builtin_world_names())}")
        raise typer.Exit(2)
    if not (math.isfinite(max_time) and max_time > 0):
        err.print(f"--max-time: {max_time} is not a positive number of seconds — e.g. --max-time 900")
        raise typer.Exit(2)
    options = Options(generated=Path("generated"), build=Path("build"), worlds=chosen, max_time_s=max_time)
    with Progress(
        SpinnerColumn(), TextColumn("{task.description}"), TimeElapsedColumn(), console=err, transient=False
    ) as bar:
        task = bar.add_task("report", total=None)
        result = collect(model, options, lambda what: bar.update(task, description=f"report: {what}"))
        bar.update(task, description="report: writing")
    with writes_or_exit(out_dir):
        paths = write(result, out_dir)
    out.print(f"report {'PASS' if result.passed else 'FAIL'}: wrote {', '.join(str(p) for p in paths)}")
    from wallspec.report.collect import junit_counts

    counts = junit_counts(result)
    out.print(f"report: {counts['tests'] - counts['failures']} passed, {counts['failures']} failed")
    raise typer.Exit(0 if result.passed else 1)


from wallspec.sim_command import sim  # noqa: E402  (it needs load_or_exit above)

app.command()(sim)

from wallspec.tune.command import tune  # noqa: E402

app.command()(tune)


def main() -> None:
    app()

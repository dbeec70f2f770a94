"""`wallspec world WORLD [--distance D] [--plot DIR]`: could any wall follower lap this world?"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table

from wallspec.console import out

from .common import DEFAULT_SPEC_PATH, JsonOpt, emit, envelope, load_or_exit, out_dir_or_exit, refuse
from .sim import WORLDS, world_or_exit


def world(
    name: Annotated[str, typer.Argument(help=f"a built-in world ({', '.join(WORLDS)}) or a world YAML file",
                                        metavar="WORLD")],
    spec: Annotated[Path, typer.Option("--spec", help="the spec: its follow distance and coverage reach")] = (
        DEFAULT_SPEC_PATH
    ),
    distance: Annotated[
        float | None, typer.Option("--distance", help="follow distance, metres [default: the spec's]")
    ] = None,
    plot: Annotated[Path | None, typer.Option("--plot", help="draw the ideal paths (PNG and SVG) into DIR")] = None,
    as_json: JsonOpt = False,
) -> None:
    """The lappability oracle: the ideal path at the follow distance, strict (d from every wall)
    and with the motion law (centred in passages narrower than 2d), its coverage, whether the
    honest lap closes on it, and each stretch of outer wall it cannot pass, with the cause.
    Exit 0 when the world is lappable with the motion law, 1 when not, 2 on bad input."""
    from wallspec.sim.controllers import follow_distance, robot_from_spec
    from wallspec.sim.oracle import BODY_CLEARANCE_M, lappability
    from wallspec.sim.run import coverage_reach

    model = load_or_exit(spec)
    if distance is not None and not (math.isfinite(distance) and 0.0 < distance <= 5.0):
        refuse(f"--distance {distance}", "use a follow distance in metres, above 0 and at most 5")
    if plot is not None:
        out_dir_or_exit(plot, swapped=False, option="--plot")
    w = world_or_exit(name, "WORLD")
    robot = robot_from_spec(model)
    body_m = robot.radius_m + BODY_CLEARANCE_M
    if distance is not None and distance < body_m:
        refuse(f"--distance {distance:g}: the body ({robot.radius_m:g} m radius + {BODY_CLEARANCE_M:g} m clearance) "
               "cannot keep that close to a wall", f"use a follow distance of at least {body_m:g} m")
    d = follow_distance(model) if distance is None else distance
    lap = lappability(w, d, coverage_reach(robot), robot_radius_m=robot.radius_m)
    paths = []
    if plot is not None:
        from wallspec.sim.plots import plot_ideal_paths  # matplotlib only when asked to plot

        paths = plot_ideal_paths(w, lap, plot)
    if as_json:
        stretches = {
            kind: [
                {"start_m": s.start_m, "length_m": s.length_m, "x": s.x, "y": s.y, "cause": s.cause}
                for s in path.uncovered
            ]
            for kind, path in (("strict", lap.strict), ("motion", lap.motion))
        }
        emit(envelope(model, world=w.name, **lap.summary(), stretches=stretches, plots=[str(p) for p in paths]))
        raise typer.Exit(0 if lap.lappable else 1)
    grid = Table(title=f"{w.name} at d = {d:g} m")
    for column in ("ideal path", "lappable", "coverage", "uncovered wall (cause: metres at x, y)"):
        grid.add_column(column)
    for kind, path in (("strict", lap.strict), ("with the motion law", lap.motion)):
        where = "; ".join(f"{s.cause}: {s.length_m:.1f} m at ({s.x:.1f}, {s.y:.1f})" for s in path.uncovered)
        grid.add_row(kind, "yes" if path.laps else "[red]no[/]", f"{path.coverage:.0%}", where or "—")
    out.print(grid)
    if paths:
        out.print(f"plots in {plot}", markup=False)
    raise typer.Exit(0 if lap.lappable else 1)

"""`wallspec sim`: run a generated controller in the pymunk simulator."""

from __future__ import annotations

import json
import math
import sys
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from rich.progress import BarColumn, Progress, TaskID, TextColumn, TimeElapsedColumn
from rich.table import Table

from wallspec.console import err, out
from wallspec.sim.robot import LIDAR_DROPOUT, LIDAR_NOISE_M, MAX_LAP_TIME_S
from wallspec.spec import DEFAULT_SPEC, Spec
from wallspec.spec.jsonable import finite
from wallspec.verify.targets import IMPLEMENTATIONS

if TYPE_CHECKING:
    from wallspec.sim.campaign import Faults


SIM_IMPLS = IMPLEMENTATIONS


def _summary(result: Any, spec: Spec) -> dict[str, Any]:
    summary: dict[str, Any] = finite({**result.summary(), "spec_sha256": spec.sha256, "spec": spec.path})
    return summary


def _advance(bar: Progress, task: TaskID, sim_time_s: float, max_time_s: float) -> None:
    bar.update(task, completed=min(sim_time_s, max_time_s))


def sim(
    world: Annotated[str, typer.Option("--world", help="a built-in world name or a world YAML file")] = "",
    impl: Annotated[str, typer.Option("--impl", help="reference | python | c | rust")] = "",
    spec_path: Annotated[Path, typer.Option("--spec", help="the rule base")] = Path(DEFAULT_SPEC),
    seed: Annotated[int, typer.Option("--seed", help="seed for the lidar noise and faults")] = 0,
    max_time: Annotated[float, typer.Option("--max-time", help="simulated seconds before giving up")] = MAX_LAP_TIME_S,
    plot: Annotated[Path | None, typer.Option("--plot", help="write PNG and SVG plots into DIR")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="machine-readable output on stdout")] = False,
    run_all: Annotated[bool, typer.Option("--all", help="every built-in world x implementation")] = False,
    campaign: Annotated[int, typer.Option("--campaign", help="run N seeded random rooms per target")] = 0,
    noise: Annotated[float, typer.Option("--noise", help="lidar range noise sigma, metres")] = LIDAR_NOISE_M,
    dropout: Annotated[float, typer.Option("--dropout", help="share of beams reading 0, NaN or inf")] = LIDAR_DROPOUT,
    blind: Annotated[str, typer.Option("--blind", help="blind this sector for 1 s per run")] = "",
    latency: Annotated[int, typer.Option("--latency", help="lidar latency, in scans")] = 0,
    out_dir: Annotated[Path, typer.Option("--out", help="campaign: campaign.json and failing rooms")] = Path(
        "reports/campaign"
    ),
    executor: Annotated[str, typer.Option("--executor", help="campaign: 'local' or tcp://SCHEDULER:8786")] = "local",
) -> None:
    """Closed loop in pymunk: lidar -> classify -> step -> motion, until a strict lap.
    Exit 0 on a strict lap (all of them with --all), 1 otherwise, 2 on bad input.
    With --campaign N: N random rooms for each target (--impl, or python, c and rust with
    --all or by default), with the given faults; exit 1 on any collision or disagreement."""
    from wallspec.cli import load_or_exit
    from wallspec.sim.controllers import controller, robot_from_spec
    from wallspec.sim.plots import plot_run
    from wallspec.sim.run import simulate
    from wallspec.sim.world import WorldError, builtin_world_names, resolve_world
    from wallspec.verify.targets import BuildError

    model = load_or_exit(spec_path)
    for bad, message in (
        (not (math.isfinite(max_time) and max_time > 0), f"--max-time {max_time}: use a positive number of seconds"),
        (seed < 0, f"--seed {seed}: use a whole number >= 0"),
        (campaign < 0, f"--campaign {campaign}: use a number of rooms >= 1"),
        (bool(campaign) and bool(world), "--world does not go with --campaign, which draws its own rooms"),
    ):
        if bad:
            err.print(f"sim: {message}")
            raise typer.Exit(2)
    faults = faults_or_exit(model, noise, dropout, blind, latency)
    if campaign:
        run_campaign_command(model, campaign, seed, "" if run_all else impl, faults, max_time, out_dir, executor)
    impls = SIM_IMPLS if run_all else (impl,)
    if not run_all and not impl:
        err.print(f"--impl is required — use one of {', '.join(SIM_IMPLS)} (or --all)")
        raise typer.Exit(2)
    if impl and impl not in SIM_IMPLS:
        err.print(f"--impl: unknown implementation '{impl}' — use one of {', '.join(SIM_IMPLS)}")
        raise typer.Exit(2)
    if not run_all and not world:
        err.print("--world is required (a built-in world or a file) — or use --all")
        raise typer.Exit(2)
    names = builtin_world_names() if run_all else (world,)
    try:
        worlds = [resolve_world(name) for name in names]
    except WorldError as e:
        err.print(str(e), markup=False)
        raise typer.Exit(2) from None
    robot = robot_from_spec(model)
    results = []
    with Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        TextColumn("{task.percentage:>3.0f}%"),
        TimeElapsedColumn(),
        console=err,
        disable=as_json and not sys.stderr.isatty(),
    ) as bar:
        for w in worlds:
            for name in impls:
                task = bar.add_task(f"{w.name} x {name}", total=max_time)
                try:
                    ctl = controller(name, model)
                except BuildError as e:
                    err.print(f"{name}: cannot build the generated target — {e}", markup=False)
                    raise typer.Exit(2) from None
                result = simulate(
                    w,
                    robot,
                    ctl,
                    impl=name,
                    seed=seed,
                    max_time_s=max_time,
                    progress=partial(_advance, bar, task),
                    config=faults.config(seed),
                )
                bar.update(task, completed=max_time)
                results.append(result)
                if plot is not None:
                    plot_run(result, w, plot, {a.code: a.name for a in model.actions})
    summaries = [_summary(r, model) for r in results]
    if as_json:
        sys.stdout.write(json.dumps(summaries if run_all else summaries[0], indent=2) + "\n")
    else:
        grid = Table(title=f"wallspec sim ({model.path})")
        for column in (
            "world",
            "impl",
            "strict lap",
            "paper lap",
            "lap time s",
            "collisions",
            "coverage",
            "real-time x",
            "actions sha256",
        ):
            grid.add_column(column)
        for s in summaries:
            grid.add_row(
                s["world"],
                s["impl"],
                "yes" if s["lap_completed"] else "[red]no[/]",
                "yes" if s["paper_lap_completed"] else "no",
                "—" if s["lap_time_s"] is None else f"{s['lap_time_s']:.1f}",
                str(s["collisions"]),
                f"{100 * s['wall_coverage']:.0f}%",
                f"{s['real_time_factor'] or 0:.0f}",
                s["actions_sha256"][:12],
            )
        out.print(grid)
        if plot is not None:
            out.print(f"plots in {plot}")
    raise typer.Exit(0 if all(r.lap_completed for r in results) else 1)


def faults_or_exit(model: Spec, noise: float, dropout: float, blind: str, latency: int) -> Faults:
    from wallspec.sim.campaign import Faults

    try:
        faults = Faults(noise_std_m=noise, dropout=dropout, blind_sector=blind or None, latency_scans=latency)
    except ValueError as e:
        err.print(f"sim: {e}")
        raise typer.Exit(2) from None
    if blind and blind not in [s.name for s in model.sensors]:
        err.print(f"--blind: no sector '{blind}' — use one of {', '.join(s.name for s in model.sensors)}")
        raise typer.Exit(2)
    return faults


def run_campaign_command(
    model: Spec, count: int, seed: int, impl: str, faults: Faults, max_time: float, out_dir: Path, executor: str = ""
) -> None:
    from wallspec.sim.campaign import run_campaign
    from wallspec.sim.executor import parse_address
    from wallspec.verify.targets import BuildError

    try:
        address = parse_address(executor)
    except ValueError as e:
        err.print(str(e), markup=False)
        raise typer.Exit(2) from None

    if impl and impl not in SIM_IMPLS:
        err.print(f"--impl: unknown implementation '{impl}' — use one of {', '.join(SIM_IMPLS)}")
        raise typer.Exit(2)
    impls = (impl,) if impl else ("python", "c", "rust")
    with Progress(
        TextColumn("campaign"),
        BarColumn(),
        TextColumn("{task.completed}/{task.total} runs"),
        TimeElapsedColumn(),
        console=err,
    ) as bar:
        task = bar.add_task("campaign", total=count * len(impls))
        try:
            result = run_campaign(
                model.path,
                impls,
                count,
                seed,
                faults,
                max_time_s=max_time,
                out_dir=out_dir,
                executor=address,
                progress=lambda done, _total: bar.update(task, completed=done),
            )
        except BuildError as e:
            err.print(f"cannot build a generated target — {e}", markup=False)
            raise typer.Exit(2) from None
        except OSError as e:
            err.print(str(e), markup=False)
            raise typer.Exit(2) from None
    grid = Table(title=f"campaign: {count} rooms from seed {seed}, faults {result['faults']}")
    for column in ("target", "strict lap rate", "paper lap rate", "collisions", "mean lap time s", "failure modes"):
        grid.add_column(column)
    for name, t in result["targets"].items():
        survey = t["survey"]
        modes = ", ".join(f"{m} {n}" for m, n in sorted(survey["modes"].items()) if m != "lap")
        grid.add_row(
            name,
            f"{100 * t['lap_rate']:.1f}%",
            f"{100 * survey['paper_laps'] / t['rooms']:.1f}%",
            str(t["collisions"]),
            "—" if t["mean_lap_time_s"] is None else f"{t['mean_lap_time_s']:.1f}",
            modes,
        )
    out.print(grid)
    out.print(
        f"actions identical across targets: {'yes' if result['identical_actions'] else 'NO'}; "
        f"results and failing rooms in {out_dir}"
    )
    ok = result["identical_actions"] and all(t["collisions"] == 0 for t in result["targets"].values())
    raise typer.Exit(0 if ok else 1)

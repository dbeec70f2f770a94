"""`wallspec sim`: run a generated controller in the pymunk simulator."""

from __future__ import annotations

import math
from dataclasses import replace
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from rich.progress import Progress, TaskID
from rich.table import Table

from wallspec.codegen.targets import IMPLEMENTATIONS
from wallspec.console import out, progress_bar
from wallspec.sim.robot import LIDAR_DROPOUT, LIDAR_NOISE_M, MAX_LAP_TIME_S
from wallspec.sim.world import builtin_world_names
from wallspec.spec import Spec

from .campaign import faults_or_exit
from .common import (
    DEFAULT_SPEC_PATH,
    Impl,
    building,
    emit,
    envelope,
    load_or_exit,
    out_dir_or_exit,
    readable_file_or_exit,
    refuse,
)
from .record import record_path_or_exit, recording_or_exit

if TYPE_CHECKING:
    from wallspec.sim.controllers import TargetController
    from wallspec.sim.laps import LapCriteria
    from wallspec.sim.robot import Controller, Ticker

WORLDS = builtin_world_names()
ImplOpt = Annotated[
    Impl | None, typer.Option("--impl", help="the implementation to run, or the built-in wall follower (a baseline)")
]
WorldOpt = Annotated[str, typer.Option("--world", help=f"a built-in world ({', '.join(WORLDS)}) or a world YAML file")]


def _advance(bar: Progress, task: TaskID, sim_time_s: float, max_time_s: float) -> None:
    bar.update(task, completed=min(sim_time_s, max_time_s))


def world_or_exit(name: str, option: str = "--world") -> Any:
    """A built-in world by name, or a world file; anything else lists the built-in worlds."""
    from wallspec.sim.world import resolve_world

    if name not in WORLDS:
        if not Path(name).exists():
            refuse(f"{option} {name}: no built-in world or world file of that name",
                   f"use one of {', '.join(WORLDS)}, or the path of a world YAML file")
        readable_file_or_exit(Path(name), "a world YAML file")
    return resolve_world(name)


def sim(
    spec: Annotated[Path, typer.Argument(help="the spec file (or --spec)", metavar="SPEC")] = DEFAULT_SPEC_PATH,
    world: WorldOpt = "",
    impl: ImplOpt = None,
    spec_opt: Annotated[Path | None, typer.Option("--spec", help="the spec file (as SPEC)")] = None,
    seed: Annotated[int, typer.Option("--seed", help="seed for the lidar noise and faults")] = 0,
    max_time: Annotated[float, typer.Option("--max-time", help="simulated seconds before giving up")] = MAX_LAP_TIME_S,
    plot: Annotated[Path | None, typer.Option("--plot", help="write PNG and SVG plots into DIR")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="machine-readable output on stdout")] = False,
    run_all: Annotated[bool, typer.Option("--all", help="every built-in world x implementation")] = False,
    noise: Annotated[float, typer.Option("--noise", help="lidar range noise sigma, metres")] = LIDAR_NOISE_M,
    dropout: Annotated[float, typer.Option("--dropout", help="share of beams reading 0, NaN or inf")] = LIDAR_DROPOUT,
    blind: Annotated[str, typer.Option("--blind", help="blind this sector for 1 s per run")] = "",
    latency: Annotated[int, typer.Option("--latency", help="lidar latency, in scans")] = 0,
    lap_coverage: Annotated[
        float | None, typer.Option("--lap-coverage", help="share of the outer wall a lap must pass [default: 0.9]")
    ] = None,
    record: Annotated[Path | None, typer.Option("--record", help="write the run as MCAP (opens in Foxglove)")] = None,
    ros: Annotated[bool, typer.Option("--ros", help="be a ROS 2 robot: /scan, /odom, /clock out; /cmd_vel in")] = False,
    real_time: Annotated[
        bool, typer.Option("--real-time", help="--ros: keep to the wall clock instead of waiting for each command")
    ] = False,
    stamped: Annotated[bool, typer.Option("--stamped", help="--ros: /cmd_vel is TwistStamped, not Twist")] = False,
) -> None:
    """Closed loop in pymunk: lidar -> classify -> step -> motion, until a strict lap.
    Exit 0 on a strict lap (all of them with --all), 1 otherwise, 2 on bad input.
    `wallspec sim --campaign N ...` is an alias of `wallspec campaign --rooms N ...` (random rooms).
    With --ros: the robot on a ROS 2 graph, driven by whatever answers on /cmd_vel (e.g.
    `wallspec ros`); lockstep unless --real-time."""
    from wallspec.sim.controllers import controller, robot_from_spec
    from wallspec.sim.follower import ACTIONS as FOLLOWER_ACTIONS
    from wallspec.sim.follower import IMPL as FOLLOWER
    from wallspec.sim.follower import WallFollower, follower_from_spec
    from wallspec.sim.run import simulate

    if spec_opt is not None and spec != DEFAULT_SPEC_PATH and spec_opt != spec:
        refuse(f"two specs given: {spec} and --spec {spec_opt}", "give the spec once, as SPEC")
    model = load_or_exit(spec_opt or spec)

    for bad, message, fix in (
        (not (math.isfinite(max_time) and max_time > 0), f"--max-time {max_time}", "use a positive number of seconds"),
        (seed < 0, f"--seed {seed}", "use a whole number >= 0"),
        (run_all and impl is not None, "--all runs every implementation", "drop --impl, or --all"),
        (ros and (run_all or impl is not None or record is not None),
         "--ros drives the robot from /cmd_vel", "drop --impl, --all and --record; start "
         "`wallspec ros --impl c` beside it"),
        (not ros and (real_time or stamped), f"--{'real-time' if real_time else 'stamped'} is a --ros option",
         "add --ros, or drop it"),
    ):
        if bad:
            refuse(message, fix)
    if ros:
        from .ros import ros_or_exit

        ros_or_exit("wallspec sim --ros")
    if record is not None:
        if run_all:
            refuse("--record takes one run", "give --world and --impl, without --all")
        if impl == "follower":
            refuse("--record records a generated controller", "give --impl reference, python, c or rust")
        record_path_or_exit(record)
    if plot is not None:
        out_dir_or_exit(plot, swapped=False, option="--plot")
    faults = faults_or_exit(model, noise, dropout, blind, latency)
    criteria = criteria_or_exit(lap_coverage)
    if not run_all and not impl and not ros:
        refuse("--impl is required", f"use one of {', '.join(IMPLEMENTATIONS)} (or --all)")
    if not run_all and not world:
        refuse("--world is required", f"use one of {', '.join(WORLDS)}, a world file, or --all")
    impls: tuple[str, ...] = () if ros else IMPLEMENTATIONS if run_all else (str(impl),)  # --ros: the graph's
    worlds = [world_or_exit(name) for name in (WORLDS if run_all else (world,))]
    robot = robot_from_spec(model)
    results = []
    with progress_bar("{task.description}", "{task.percentage:>3.0f}%", quiet=as_json) as bar:
        if ros:
            from .ros import simulate_over_ros

            task = bar.add_task(f"{worlds[0].name} x ros", total=max_time)
            config = replace(faults.config(seed), criteria=criteria)
            results.append(simulate_over_ros(model, worlds[0], config, max_time, seed, lockstep=not real_time,
                                             stamped=stamped, progress=partial(_advance, bar, task)))
        for w in worlds:
            for name in impls:
                task = bar.add_task(f"{w.name} x {name}", total=max_time)
                config = replace(faults.config(seed), criteria=criteria)
                ctl: TargetController | None = None
                if name == FOLLOWER:
                    driver: Controller | Ticker = WallFollower(follower_from_spec(model, robot.radius_m))
                else:
                    with building(name):
                        driver = ctl = controller(name, model)
                with recording_or_exit(record, w, ctl, config.lidar, model) as on_scan:
                    result = simulate(
                        w,
                        robot,
                        driver,
                        impl=name,
                        seed=seed,
                        max_time_s=max_time,
                        progress=partial(_advance, bar, task),
                        config=config,
                        on_scan=on_scan,
                    )
                bar.update(task, completed=max_time)
                results.append(result)
                if plot is not None:
                    from wallspec.sim.plots import plot_run  # matplotlib only when asked to plot

                    names = FOLLOWER_ACTIONS if name == FOLLOWER else {a.code: a.name for a in model.actions}
                    plot_run(result, w, plot, names)
    summaries = [{**r.summary(), "spec": model.path} for r in results]
    if as_json:
        emit(envelope(model, runs=summaries))
    else:
        _print_table(model, summaries)
        if plot is not None:
            out.print(f"plots in {plot}", markup=False)
        if record is not None:
            out.print(f"recorded {summaries[0]['scans']} scans in {record}", markup=False)
    raise typer.Exit(0 if all(r.lap_completed for r in results) else 1)


def criteria_or_exit(lap_coverage: float | None) -> LapCriteria:
    from wallspec.sim.laps import LapCriteria

    try:
        return LapCriteria() if lap_coverage is None else LapCriteria(coverage_threshold=lap_coverage)
    except ValueError:
        refuse(f"--lap-coverage {lap_coverage}", "use a share of the outer wall in (0, 1], e.g. 0.9")


def _print_table(model: Spec, summaries: list[dict[str, Any]]) -> None:
    grid = Table(title=f"wallspec sim ({model.path})")
    for column in ("world", "impl", "strict lap", "paper lap", "lap time s", "collisions", "guard scans", "coverage",
                   "real-time x"):
        grid.add_column(column)
    grid.add_column("actions sha256", overflow="fold")  # in full: it is compared across runs and targets
    for s in summaries:
        grid.add_row(
            s["world"],
            s["impl"],
            "yes" if s["lap_completed"] else "[red]no[/]",
            "yes" if s["paper_lap_completed"] else "no",
            "—" if s["lap_time_s"] is None else f"{s['lap_time_s']:.1f}",
            str(s["collisions"]),
            str(s["guard_scans"]),
            f"{100 * s['wall_coverage']:.0f}%",
            f"{s['real_time_factor'] or 0:.0f}",
            s["actions_sha256"],
        )
    out.print(grid)

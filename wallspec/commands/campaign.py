"""`wallspec campaign SPEC --rooms N`: seeded random rooms per target; the faults and the output
checks. `wallspec sim --campaign N ...` is its alias (wallspec.cli turns it into this command)."""

from __future__ import annotations

import math
from collections import Counter
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Literal

import typer
from rich.table import Table

from wallspec.console import out, progress_bar
from wallspec.sim.robot import LIDAR_DROPOUT, LIDAR_NOISE_M, MAX_LAP_TIME_S
from wallspec.spec import Spec

from .common import DEFAULT_SPEC_PATH, Impl, building, load_or_exit, out_dir_or_exit, refuse

if TYPE_CHECKING:
    from wallspec.sim.campaign import Faults, Plots
    from wallspec.sim.executor import Executor

ALIAS = "--campaign"  # `wallspec sim --campaign N` is `wallspec campaign --rooms N`


def faults_or_exit(model: Spec, noise: float, dropout: float, blind: str, latency: int) -> Faults:
    from wallspec.sim.campaign import Faults

    faults = Faults(noise_std_m=noise, dropout=dropout, blind_sector=blind or None, latency_scans=latency)
    sensors = [s.name for s in model.sensors]
    if blind and blind not in sensors:
        refuse(f"--blind: no sector '{blind}'", f"use one of {', '.join(sensors)}")
    return faults


MAX_ROOMS = 100_000  # a campaign's rows are kept in memory until it ends
ANOTHER = "choose a new directory, or an earlier campaign's output directory"


def campaign_out_or_exit(out_dir: Path) -> None:
    """Refuse an output the campaign could not write, or would write over something that is not
    a campaign's, before any room runs."""
    from wallspec.sim.campaign import SUMMARY, not_written_by_a_campaign

    out_dir_or_exit(out_dir)
    where = f"--out {out_dir}"
    if out_dir.is_dir() and any(out_dir.iterdir()):
        if not (out_dir / SUMMARY).is_file():
            refuse("holds files but no campaign.json: it is not a campaign's output", ANOTHER, file=where)
        strangers = not_written_by_a_campaign(out_dir)
        if strangers:
            shown = ", ".join(strangers[:3]) + (f" and {len(strangers) - 3} more" if len(strangers) > 3 else "")
            refuse(f"holds {shown}, which no campaign writes, and a campaign replaces the whole directory",
                   f"move {'it' if len(strangers) == 1 else 'them'} out, or {ANOTHER}",
                   file=where)


def campaign(
    spec: Annotated[Path, typer.Argument(help="the spec file (or --spec)", metavar="SPEC")] = DEFAULT_SPEC_PATH,
    rooms: Annotated[int, typer.Option("--rooms", help="seeded random rooms per target")] = 100,
    rooms_alias: Annotated[int | None, typer.Option(ALIAS, hidden=True, help="--rooms, as `sim --campaign`")] = None,
    impl: Annotated[
        Impl | None, typer.Option("--impl", help="the one target to run [default: python, c and rust]")
    ] = None,
    run_all: Annotated[bool, typer.Option("--all", help="python, c and rust (the default)")] = False,
    spec_opt: Annotated[Path | None, typer.Option("--spec", help="the spec file (as SPEC)")] = None,
    seed: Annotated[int, typer.Option("--seed", help="the first room's seed")] = 0,
    max_time: Annotated[float, typer.Option("--max-time", help="simulated seconds per run")] = MAX_LAP_TIME_S,
    noise: Annotated[float, typer.Option("--noise", help="lidar range noise sigma, metres")] = LIDAR_NOISE_M,
    dropout: Annotated[float, typer.Option("--dropout", help="share of beams reading 0, NaN or inf")] = LIDAR_DROPOUT,
    blind: Annotated[str, typer.Option("--blind", help="blind this sector for 1 s per run")] = "",
    latency: Annotated[int, typer.Option("--latency", help="lidar latency, in scans")] = 0,
    out_dir: Annotated[Path, typer.Option("--out", help="campaign.json and the failing rooms")] = Path(
        "reports/campaign"
    ),
    plots: Annotated[
        Literal["none", "failed", "all"], typer.Option("--plots", help="plot none | failed | all rooms")
    ] = "none",
    executor: Annotated[
        str, typer.Option("--executor", help="'local' (a process pool) or tcp://SCHEDULER:8786 (Dask)")
    ] = "local",
    as_json: Annotated[bool, typer.Option("--json", help="machine-readable output on stdout")] = False,
) -> None:
    """Seeded random rooms for each target (--impl, or python, c and rust), under the given
    faults; failing rooms are saved as world files with the command that replays them.
    Exit 0, 1 on any collision or disagreement between targets, 2 on bad input.
    `wallspec sim --campaign N ...` is an alias of `wallspec campaign --rooms N ...`."""
    count, option = (rooms, "--rooms") if rooms_alias is None else (rooms_alias, ALIAS)
    if spec_opt is not None and spec != DEFAULT_SPEC_PATH and spec_opt != spec:
        refuse(f"two specs given: {spec} and --spec {spec_opt}", "give the spec once, as SPEC")
    model = load_or_exit(spec_opt or spec)
    for bad, what, fix in (
        (count < 1, f"{option} {count}: a campaign needs rooms", "use a number of rooms >= 1"),
        (count > MAX_ROOMS, f"{option} {count}: at most {MAX_ROOMS} rooms",
         "run several campaigns, each from its own --seed"),
        (not (math.isfinite(max_time) and max_time > 0), f"--max-time {max_time}", "use a positive number of seconds"),
        (seed < 0, f"--seed {seed}", "use a whole number >= 0"),
        (run_all and impl is not None, "--all runs every implementation", "drop --impl, or --all"),
    ):
        if bad:
            refuse(what, fix)
    faults = faults_or_exit(model, noise, dropout, blind, latency)
    campaign_out_or_exit(out_dir)
    from wallspec.sim.executor import open_executor

    with open_executor(executor) as pool:
        run_campaign_command(model, count, seed, impl, faults, max_time, out_dir, plots, pool, as_json)


def run_campaign_command(
    model: Spec,
    count: int,
    seed: int,
    impl: str | None,
    faults: Faults,
    max_time: float,
    out_dir: Path,
    plots: Plots,
    executor: Executor,
    as_json: bool = False,
) -> None:
    from wallspec.sim.campaign import run_campaign
    from wallspec.spec.jsonable import finite

    from .common import emit, envelope, writes_or_exit

    impls = (impl,) if impl else ("python", "c", "rust")
    with progress_bar("campaign", "{task.completed}/{task.total} runs", quiet=as_json) as bar:
        task = bar.add_task("campaign", total=count * len(impls))
        with building(), writes_or_exit(out_dir):
            result = run_campaign(
                model.path,
                impls,
                count,
                seed,
                faults,
                executor=executor,
                max_time_s=max_time,
                out_dir=out_dir,
                progress=lambda done, _total: bar.update(task, completed=done),
                plots=plots,
            )
    ok = result["identical_actions"] and all(t["collisions"] == 0 for t in result["targets"].values())
    if as_json:
        emit(envelope(model, **{k: v for k, v in finite(result).items() if k not in ("spec", "spec_sha256")}))
        raise typer.Exit(0 if ok else 1)
    grid = Table(title=f"campaign: {count} rooms from seed {seed}, {_faults_text(faults)}")
    columns = ("target", "strict laps of all rooms", "of lappable rooms", "paper lap rate", "collisions",
               "guard fired", "mean lap time s", "failures in lappable rooms (its own)", "in the others")
    for column in columns:
        grid.add_column(column)
    for name, t in result["targets"].items():
        survey = t["survey"]
        failed = [r for r in result["runs"] if r["impl"] == name and not r["lap_completed"]]
        modes = [
            ", ".join(f"{m} {n}" for m, n in sorted(Counter(r["mode"] for r in failed if r["lappable"] is own).items()))
            for own in (True, False)
        ]
        lappable = t["lappable_rooms"]
        grid.add_row(
            name,
            f"{100 * t['lap_rate']:.1f}%",
            f"{t['laps_in_lappable_rooms']}/{lappable}" + (f" = {t['lap_rate_of_lappable']:.1%}" if lappable else ""),
            f"{100 * survey['paper_laps'] / t['rooms']:.1f}%",
            str(t["collisions"]),
            guard_fired_text(t["guard_rooms"], t["guard_scans"]),
            "—" if t["mean_lap_time_s"] is None else f"{t['mean_lap_time_s']:.1f}",
            *modes,
        )
    out.print(grid)
    lappable = next(iter(result["targets"].values()))["lappable_rooms"]
    out.print(
        f"{lappable} of {count} rooms are lappable at the spec's follow distance (`wallspec world` draws one); "
        "a failure there is the controller's own",
        markup=False,
    )
    out.print(
        f"actions identical across targets: {'yes' if result['identical_actions'] else 'NO'}; "
        f"results and failing rooms in {out_dir}",
        markup=False,
    )
    raise typer.Exit(0 if ok else 1)


def guard_fired_text(rooms: list[int], scans: int) -> str:
    """How much a rule base leans on the collision guard: rooms (seeds) and scans it slowed."""
    if not rooms:
        return "never"
    shown = ", ".join(str(seed) for seed in rooms[:5]) + (", …" if len(rooms) > 5 else "")
    return f"{len(rooms)} room{'' if len(rooms) == 1 else 's'} ({shown}), {scans} scans"


def _faults_text(faults: Faults) -> str:
    text = f"noise {faults.noise_std_m:g} m, dropout {faults.dropout:g}"
    if faults.blind_sector:
        text += f", {faults.blind_sector} blinded 1 s"
    if faults.latency_scans:
        text += f", latency {faults.latency_scans} scan{'s' if faults.latency_scans > 1 else ''}"
    return text

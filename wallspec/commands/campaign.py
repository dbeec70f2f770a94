"""`wallspec sim --campaign N`: random rooms per target; the faults and the output checks."""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, cast

import typer
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

from wallspec.console import err, out
from wallspec.spec import Spec

from .common import refuse

if TYPE_CHECKING:
    from wallspec.sim.campaign import Faults, Plots


def faults_or_exit(model: Spec, noise: float, dropout: float, blind: str, latency: int) -> Faults:
    from wallspec.sim.campaign import Faults

    try:
        faults = Faults(noise_std_m=noise, dropout=dropout, blind_sector=blind or None, latency_scans=latency)
    except ValueError as e:
        what, _, fix = str(e).partition(": use ")
        refuse(f"--{what}", f"use {fix}" if fix else "see `wallspec sim --help`")
    sensors = [s.name for s in model.sensors]
    if blind and blind not in sensors:
        refuse(f"--blind: no sector '{blind}'", f"use one of {', '.join(sensors)}")
    return faults


def executor_or_exit(address: str) -> str | None:
    """The --executor value: None for the local pool, or a Dask scheduler address."""
    from wallspec.sim.executor import parse_address

    try:
        return parse_address(address)
    except ValueError as e:
        what, _, fix = str(e).partition(" — ")
        refuse(what, fix)


def campaign_out_or_exit(out_dir: Path) -> None:
    """Refuse an output the campaign could not write, before any room runs."""
    where = f"--out {out_dir}"
    if out_dir.exists() and not out_dir.is_dir():
        refuse("exists and is not a directory", "choose a new directory, or an earlier campaign's", file=where)
    if out_dir.is_dir() and any(out_dir.iterdir()) and not (out_dir / "campaign.json").is_file():
        refuse("holds files but no campaign.json: it is not a campaign's output",
               "choose a new directory, or an earlier campaign's", file=where)
    parent = out_dir.absolute().parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir() or not os.access(parent, os.W_OK | os.X_OK):
        refuse(f"cannot write into {parent}", "choose a directory you can write to", file=where)


def run_campaign_command(
    model: Spec,
    count: int,
    seed: int,
    impl: str | None,
    faults: Faults,
    max_time: float,
    out_dir: Path,
    plots: str,
    executor: str | None,
) -> None:
    from wallspec.sim.campaign import run_campaign
    from wallspec.verify.targets import BuildError

    from .common import writes_or_exit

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
            with writes_or_exit(out_dir):
                result = run_campaign(
                    model.path,
                    impls,
                    count,
                    seed,
                    faults,
                    max_time_s=max_time,
                    out_dir=out_dir,
                    progress=lambda done, _total: bar.update(task, completed=done),
                    plots=cast("Plots", plots),
                    executor=executor,
                )
        except BuildError as e:
            refuse(f"cannot build a generated target: {e}", "see the build output above")
        except OSError as e:  # no scheduler answers at --executor
            what, _, fix = str(e).partition(" — ")
            refuse(what, fix or "check the address")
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
        f"results and failing rooms in {out_dir}",
        markup=False,
    )
    ok = result["identical_actions"] and all(t["collisions"] == 0 for t in result["targets"].values())
    raise typer.Exit(0 if ok else 1)

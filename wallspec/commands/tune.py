"""`wallspec tune`: search for a better rule base; only proved candidates are simulated."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from wallspec.console import err, out

from .common import SpecArg, load_or_exit, out_dir_or_exit, refuse

NO_GAIN = 3  # the exit status when no candidate beat the spec


def tune(
    spec: SpecArg,
    out_dir: Annotated[Path, typer.Option("--out", help="history.jsonl, best.yaml, result.json, review, plot")],
    rooms: Annotated[int, typer.Option("--rooms", help="training rooms")] = 50,
    holdout_rooms: Annotated[int, typer.Option("--holdout-rooms", help="held-out rooms (another seed)")] = 200,
    seed: Annotated[int, typer.Option("--seed", help="seed of the training rooms and of the search")] = 0,
    holdout_seed: Annotated[int | None, typer.Option("--holdout-seed", help="default: seed + 1000000")] = None,
    budget: Annotated[int | None, typer.Option("--budget", help="candidates to evaluate")] = None,
    time_s: Annotated[float | None, typer.Option("--time", help="seconds to search")] = None,
    executor: Annotated[
        str, typer.Option("--executor", help="'local' (all cores) or a Dask scheduler, tcp://HOST:8786")
    ] = "local",
    resume: Annotated[bool, typer.Option("--resume", help="go on with the tune in --out")] = False,
    max_time: Annotated[float, typer.Option("--max-time", help="simulated seconds per room")] = 600.0,
    method: Annotated[str, typer.Option("--method", help="local (default) or random search")] = "local",
    setting: Annotated[
        list[str] | None,
        typer.Option(
            "--setting",
            help="a fault setting every candidate is scored in, repeatable: none, or "
            "noise=SIGMA_M,dropout=SHARE,latency=SCANS,blind=SECTOR (default: none and noise=0.02,dropout=0.05)",
        ),
    ] = None,
) -> None:
    """Search Table 1, the tie-breaks and the spec's `tunable:` parameters for a rule base
    better in every fault setting on seeded rooms; every simulated candidate passed every
    proof. Exit 0 with a best.yaml, 3 when nothing beat SPEC (no best.yaml), 2 on bad input."""
    from wallspec.sim.campaign import Faults
    from wallspec.sim.executor import open_executor
    from wallspec.tune.evaluate import DEFAULT_SETTINGS
    from wallspec.tune.run import Settings
    from wallspec.tune.run import tune as run_tune

    problems = [
        (budget is None and time_s is None, "no budget", "give --budget N (candidates) or --time SECONDS"),
        (budget is not None and time_s is not None, "--budget and --time exclude each other", "give one"),
        (budget is not None and budget < 1, f"--budget {budget}", "use at least 1"),
        (time_s is not None and not time_s > 0, f"--time {time_s}", "use a positive number of seconds"),
        (not max_time > 0, f"--max-time {max_time}", "use a positive number of seconds"),
        (method not in ("local", "random"), f"--method {method}", "use local or random"),
        (rooms < 1 or holdout_rooms < 0, f"--rooms {rooms} / --holdout-rooms {holdout_rooms}", "use >= 1 and >= 0"),
    ]
    for bad, what, fix in problems:
        if bad:
            refuse(what, fix)
    faults = tuple(Faults.parse(text) for text in setting) if setting else DEFAULT_SETTINGS
    out_dir_or_exit(out_dir, swapped=False)  # history.jsonl and the rest are written into it as the tune goes
    model = load_or_exit(spec)
    settings = Settings(
        spec=model.path,
        rooms=rooms,
        holdout_rooms=holdout_rooms,
        seed=seed,
        holdout_seed=seed + 1_000_000 if holdout_seed is None else holdout_seed,
        max_time_s=max_time,
        method="random" if method == "random" else "local",
        faults=faults,
    )
    try:
        settings.validate()  # before any worker starts
        settings.check_sectors(model)
        with open_executor(executor) as pool:
            err.print(f"tune: {pool.description}", markup=False)
            result = run_tune(
                spec,
                out_dir,
                settings,
                pool,
                budget=budget,
                time_s=time_s,
                resume=resume,
                log=lambda line: err.print(line, markup=False),
            )
    except OSError as e:  # e.g. the disk filled up: the history written so far stays resumable
        refuse(f"cannot write {e.filename or out_dir} ({e.strerror or e})",
               "free space or fix the permissions, then add --resume", file=f"--out {out_dir}")
    c = result["candidates"]
    out.print(
        f"tune: {c['evaluated']} candidates evaluated, {c['rejected']} rejected by a proof, "
        f"{c['stopped_early']} stopped early, {c['reused_share']:.0%} of room runs reused",
        markup=False,
    )
    for part in ("train", "holdout"):
        if part in result:
            p, b = result[part]["paper"], result[part]["best"]
            out.print(f"{part}: worst-setting laps, spec {p['laps']}/{p['rooms']}, best {b['laps']}/{b['rooms']}"
                      + "".join(f"; {sp['label']}: spec {sp['laps']} ({sp['laps_in_lappable_rooms']} of the "
                                f"{sp['lappable_rooms']} lappable), best {sb['laps']} ({sb['laps_in_lappable_rooms']})"
                                for sp, sb in zip(p["settings"], b["settings"], strict=True)),
                      markup=False)
    if not result["gain"]:
        p = result["train"]["paper"]
        err.print(
            f"tune: no gain — no candidate beat {spec} in every setting beyond the minimum differences "
            f"(worst-setting laps {p['laps']}/{p['rooms']}); the spec is unchanged and no best.yaml was written",
            markup=False,
        )
        raise typer.Exit(NO_GAIN)
    out.print(f"best: {result['best']}", markup=False)

"""`wallspec review OLD NEW`: run both specs on the same worlds and say whether the edit made
the robot better or worse, where, and how sure that is. Exit 0 no regression, 1 a regression,
2 bad input, 3 not exercised: some changed entry took effect in no run, so the review cannot judge it."""

from __future__ import annotations

import json
import math
import tempfile
from pathlib import Path
from typing import Annotated

import typer

from wallspec.codegen.build import cache_dir
from wallspec.console import out, progress_bar
from wallspec.sim.robot import LIDAR_DROPOUT, LIDAR_NOISE_M, MAX_LAP_TIME_S
from wallspec.spec.project import generated_dir

from .campaign import faults_or_exit
from .common import Impl, building, emit, envelope, load_or_exit, refuse, wellformed_or_exit, writes_or_exit
from .sim import world_or_exit

EXIT_STATUS = {"worse": 1, "not exercised": 3}  # any other verdict exits 0; 2 is bad input


def review(
    old: Annotated[str, typer.Argument(help="the spec before the edit: a file or REV:PATH from git")],
    new: Annotated[str, typer.Argument(help="the spec after the edit: a file or REV:PATH from git")],
    rooms: Annotated[int, typer.Option("--rooms", help="seeded random rooms")] = 200,
    seed: Annotated[int, typer.Option("--seed", help="first room seed, and the built-in worlds' seed")] = 0,
    worlds: Annotated[str, typer.Option("--worlds", help="A,B (built-in names or world files) or all")] = "all",
    noise: Annotated[float, typer.Option("--noise", help="lidar range noise sigma, metres")] = LIDAR_NOISE_M,
    dropout: Annotated[float, typer.Option("--dropout", help="share of beams reading 0, NaN or inf")] = LIDAR_DROPOUT,
    blind: Annotated[str, typer.Option("--blind", help="blind this sector for 1 s per run")] = "",
    latency: Annotated[int, typer.Option("--latency", help="lidar latency, in scans")] = 0,
    max_time: Annotated[float, typer.Option("--max-time", help="simulated seconds per run")] = MAX_LAP_TIME_S,
    impl: Annotated[Impl, typer.Option("--impl", help="the one implementation to run")] = "c",
    out_dir: Annotated[Path, typer.Option("--out", help="where the review files go")] = Path("reports/review"),
    follower: Annotated[
        bool, typer.Option("--follower", help="also run the built-in wall follower in every world, as a baseline")
    ] = False,
    executor: Annotated[
        str, typer.Option("--executor", help="'local' (a process pool) or tcp://SCHEDULER:8786 (Dask)")
    ] = "local",
    as_json: Annotated[bool, typer.Option("--json", help="print review.json on stdout")] = False,
) -> None:
    """Review a rule edit by what it does: semantic diff, rule grid with firing counts, paired
    lap outcome with McNemar's test, why each failed run failed, the flipped worlds.
    Exit 0 no regression, 1 a regression, 2 bad input, 3 a changed entry that no run
    exercised (the review cannot judge the edit)."""
    from wallspec.review.collect import collect
    from wallspec.review.render import verdict_line, write
    from wallspec.review.source import spec_file
    from wallspec.sim.executor import open_executor
    from wallspec.sim.jobs import Place, place_of
    from wallspec.sim.world import builtin_world_names

    from .common import out_dir_or_exit

    for bad, what, fix in (
        (rooms < 0, f"--rooms {rooms}", "use a number of rooms >= 0"),
        (seed < 0, f"--seed {seed}", "use a whole number >= 0"),
        (not (math.isfinite(max_time) and max_time > 0), f"--max-time {max_time}", "use a positive number of seconds"),
        (impl == "follower", "--impl follower: the built-in follower is no implementation of a spec",
         "give --impl reference, python, c or rust, and --follower to run the follower beside them"),
    ):
        if bad:
            refuse(what, fix)
    out_dir_or_exit(out_dir)
    with tempfile.TemporaryDirectory(prefix="wallspec-review-") as scratch:
        paths = [spec_file(arg, Path(scratch) / side) for arg, side in ((old, "old"), (new, "new"))]
        specs = (load_or_exit(paths[0]), load_or_exit(paths[1]))
        wellformed_or_exit(specs)
        faults = faults_or_exit(specs[1], noise, dropout, blind, latency)
        names = (
            builtin_world_names()
            if worlds.strip() == "all"
            else tuple(w.strip() for w in worlds.split(",") if w.strip())
        )
        for name in names:
            world_or_exit(name, "--worlds")
        places = [place_of(n) for n in names] + [Place(room=seed + i) for i in range(rooms)]
        seeds = [seed] * len(names) + [seed + i for i in range(rooms)]
        if not places:
            refuse("no worlds to run", "give --worlds or --rooms N")
        with (
            open_executor(executor) as pool,
            progress_bar("review", "{task.completed}/{task.total} worlds x 2 specs", quiet=as_json) as bar,
        ):
            task = bar.add_task("review", total=len(places))
            with building(impl):
                result = collect(
                    specs,
                    (old, new),
                    places,
                    seeds,
                    impl=impl,
                    faults=faults,
                    max_time_s=max_time,
                    out_dir=out_dir,
                    generated=generated_dir(specs[1].path),  # NEW's project's
                    build=cache_dir(specs[1].path),
                    executor=pool,
                    progress=lambda done, _total: bar.update(task, completed=done),
                    follower=follower,
                )
            with writes_or_exit(out_dir):
                written = write(result, out_dir)
    if as_json:
        data = json.loads(written[2].read_text(encoding="utf-8"))
        emit(envelope(specs[1], old_spec=specs[0].path, old_spec_sha256=specs[0].sha256, **data))
    else:
        out.print(verdict_line(result), markup=False, soft_wrap=True)
        out.print(f"wrote {', '.join(str(p) for p in written)}", markup=False, soft_wrap=True)
    raise typer.Exit(EXIT_STATUS.get(result.data["verdict"], 0))

"""Specs against the ceiling and the built-in follower on held-out rooms (docs/laps.md).

    .venv/bin/python tests/bench/heldout.py spec/wall_following.yaml spec/current_only.yaml \
        spec/tuned.yaml spec/tuned_five_sector.yaml --rooms 200 --seed 1000000 --max-time 600 \
        --out reports/heldout

Each spec runs the same seeded rooms (C target) noise-free and with sigma = 2 cm noise and
5 % dropouts, and so does the built-in wall follower (sim.follower) with the first spec's
follow distance and limits. Per setting, the ceiling first: the rooms the oracle (sim.oracle)
calls lappable at the first spec's follow distance, with the motion law and strictly. Then per
follower and spec: the strict lap (one net circuit of the followed wall, >= 90 % of the outer
wall passed, 0 collisions: the tune's score) of all rooms and of the lappable ones, the
paper-rule lap (back at the start), rooms with a collision, mean time of the strict laps, mean
repeated path, mean wall coverage, the lowest coverage of a counted lap, and the failure
classes (sim.survey) in lappable rooms.
The campaigns go to OUT/<spec>-<setting>/campaign.json, the table to OUT/heldout.md.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from collections import Counter
from pathlib import Path
from typing import Any

from rich.progress import Progress, TaskID

from wallspec.sim.campaign import Faults, run_campaign
from wallspec.sim.controllers import follow_distance
from wallspec.sim.executor import LocalExecutor
from wallspec.sim.follower import IMPL as FOLLOWER
from wallspec.spec import load

SETTINGS = {"noise-free": Faults(0.0, 0.0), "σ = 2 cm, 5 % dropouts": Faults(0.02, 0.05)}  # noqa: RUF001


def row(runs: list[dict[str, Any]]) -> dict[str, Any]:
    n = len(runs)
    strict = [r for r in runs if r["lap_completed"] and r["collisions"] == 0]
    times = [r["lap_time_s"] for r in strict if r["lap_time_s"] is not None]
    return {
        "rooms": n,
        "lappable_rooms": sum(r["lappable"] for r in runs),
        "strictly_lappable_rooms": sum(r["lappable_strict"] for r in runs),
        "paper_rule_laps": sum(r["paper_lap_completed"] for r in runs),
        "strict_laps": len(strict),
        "strict_laps_in_lappable_rooms": sum(r["lappable"] for r in strict),
        "lowest_lap_coverage": min((r["lap_coverage"] for r in strict), default=None),
        "lappable_failures": dict(
            Counter(r["mode"] for r in runs if r["lappable"] and r["mode"] != "lap").most_common()
        ),
        "collision_rooms": sum(r["collisions"] > 0 for r in runs),
        "mean_lap_time_s": statistics.fmean(times) if times else None,
        "mean_repeated_path": statistics.fmean(r["repeated_path"] for r in runs) if runs else None,
        "mean_wall_coverage": statistics.fmean(r["wall_coverage"] for r in runs) if runs else None,
        "failures": dict(Counter(r["mode"] for r in runs if r["mode"] != "lap").most_common()),
    }


def markdown(results: dict[str, dict[str, dict[str, Any]]], rooms: int, seed: int, distance: str) -> str:
    lines = [
        f"Held-out rooms: {rooms} from seed {seed} (C target; the follower in Python).",
        "",
        "| row | faults | strict laps of all rooms | of the lappable rooms | lap by the paper's rule "
        "| rooms with a collision | mean strict lap time | mean repeated path | mean wall coverage "
        "| lowest coverage of a lap | failures in lappable rooms | failures in the others |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    first = next(iter(results.values()))
    for setting, r in first.items():
        n = r["rooms"]
        lines.append(
            f"| ceiling at {distance} (oracle: with the motion law; strictly) | {setting} | "
            f"{r['lappable_rooms']}/{n}; {r['strictly_lappable_rooms']}/{n} | | | | | | | | | |"
        )
    for name, by_setting in results.items():
        for setting, r in by_setting.items():
            n, m = r["rooms"], r["lappable_rooms"]
            time = "—" if r["mean_lap_time_s"] is None else f"{r['mean_lap_time_s']:.1f} s"
            low = "—" if r["lowest_lap_coverage"] is None else f"{r['lowest_lap_coverage']:.3f}"
            others = {k: v - r["lappable_failures"].get(k, 0) for k, v in r["failures"].items()}
            lines.append(
                f"| {name} | {setting} | {r['strict_laps']}/{n} = {r['strict_laps'] / n:.1%} "
                f"| {r['strict_laps_in_lappable_rooms']}/{m} = {r['strict_laps_in_lappable_rooms'] / max(m, 1):.1%} "
                f"| {r['paper_rule_laps'] / n:.1%} | {r['collision_rooms']} | {time} "
                f"| {r['mean_repeated_path']:.3f} | {r['mean_wall_coverage']:.3f} | {low} "
                f"| {', '.join(f'{mode} {k}' for mode, k in r['lappable_failures'].items()) or '—'} "
                f"| {', '.join(f'{mode} {k}' for mode, k in others.items() if k) or '—'} |"
            )
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("specs", nargs="+", type=Path)
    parser.add_argument("--rooms", type=int, default=200)
    parser.add_argument("--seed", type=int, default=1_000_000)
    parser.add_argument("--max-time", type=float, default=600.0)
    parser.add_argument("--out", type=Path, default=Path("reports/heldout"))
    args = parser.parse_args(argv)
    results: dict[str, dict[str, dict[str, Any]]] = {}
    # The follower runs with the first spec's follow distance and limits, beside the specs.
    runs = [(args.specs[0], FOLLOWER, f"the built-in follower ({FOLLOWER})"), *((p, "c", f"`{p}`") for p in args.specs)]
    with Progress() as progress, LocalExecutor() as pool:
        for spec, impl, name in runs:
            for setting, faults in SETTINGS.items():
                task = progress.add_task(f"{name}, {setting}", total=args.rooms)

                def advance(done: int, total: int, task: TaskID = task) -> None:
                    progress.update(task, completed=done, total=total)

                stem = FOLLOWER if impl == FOLLOWER else spec.stem
                folder = args.out / f"{stem}-{'clean' if faults.noise_std_m == 0 else 'noisy'}"
                campaign = run_campaign(
                    str(spec), (impl,), args.rooms, args.seed, faults, executor=pool, max_time_s=args.max_time,
                    out_dir=folder, progress=advance,
                )
                results.setdefault(name, {})[setting] = row(campaign["runs"])
    distance = f"{follow_distance(load(str(args.specs[0]))):g} m"
    table = markdown(results, args.rooms, args.seed, distance)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "heldout.md").write_text(table, encoding="utf-8")
    (args.out / "heldout.json").write_text(json.dumps(results, indent=2) + "\n", encoding="utf-8")
    sys.stdout.write(table)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

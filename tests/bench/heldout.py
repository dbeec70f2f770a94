"""Paper spec against tuned specs on held-out rooms: the table in docs/tuning.md, "What the
search found".

    .venv/bin/python tests/bench/heldout.py spec/wall_following.yaml spec/tuned.yaml \
        --rooms 200 --seed 1000000 --max-time 600 --out reports/heldout

Each spec runs the same seeded rooms (C target) noise-free and with sigma = 2 cm noise and
5 % dropouts. Per spec and setting: the paper-rule lap (back at the start), the strict lap
(once round the wall that is followed, >= 90 % of the outer wall passed, 0 collisions: the
tune's score), rooms with a collision, mean time of the strict laps, mean repeated path, mean
wall coverage, and the failure classes (sim.survey).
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

SETTINGS = {"noise-free": Faults(0.0, 0.0), "σ = 2 cm, 5 % dropouts": Faults(0.02, 0.05)}  # noqa: RUF001


def row(runs: list[dict[str, Any]]) -> dict[str, Any]:
    n = len(runs)
    strict = [r for r in runs if r["lap_completed"] and r["collisions"] == 0]
    times = [r["lap_time_s"] for r in strict if r["lap_time_s"] is not None]
    return {
        "rooms": n,
        "paper_rule_laps": sum(r["paper_lap_completed"] for r in runs),
        "strict_laps": len(strict),
        "collision_rooms": sum(r["collisions"] > 0 for r in runs),
        "mean_lap_time_s": statistics.fmean(times) if times else None,
        "mean_repeated_path": statistics.fmean(r["repeated_path"] for r in runs) if runs else None,
        "mean_wall_coverage": statistics.fmean(r["wall_coverage"] for r in runs) if runs else None,
        "failures": dict(Counter(r["mode"] for r in runs if r["mode"] != "lap").most_common()),
    }


def markdown(results: dict[str, dict[str, dict[str, Any]]], rooms: int, seed: int) -> str:
    lines = [
        f"Held-out rooms: {rooms} from seed {seed} (C target).",
        "",
        "| spec | faults | strict lap, ≥ 90 % wall, 0 collisions | lap by the paper's rule | rooms with a collision "
        "| mean strict lap time | mean repeated path | mean wall coverage | failures |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for spec, by_setting in results.items():
        for setting, r in by_setting.items():
            n = r["rooms"]
            time = "—" if r["mean_lap_time_s"] is None else f"{r['mean_lap_time_s']:.1f} s"
            lines.append(
                f"| `{spec}` | {setting} | {r['strict_laps']}/{n} = {r['strict_laps'] / n:.1%} "
                f"| {r['paper_rule_laps'] / n:.1%} | {r['collision_rooms']} | {time} "
                f"| {r['mean_repeated_path']:.3f} | {r['mean_wall_coverage']:.3f} "
                f"| {', '.join(f'{mode} {n}' for mode, n in r['failures'].items())} |"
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
    with Progress() as progress:
        for spec in args.specs:
            for setting, faults in SETTINGS.items():
                task = progress.add_task(f"{spec.name}, {setting}", total=args.rooms)

                def advance(done: int, total: int, task: TaskID = task) -> None:
                    progress.update(task, completed=done, total=total)

                folder = args.out / f"{spec.stem}-{'clean' if faults.noise_std_m == 0 else 'noisy'}"
                campaign = run_campaign(
                    str(spec), ("c",), args.rooms, args.seed, faults, max_time_s=args.max_time, out_dir=folder,
                    progress=advance,
                )
                results.setdefault(str(spec), {})[setting] = row(campaign["runs"])
    table = markdown(results, args.rooms, args.seed)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "heldout.md").write_text(table, encoding="utf-8")
    (args.out / "heldout.json").write_text(json.dumps(results, indent=2) + "\n", encoding="utf-8")
    sys.stdout.write(table)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

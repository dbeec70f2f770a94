"""The ceiling over random rooms: how many the oracle (sim.oracle) calls lappable, strictly and
with the motion law, at several follow distances, and why the others are not (docs/laps.md).

    .venv/bin/python tests/bench/ceiling.py --rooms 200 --seed 1000000 --distances 0.7,0.5,0.4,0.3

Per distance: rooms lappable strictly and with the motion law, and the rooms the ideal path
leaves a stretch of outer wall uncovered in, by cause (a room counts once per cause). The
coverage reach is the paper spec's (its threshold + 0.3 m + the wall's half-thickness).
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter
from pathlib import Path

from rich.console import Console
from rich.progress import track

from wallspec.sim.controllers import robot_from_spec
from wallspec.sim.oracle import CAUSES, lappability
from wallspec.sim.rooms import random_room
from wallspec.sim.run import coverage_reach
from wallspec.spec import load


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rooms", type=int, default=200)
    parser.add_argument("--seed", type=int, default=1_000_000)
    parser.add_argument("--distances", default="0.7,0.5,0.4,0.3")
    parser.add_argument("--spec", type=Path, default=Path("spec/wall_following.yaml"))
    args = parser.parse_args(argv)
    robot = robot_from_spec(load(args.spec))
    reach = coverage_reach(robot)
    distances = [float(d) for d in args.distances.split(",")]
    rooms = [random_room(args.seed + i) for i in range(args.rooms)]
    lines = [
        f"{args.rooms} rooms from seed {args.seed}; rooms with uncovered wall, by cause (strict / motion law)",
        "",
        "| d | lappable strictly | with the motion law | " + " | ".join(CAUSES) + " |",
        "| --- | --- | --- | " + " | ".join("---" for _ in CAUSES) + " |",
    ]
    for d in distances:
        strict = motion = 0
        causes: dict[str, Counter[str]] = {"strict": Counter(), "motion": Counter()}
        for room in track(rooms, description=f"d = {d:g} m", console=Console(stderr=True)):
            lap = lappability(room, d, reach, robot_radius_m=robot.radius_m)
            strict += lap.strict.laps
            motion += lap.motion.laps
            for kind, path in (("strict", lap.strict), ("motion", lap.motion)):
                if not path.laps:
                    causes[kind].update(set(path.causes()))
        cells = " | ".join(f"{causes['strict'][c]} / {causes['motion'][c]}" for c in CAUSES)
        lines.append(f"| {d:g} m | {strict}/{args.rooms} | {motion}/{args.rooms} | {cells} |")
    sys.stdout.write("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

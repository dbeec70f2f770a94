"""The sensing-geometry sweep behind the sector angles in spec/wall_following.yaml.

The paper gives no sector angles, so they are chosen by measurement: every combination of
side sectors and front half-width below runs the same seeded random rooms (C target, wall
keeping on, Tables 1-3 unchanged), and the table ranks them by the built-in worlds lapped, then
rooms with collisions, then the honest lap rate (`lap_completed`: once round the outer wall,
>= 90 % of it).

    .venv/bin/python tests/bench/sweep_sensing.py --rooms 40 --seed 0

prints a Markdown table (docs/simulation.md's) and writes build/sweep_sensing.json.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from ruamel.yaml import YAML

from wallspec.sim.campaign import Faults, run_campaign
from wallspec.sim.controllers import controller, robot_from_spec
from wallspec.sim.executor import LocalExecutor
from wallspec.sim.run import simulate
from wallspec.sim.world import builtin_world, builtin_world_names
from wallspec.spec import load

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "spec" / "wall_following.yaml"
FRONT_HALF = (20, 25, 30, 45)  # front sector +-, degrees
SIDE_ENDS = (180, 150, 120)  # the left sector runs from the front's edge to here; right mirrors it
GAIN_BEARING = (0.5, 1.0)  # motion.gain_bearing, rad/s per rad: the sectors decide which return it sees


def variant(side: tuple[int, int], front: int, gain: float, folder: Path) -> Path:
    """The paper spec with these sector angles and bearing gain (everything else, comments
    included, kept). The sectors stay disjoint, as `wallspec check` proves they must."""
    yaml = YAML(typ="rt")
    data = yaml.load(PAPER.read_text(encoding="utf-8"))
    angles = {"front": (-front, front), "left": side, "right": (-side[1], -side[0])}
    for sensor in data["sensing"]["sensors"]:
        sensor["from_deg"], sensor["to_deg"] = angles[sensor["name"]]
    data["motion"]["gain_bearing"] = gain
    path = folder / f"sides_{side[0]}_{side[1]}_front_{front}_gain_{gain:g}.yaml"
    with path.open("w", encoding="utf-8") as f:
        yaml.dump(data, f)
    return path


def builtin_laps(spec_path: Path, max_time_s: float) -> list[str]:
    """The built-in worlds this geometry laps honestly (C, seed 0, no lidar faults)."""
    spec = load(spec_path)
    robot = robot_from_spec(spec)
    quiet = Faults(noise_std_m=0.0, dropout=0.0).config(0)
    lapped = []
    for name in builtin_world_names():
        ctl = controller("c", spec, build=ROOT / "build" / "sweep")
        r = simulate(builtin_world(name), robot, ctl, impl="c", seed=0, max_time_s=max_time_s, config=quiet)
        if r.lap_completed:
            lapped.append(name)
    return lapped


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rooms", type=int, default=40)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--max-time", type=float, default=900.0)
    args = parser.parse_args(argv)
    rows: list[dict[str, Any]] = []
    with tempfile.TemporaryDirectory(prefix="wallspec-sweep-") as scratch, LocalExecutor() as pool:
        for end in SIDE_ENDS:
            for front in FRONT_HALF:
                for gain in GAIN_BEARING:
                    side = (front, end)
                    spec = variant(side, front, gain, Path(scratch))
                    start = time.monotonic()
                    result = run_campaign(
                        str(spec),
                        ("c",),
                        args.rooms,
                        args.seed,
                        Faults(noise_std_m=0.0, dropout=0.0),
                        executor=pool,
                        max_time_s=args.max_time,
                        build=ROOT / "build" / "sweep",
                    )
                    runs = result["runs"]
                    worlds = builtin_laps(spec, args.max_time)
                    honest = sum(r["lap_completed"] for r in runs)
                    row = {
                        "left_deg": list(side),
                        "front_half_deg": front,
                        "gain_bearing": gain,
                        "rooms": len(runs),
                        "honest_laps": honest,
                        "paper_laps": sum(r["paper_lap_completed"] for r in runs),
                        "collisions": sum(r["collisions"] for r in runs),
                        "rooms_with_collisions": sum(r["collisions"] > 0 for r in runs),
                        "builtin_laps": len(worlds),
                        "builtin_missed": sorted(set(builtin_world_names()) - set(worlds)),
                    }
                    rows.append(row)
                    print(f"{row} ({time.monotonic() - start:.0f} s)", file=sys.stderr, flush=True)
    rows.sort(key=lambda r: (-r["builtin_laps"], r["rooms_with_collisions"], -r["honest_laps"]))
    print(f"Sweep: {args.rooms} rooms from seed {args.seed}, C, no lidar faults, --max-time {args.max_time:g}\n")
    print("| left sector (right mirrored) | front | bearing gain | built-in worlds lapped | honest laps | "
          "paper-rule laps | rooms with collisions |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for r in rows:
        n = r["rooms"]
        print(
            f"| {r['left_deg'][0]}..{r['left_deg'][1]}° | ±{r['front_half_deg']}° | {r['gain_bearing']:g} | "
            f"{r['builtin_laps']}/5"
            + (f" (not {', '.join(r['builtin_missed'])})" if r["builtin_missed"] else "")
            + " | "
            f"{r['honest_laps']}/{n} ({100 * r['honest_laps'] / n:.0f} %) | "
            f"{r['paper_laps']}/{n} | {r['rooms_with_collisions']} |"
        )
    (ROOT / "build").mkdir(exist_ok=True)
    (ROOT / "build" / "sweep_sensing.json").write_text(json.dumps(rows, indent=2) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

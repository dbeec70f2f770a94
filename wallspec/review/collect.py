"""Gather a review: the semantic diff, the paired runs, the rule grid with firing counts,
the paired outcome and verdict, failure reasons, and the flipped worlds' figures."""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from wallspec.sim.campaign import Faults
from wallspec.sim.executor import Executor
from wallspec.sim.jobs import Place
from wallspec.sim.world import parse_world
from wallspec.spec import Spec
from wallspec.verify.diff import diff, render

from . import figures
from .cells import Cell, from_rows, grid
from .outcome import judged, not_exercised, paired, parameters_not_exercised, verdict
from .runs import run_pairs

MAX_FLIPS_SHOWN = 12


@dataclass
class Review:
    data: dict[str, Any]
    specs: tuple[Spec, Spec]
    labels: tuple[str, str]
    counts: tuple[Counter[Cell], Counter[Cell]]
    figures: dict[str, bytes] = field(default_factory=dict)  # file name -> PNG


def collect(
    specs: tuple[Spec, Spec],
    labels: tuple[str, str],
    places: list[Place],
    seeds: list[int],
    *,
    impl: str,
    faults: Faults,
    max_time_s: float,
    out_dir: Path,
    generated: Path,
    build: Path,
    executor: Executor,
    progress: Callable[[int, int], None] | None = None,
    follower: bool = False,
) -> Review:
    old, new = specs
    d = diff(old, new)
    changed: set[Cell] = {(c.k, c.k1, c.direction) for c in d.changes}
    records = run_pairs(
        specs,
        places,
        seeds,
        impl,
        faults,
        max_time_s,
        generated=generated,
        build=build,
        executor=executor,
        progress=progress,
        follower=follower,
    )
    counts: tuple[Counter[Cell], Counter[Cell]] = (Counter(), Counter())
    for r in records:
        counts[0].update(from_rows(r["old"]["cells"]))
        counts[1].update(from_rows(r["new"]["cells"]))
    outcome = paired(records)
    silent_cells = not_exercised(records, changed)
    silent_parameters = parameters_not_exercised(records, specs, d)
    word, reasons = judged(*verdict(outcome, d), d, silent_cells, silent_parameters)
    names = {a.code: a.name for a in new.actions} | {a.code: a.name for a in old.actions}
    review = Review({}, specs, labels, counts)
    flips: list[dict[str, Any]] = []
    for r in records:
        if not r["flipped"]:
            continue
        entry: dict[str, Any] = {
            "world": r["world"],
            "seed": r["seed"],
            "old": r["old"]["lap_completed"],
            "new": r["new"]["lap_completed"],
        }
        if len(flips) < MAX_FLIPS_SHOWN:
            safe = re.sub(r"[^A-Za-z0-9_-]", "_", Path(r["world"]).stem)  # a world file's label is its path
            if f"worlds/{safe}.yaml" in review.figures:  # two world files of one name
                safe = f"{safe}-{len(flips)}"
            world_file = f"worlds/{safe}.yaml"
            review.figures[world_file] = r["world_yaml"].encode()
            world = parse_world(r["world_yaml"], world_file)
            stem = f"flips/{safe}"
            title = (
                f"{r['world']}: OLD {'lap' if entry['old'] else 'no lap'}, NEW {'lap' if entry['new'] else 'no lap'}"
            )
            review.figures[f"{stem}_trajectories.png"] = figures.trajectories(world, r["traces"], specs, changed, title)
            review.figures[f"{stem}_signals.png"] = figures.signals(r["traces"], names, title)
            entry["figures"] = [f"{stem}_trajectories.png", f"{stem}_signals.png"]
            entry["replay"] = {
                side: faults.replay_command(
                    str(out_dir / f"specs/{side}.yaml"), str(out_dir / world_file), impl, r["seed"], max_time_s
                )
                for side in ("old", "new")
            }
        flips.append(entry)
    review.data = {
        "verdict": word,
        "reasons": reasons,
        "old": {"spec": labels[0], "sha256": old.sha256},
        "new": {"spec": labels[1], "sha256": new.sha256},
        "impl": impl,
        "faults": {
            "noise_std_m": faults.noise_std_m,
            "dropout": faults.dropout,
            "blind_sector": faults.blind_sector,
            "latency_scans": faults.latency_scans,
        },
        "max_time_s": max_time_s,
        "diff": d.as_json(),
        "diff_text": render(d, old, new),
        "outcome": outcome,
        "not_exercised": silent_cells,
        "not_exercised_parameters": silent_parameters,
        "grid": grid(old, new, counts[0], counts[1], changed),
        "flips": flips,
        "runs": [
            {
                "world": r["world"],
                "seed": r["seed"],
                "flipped": r["flipped"],
                "lappable": r["lappable"],
                "uncovered": r["uncovered"],
                "old": _slim(r["old"]),
                "new": _slim(r["new"]),
                **({"follower": r["follower"]} if "follower" in r else {}),
            }
            # Failures in lappable worlds first: they are the rule base's own.
            for r in sorted(records, key=lambda r: not r["lappable"])
        ],
    }
    return review


def _slim(side: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in side.items() if k != "cells"}

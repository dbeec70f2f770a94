"""Lap statistics over seeded random rooms (see :mod:`sim.rooms`), with a failure analysis;
:mod:`sim.campaign` runs the rooms.

A run that does not complete the strict lap is put in exactly one failure class:

* ``collision`` -- touched a wall;
* ``stuck`` -- the run ended as stuck (``RunResult.stuck_at_s``; :class:`sim.laps.StuckWatch`:
  no new ground and no progress round the outer wall for a minute): the robot circles an
  obstacle, or dithers in place, a 2-cycle of opposite turns (e.g. k = 8 -> tie-break turn,
  then k = 6 or 5 -> the opposite turn, in a pocket or a dead end; or k = 3 -> clockwise
  tie-break right, then k = 6 -> left when an object sits on the edge of the right sector);
* ``false-lap`` -- came back to the start with the start heading and one winding (the lap rule
  before the honest lap), but had not gone once round the outer wall: a shortcut loop that
  passes less than the coverage threshold of it, an out-and-back, or a loop round an obstacle;
* ``back-wrong-heading`` -- came back within 0.5 m of the start but never with the start
  heading and one winding (e.g. on a different loop through the start);
* ``never-back`` -- kept moving but its path never came back within 0.5 m of the start (it
  settled on a cycle that skips the start, typically after cutting an outer corner).
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from wallspec.sim.oracle import Lappability
from wallspec.sim.rooms import RoomInfo
from wallspec.sim.run import RunResult

FAILURE_MODES = ("collision", "stuck", "false-lap", "back-wrong-heading", "never-back")


@dataclass
class RoomRun:
    seed: int
    outline: str
    features: list[str]
    obstacles: list[str]
    start_side: str
    lap_completed: bool
    paper_lap_completed: bool
    mode: str  # "lap" or one of FAILURE_MODES
    collisions: int
    lap_time_s: float | None
    wall_coverage: float
    real_time_factor: float
    actions_sha256: str
    lap_coverage: float = 0.0
    repeated_path: float = 0.0  # share of the path driven over again (sim.laps.repeated_path)
    # The ceiling (sim.oracle) at the spec's follow distance: lappable with the motion law, and
    # strictly; metres of outer wall the ideal path leaves uncovered, by cause.
    lappable: bool = False
    lappable_strict: bool = False
    uncovered: dict[str, float] = field(default_factory=dict)
    uncovered_strict: dict[str, float] = field(default_factory=dict)
    guard_scans: int = 0  # scans whose forward speed the collision guard lowered
    stuck_at_s: float | None = None  # when the run ended as stuck (mode "stuck")
    extra: dict[str, Any] = field(default_factory=dict)


def classify_run(r: RunResult, *, radius_m: float = 0.5) -> str:
    if r.lap_completed:
        return "lap"
    if r.collisions:
        return "collision"
    if r.stuck_at_s is not None:
        return "stuck"
    xy = r.pose[:, :2]
    if r.return_index is not None:
        return "false-lap"
    d = np.hypot(*(xy - xy[0]).T)
    away = np.flatnonzero(d > 2.0)
    if len(away) and bool((d[away[0] :] <= radius_m).any()):
        return "back-wrong-heading"
    return "never-back"


def room_run(info: RoomInfo, r: RunResult, ceiling: Lappability) -> RoomRun:
    """The survey row of one random room's run, with the oracle's verdict on the room."""
    return RoomRun(
        seed=info.seed,
        outline=info.outline,
        features=list(info.features),
        obstacles=list(info.obstacles),
        start_side=info.start_side,
        lap_completed=r.lap_completed,
        paper_lap_completed=r.paper_lap_completed,
        mode=classify_run(r),
        collisions=r.collisions,
        lap_time_s=r.lap_time_s,
        wall_coverage=r.wall_coverage,
        real_time_factor=r.real_time_factor,
        actions_sha256=r.actions_sha256,
        lap_coverage=r.lap_coverage,
        repeated_path=r.repeated_path,
        lappable=ceiling.lappable,
        lappable_strict=ceiling.strict.laps,
        uncovered={k: round(v, 3) for k, v in sorted(ceiling.motion.causes().items())},
        uncovered_strict={k: round(v, 3) for k, v in sorted(ceiling.strict.causes().items())},
        guard_scans=r.guard_scans,
        stuck_at_s=r.stuck_at_s,
    )


def _rate(rows: list[RoomRun]) -> str:
    if not rows:
        return "-"
    laps = sum(r.lap_completed for r in rows)
    return f"{laps}/{len(rows)} = {laps / len(rows):.0%}"


def summarize(rows: Iterable[RoomRun]) -> dict[str, Any]:
    """Lap rate overall and per room feature, failure classes, median real-time factor."""
    rows = list(rows)
    groups: dict[str, list[RoomRun]] = {
        "all": rows,
        "lappable (the ceiling at the follow distance)": [r for r in rows if r.lappable],
        "not lappable": [r for r in rows if not r.lappable],
        "strictly lappable": [r for r in rows if r.lappable_strict],
        "rectangle": [r for r in rows if r.outline == "rectangle"],
        "l-shape": [r for r in rows if r.outline == "l-shape"],
        "irregular (non-orthogonal)": [r for r in rows if r.outline == "irregular"],
        "with notch": [r for r in rows if "notch" in r.features],
        "without notch": [r for r in rows if "notch" not in r.features],
        "with dead-end corridor": [r for r in rows if "corridor" in r.features],
        "without dead-end corridor": [r for r in rows if "corridor" not in r.features],
        "with alcove": [r for r in rows if "alcove" in r.features],
        "with near-wall obstacle": [r for r in rows if "near-wall" in r.obstacles],
        "with free obstacle": [r for r in rows if "free" in r.obstacles],
        "no obstacles": [r for r in rows if not r.obstacles],
        "no features, no obstacles": [r for r in rows if not r.features and not r.obstacles],
        "wall on the left (clockwise)": [r for r in rows if r.start_side == "left"],
        "wall on the right (counter-clockwise)": [r for r in rows if r.start_side == "right"],
    }
    rtf = [r.real_time_factor for r in rows if math.isfinite(r.real_time_factor)]
    return {
        "rooms": len(rows),
        "strict_laps": sum(r.lap_completed for r in rows),
        "lappable_rooms": sum(r.lappable for r in rows),
        "laps_in_lappable_rooms": sum(r.lap_completed and r.lappable for r in rows),
        "paper_laps": sum(r.paper_lap_completed for r in rows),
        "paper_only": sum(r.paper_lap_completed and not r.lap_completed for r in rows),
        "collisions": sum(r.collisions for r in rows),
        "modes": dict(Counter(r.mode for r in rows)),
        "lap_rate_by_group": {k: _rate(v) for k, v in groups.items()},
        "median_real_time_factor": float(np.median(rtf)) if rtf else math.nan,
    }

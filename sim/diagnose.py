"""Why a run failed: one reason, read from the run's own per-scan log, with the time it happened.

The reasons, tried in this order (the first that applies is the run's reason):

* ``collision`` -- the robot touched a wall; at the scan where the first contact was counted.
* ``incomplete_coverage`` -- the strict lap detector closed a lap, but the lap verdict
  (which also asks for wall coverage) is no; at the lap's time.
* ``spinning`` -- the robot turned in place in one sense for longer than :data:`SPIN_S`
  seconds; at the start of that turn.
* ``dithering`` -- for :data:`DITHER_WINDOW_S` seconds the robot stayed within
  :data:`DITHER_RADIUS_M` of one spot, alternating opposite turns (a short cycle of states
  such as k = 8 -> turn, k = 6 -> the opposite turn); at the start of that window.
* ``stuck`` -- neither of the two, but the run ended as stuck (:class:`sim.laps.StuckWatch`: no
  new ground and no progress round the outer wall for a minute, e.g. circling an obstacle);
  when it ended.
* ``wrong_heading`` -- after leaving the start by the strict leave distance it came back
  within the strict lap radius, but never with the start heading and one winding; at its
  first return.
* ``never_back`` -- it drove farther than the room's outer boundary is long and never came
  back within the strict lap radius; at the time the path passed one boundary length.
* ``timeout`` -- none of the above: the run ended (``--max-time``) before the robot had
  driven one boundary length; at the end of the run.

Only the log is read (time, pose, action, contacts): the lap verdict itself comes from the run.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from wallspec.sim.geometry import FloatArray, closed_edges
from wallspec.sim.laps import DEFAULT_CRITERIA, LapCriteria
from wallspec.sim.run import RunResult
from wallspec.sim.world import World

REASONS = (
    "collision",
    "incomplete_coverage",
    "spinning",
    "dithering",
    "stuck",
    "wrong_heading",
    "never_back",
    "timeout",
)
SPIN_S = 30.0  # at the paper's 0.3 rad/s, 1.4 turns on the spot
DITHER_WINDOW_S = 20.0
DITHER_RADIUS_M = 0.3
DITHER_MIN_REVERSALS = 4


@dataclass(frozen=True)
class Diagnosis:
    reason: str
    at_s: float
    detail: str

    def as_json(self) -> dict[str, Any]:
        return {"reason": self.reason, "at_s": round(self.at_s, 1), "detail": self.detail}


def _turn_sense(result: RunResult, motions: Mapping[int, tuple[float, float]]) -> np.ndarray[Any, Any]:
    """Per scan: +1 / -1 when the action turns in place counter-clockwise / clockwise, else 0."""
    sense = np.zeros(len(result.action), dtype=np.int64)
    for code, (v, omega) in motions.items():
        if v == 0.0 and omega != 0.0:
            sense[result.action == code] = 1 if omega > 0 else -1
    return sense


def _first_spin(sense: np.ndarray[Any, Any], scan_dt: float) -> int | None:
    """First scan of a run of one turn sense longer than SPIN_S."""
    need = math.floor(SPIN_S / scan_dt) + 1
    start, length = 0, 0
    for i, s in enumerate(sense.tolist()):
        if s != 0 and i > 0 and s == sense[i - 1]:
            length += 1
        else:
            start, length = i, 1 if s != 0 else 0
        if length >= need:
            return start
    return None


def _first_dither(xy: FloatArray, sense: np.ndarray[Any, Any], scan_dt: float) -> int | None:
    """First scan of a window in which the robot stays put while reversing its turn."""
    w = math.floor(DITHER_WINDOW_S / scan_dt)
    if len(xy) <= w:
        return None
    windows = np.lib.stride_tricks.sliding_window_view(xy, w, axis=0)  # (n - w + 1, 2, w)
    spread = np.hypot(windows[:, 0, :] - windows[:, 0, :1], windows[:, 1, :] - windows[:, 1, :1]).max(axis=1)
    turning = sense[sense != 0]
    index = np.flatnonzero(sense != 0)
    reversal = np.zeros(len(sense), dtype=np.int64)
    reversal[index[1:][np.diff(turning) != 0]] = 1
    reversals = np.convolve(reversal, np.ones(w, dtype=np.int64), mode="valid")
    hits = np.flatnonzero((spread < DITHER_RADIUS_M) & (reversals >= DITHER_MIN_REVERSALS))
    return int(hits[0]) if len(hits) else None


def _perimeter(world: World) -> float:
    e = closed_edges(world.boundary)
    return float(np.hypot(e[:, 2] - e[:, 0], e[:, 3] - e[:, 1]).sum())


def diagnose(
    result: RunResult,
    world: World,
    motions: Mapping[int, tuple[float, float]],
    criteria: LapCriteria = DEFAULT_CRITERIA,
) -> Diagnosis | None:
    """The reason a run has no lap (None when ``result.lap_completed``)."""
    if result.lap_completed:
        return None
    t = result.t
    end = float(t[-1]) if len(t) else 0.0
    scan_dt = float(t[1] - t[0]) if len(t) > 1 else 0.1
    if result.collisions:
        hit = np.flatnonzero(result.contacts > 0)
        at = float(t[hit[0]]) if len(hit) else end
        return Diagnosis("collision", at, f"{result.collisions} contact(s) with a wall")
    if result.lap_index is not None:
        return Diagnosis(
            "incomplete_coverage",
            float(t[result.lap_index]),
            f"back at the start, but only {100 * result.wall_coverage:.0f}% of the outer wall passed",
        )
    sense = _turn_sense(result, motions)
    xy = result.pose[:, :2]
    spin = _first_spin(sense, scan_dt)
    dither = _first_dither(xy, sense, scan_dt)
    if spin is not None and (dither is None or spin <= dither):
        return Diagnosis("spinning", float(t[spin]), f"turned in place for more than {SPIN_S:g} s")
    if dither is not None:
        return Diagnosis(
            "dithering",
            float(t[dither]),
            f"stayed within {DITHER_RADIUS_M:g} m for {DITHER_WINDOW_S:g} s, reversing its turn",
        )
    if result.stuck_at_s is not None:
        why = "no new ground and no progress round the outer wall: the run ended as stuck"
        return Diagnosis("stuck", result.stuck_at_s, why)
    d = np.hypot(*(xy - xy[0]).T) if len(xy) else np.zeros(0)
    away = np.flatnonzero(d > criteria.strict_leave_m)
    if len(away):
        back = away[0] + np.flatnonzero(d[away[0] :] <= criteria.strict_radius_m)
        if len(back):
            return Diagnosis(
                "wrong_heading", float(t[back[0]]), "back at the start, but not with its heading and one winding"
            )
    travelled = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))]) if len(xy) else np.zeros(0)
    perimeter = _perimeter(world)
    past = np.flatnonzero(travelled > perimeter)
    if len(past):
        return Diagnosis(
            "never_back", float(t[past[0]]), f"drove more than the {perimeter:.1f} m outer wall and never came back"
        )
    return Diagnosis("timeout", end, f"the run ended after {travelled[-1] if len(travelled) else 0:.1f} m")

"""Lap criteria and path metrics: pure functions over a sampled trajectory.

A trajectory is ``xy`` (n, 2) in metres, optionally ``heading`` (n,) in radians *unwrapped*
(continuous; ``np.unwrap`` a wrapped one) and ``t`` (n,) in seconds; sample 0 is the start.

* :func:`paper_lap_index` -- the paper's rule (section 4): the robot first gets farther than
  2 m from the start, then comes back within 1.5 m.  It is fooled by non-convex rooms: in a
  U-shaped room the far end of the other arm can be within 1.5 m of the start (through the
  wall) half-way round.
* :func:`strict_lap_index` -- after first getting farther than 2 m from the start (so that
  turning on the spot is no lap), back within 0.5 m of the start, heading within 30 degrees of
  the start heading, and a total heading change of one full turn (360 +/- 45 degrees, either
  sense), i.e. exactly one winding.  :func:`lap_completed` additionally requires no collision.
* :func:`wall_coverage` -- share of the outer boundary's length passed within a reach.
* :func:`repeated_path` -- share of the path within 0.2 m of a part of it driven more than
  3 s earlier.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from wallspec.sim.geometry import FloatArray, Point, closed_edges


@dataclass(frozen=True)
class LapCriteria:
    strict_leave_m: float = 2.0
    strict_radius_m: float = 0.5
    strict_heading_deg: float = 30.0
    winding_deg: float = 360.0
    winding_tol_deg: float = 45.0
    paper_leave_m: float = 2.0
    paper_return_m: float = 1.5


DEFAULT_CRITERIA = LapCriteria()


def _wrap_pi(a: FloatArray) -> FloatArray:
    w: FloatArray = (a + np.pi) % (2.0 * np.pi) - np.pi
    return w


def strict_lap_mask(
    xy: ArrayLike, heading: ArrayLike, criteria: LapCriteria = DEFAULT_CRITERIA
) -> np.ndarray[tuple[int], np.dtype[np.bool_]]:
    """Per sample: is the strict lap condition met there (ignoring collisions)?"""
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    heading = np.asarray(heading, dtype=np.float64).reshape(-1)
    d = np.hypot(xy[:, 0] - xy[0, 0], xy[:, 1] - xy[0, 1])
    has_left = np.maximum.accumulate(d > criteria.strict_leave_m)
    turned = heading - heading[0]
    dh = np.abs(_wrap_pi(turned))
    wind = np.abs(np.abs(turned) - math.radians(criteria.winding_deg))
    mask: np.ndarray[tuple[int], np.dtype[np.bool_]] = (
        has_left
        & (d <= criteria.strict_radius_m)
        & (dh <= math.radians(criteria.strict_heading_deg))
        & (wind <= math.radians(criteria.winding_tol_deg))
    )
    return mask


class StrictLapDetector:
    """The predicate of :func:`strict_lap_mask`, fed one sample at a time (used while
    simulating, to stop at the lap)."""

    def __init__(self, start: tuple[float, float, float], criteria: LapCriteria = DEFAULT_CRITERIA) -> None:
        self.start = start
        self.criteria = criteria
        self.has_left = False
        self._leave = criteria.strict_leave_m
        self._radius = criteria.strict_radius_m
        self._heading = math.radians(criteria.strict_heading_deg)
        self._winding = math.radians(criteria.winding_deg)
        self._winding_tol = math.radians(criteria.winding_tol_deg)

    def update(self, x: float, y: float, heading: float) -> bool:
        x0, y0, h0 = self.start
        d = math.hypot(x - x0, y - y0)
        if not self.has_left:
            self.has_left = d > self._leave
            return False
        if d > self._radius:
            return False
        turned = heading - h0
        if abs((turned + math.pi) % (2.0 * math.pi) - math.pi) > self._heading:
            return False
        return abs(abs(turned) - self._winding) <= self._winding_tol


def strict_lap_index(xy: ArrayLike, heading: ArrayLike, criteria: LapCriteria = DEFAULT_CRITERIA) -> int | None:
    """First sample at which the strict lap closes, or None."""
    idx = np.flatnonzero(strict_lap_mask(xy, heading, criteria))
    return int(idx[0]) if len(idx) else None


def lap_completed(
    xy: ArrayLike,
    heading: ArrayLike,
    collisions: int,
    criteria: LapCriteria = DEFAULT_CRITERIA,
) -> bool:
    """Strict lap: closed (see :func:`strict_lap_index`) and no collision during the run."""
    return collisions == 0 and strict_lap_index(xy, heading, criteria) is not None


def paper_lap_index(xy: ArrayLike, criteria: LapCriteria = DEFAULT_CRITERIA) -> int | None:
    """First sample that is back within 1.5 m after the trajectory has been farther than 2 m
    from the start, or None."""
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    d = np.hypot(xy[:, 0] - xy[0, 0], xy[:, 1] - xy[0, 1])
    away = np.flatnonzero(d > criteria.paper_leave_m)
    if not len(away):
        return None
    back = np.flatnonzero(d[away[0] :] < criteria.paper_return_m)
    return int(away[0] + back[0]) if len(back) else None


def paper_lap_completed(xy: ArrayLike, criteria: LapCriteria = DEFAULT_CRITERIA) -> bool:
    return paper_lap_index(xy, criteria) is not None


def path_length(xy: ArrayLike) -> float:
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    return float(np.hypot(*np.diff(xy, axis=0).T).sum()) if len(xy) > 1 else 0.0


def _chunked_min_dist2(points: FloatArray, others: FloatArray, chunk: int = 1024) -> FloatArray:
    out = np.empty(len(points))
    for i in range(0, len(points), chunk):
        p = points[i : i + chunk]
        d2 = (p[:, None, 0] - others[None, :, 0]) ** 2 + (p[:, None, 1] - others[None, :, 1]) ** 2
        out[i : i + chunk] = d2.min(axis=1)
    return out


def wall_coverage(xy: ArrayLike, boundary: Sequence[Point], reach_m: float, spacing_m: float = 0.05) -> float:
    """Share of the closed ``boundary`` polyline's length lying within ``reach_m`` of some
    trajectory sample (the boundary is sampled every ``spacing_m``)."""
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    edges = closed_edges(boundary)
    pts: list[FloatArray] = []
    weights: list[FloatArray] = []
    for ax, ay, bx, by in edges.tolist():
        length = math.hypot(bx - ax, by - ay)
        n = max(1, math.ceil(length / spacing_m))
        s = (np.arange(n) + 0.5) / n
        pts.append(np.stack([ax + s * (bx - ax), ay + s * (by - ay)], axis=1))
        weights.append(np.full(n, length / n))
    if not pts or not len(xy):
        return 0.0
    bp = np.vstack(pts)
    w = np.concatenate(weights)
    covered = _chunked_min_dist2(bp, xy) <= reach_m * reach_m
    return float(w[covered].sum() / w.sum())


def repeated_path(t: ArrayLike, xy: ArrayLike, radius_m: float = 0.2, min_age_s: float = 3.0) -> float:
    """Length share of the path whose pieces pass within ``radius_m`` of a sample visited
    more than ``min_age_s`` earlier.  A piece is the step between consecutive samples,
    represented by its end point; turning on the spot has no length and does not count."""
    t = np.asarray(t, dtype=np.float64).reshape(-1)
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    if len(xy) < 2:
        return 0.0
    step = np.hypot(*np.diff(xy, axis=0).T)
    total = float(step.sum())
    if total <= 0.0:
        return 0.0
    moving = np.flatnonzero(step > 0.0) + 1  # end sample of each piece with length
    r2 = radius_m * radius_m
    repeated = 0.0
    chunk = 512
    for i in range(0, len(moving), chunk):
        idx = moving[i : i + chunk]
        ti = t[idx]
        # Only samples older than min_age_s before the newest piece of the chunk can count.
        limit = int(np.searchsorted(t, ti[-1] - min_age_s, side="left"))
        if limit == 0:
            continue
        old = xy[:limit]
        p = xy[idx]
        d2 = (p[:, None, 0] - old[None, :, 0]) ** 2 + (p[:, None, 1] - old[None, :, 1]) ** 2
        eligible = t[None, :limit] < (ti[:, None] - min_age_s)
        hit = ((d2 <= r2) & eligible).any(axis=1)
        repeated += float(step[idx[hit] - 1].sum())
    return repeated / total

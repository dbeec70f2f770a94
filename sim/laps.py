"""Lap criteria and path metrics: pure functions over a sampled trajectory.

A trajectory is ``xy`` (n, 2) in metres, optionally ``heading`` (n,) in radians *unwrapped*
(continuous; ``np.unwrap`` a wrapped one) and ``t`` (n,) in seconds; sample 0 is the start.

* :func:`paper_lap_index` -- the paper's rule (section 4): the robot first gets farther than
  2 m from the start, then comes back within 1.5 m.  It is fooled by non-convex rooms: in a
  U-shaped room the far end of the other arm can be within 1.5 m of the start (through the
  wall) half-way round.
* :class:`LapDetector` / :func:`strict_lap_index` -- the honest lap: one net circuit of the
  outer wall on the followed side.  For each side (left, right), every sample the robot drove to
  (turning in place is no progress) is projected onto the closest point of the outer boundary on
  that side of it (the half-plane left or right of its heading), if one lies within ``reach_m``:
  an arc length along the boundary.  The side matters in a corridor: after an in-place U-turn the
  robot comes back on the same line, and only the wall on the side it keeps moves on.  Between
  consecutive projected samples the point moves by the shorter way round, signed: positive the
  way that keeps the wall on that side.  The sum is the side's *net progress*; an excursion into a
  pocket or a dead end and the way back out, U-turns included, cancel, and a jump (a corridor's
  mouth skipped, a corner) counts as far as it goes once the point stays there for 0.3 m of
  driving (a flicker between walls at a junction does not count): the coverage is what catches
  the wall it skipped.  Over a closed path the net progress is a whole number of perimeters, plus the
  distance between the first and the last projected point.  The lap closes at the first sample
  where, after getting farther than 2 m from the start, the robot is back within 0.5 m of it with
  the heading within 30 degrees of the start heading, and for one side
  - the net progress is one perimeter, within ``progress_tol`` of it (an out-and-back nets 0);
  - the heading turned one full turn (360 +/- 45 degrees) that way round (clockwise with the
    wall on the left): two U-turns the same way make 360 degrees too, but no progress;
  - the share of the outer boundary passed within ``reach_m`` so far (the coverage) is at least
    ``coverage_threshold`` (a shortcut loop or a loop round an obstacle passes less).
  :func:`lap_completed` additionally requires no collision.
* :func:`wall_coverage` -- share of the outer boundary's length passed within a reach.
* :func:`repeated_path` -- share of the path within 0.2 m of a part of it driven more than
  3 s earlier.

Both metrics look for neighbours through grids (:func:`within`) instead of comparing all pairs,
and give exactly the all-pairs values: on four 1200 s campaign runs (seeds 0-3, C), both take
0.016 s of CPU a run, 0.055 s with the radius-wide grid alone.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wallspec.sim.geometry import FloatArray, Point, closed_edges, signed_area

IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]


@dataclass(frozen=True)
class LapCriteria:
    strict_leave_m: float = 2.0
    strict_radius_m: float = 0.5
    strict_heading_deg: float = 30.0
    winding_deg: float = 360.0
    winding_tol_deg: float = 45.0
    #: share of the outer boundary the lap must pass
    coverage_threshold: float = 0.9
    #: how far from one perimeter (a share of it) the net progress may be and still lap
    progress_tol: float = 0.2
    paper_leave_m: float = 2.0
    paper_return_m: float = 1.5

    def __post_init__(self) -> None:
        if not 0.0 < self.coverage_threshold <= 1.0:
            raise ValueError(f"coverage_threshold {self.coverage_threshold}: use a share in (0, 1]")
        if not 0.0 < self.progress_tol < 0.5:
            raise ValueError(f"progress_tol {self.progress_tol}: use a share in (0, 0.5)")


DEFAULT_CRITERIA = LapCriteria()

#: A sample counts for progress when the robot moved more than this since the one before.
MOVED_M = 1e-3

#: Stuck (the one definition, :class:`StuckWatch`): for this long the tracked wall point got no
#: further round the outer wall, on either side, than it had been, by ``STUCK_PROGRESS_M``, and
#: the robot reached no ground it had not been on (a square of ``STUCK_GROUND_M``).
STUCK_AFTER_S = 60.0
STUCK_PROGRESS_M = 1.0
STUCK_GROUND_M = 0.5


class Boundary:
    """A closed polyline (the outer wall) with arc length, and its points sampled every
    ``spacing_m`` (with the length each sample stands for) for coverage."""

    def __init__(self, polygon: Sequence[Point], spacing_m: float = 0.05) -> None:
        self.edges = closed_edges(polygon)
        ex = self.edges[:, 2] - self.edges[:, 0]
        ey = self.edges[:, 3] - self.edges[:, 1]
        self.lengths = np.hypot(ex, ey)
        self.starts = np.concatenate([[0.0], np.cumsum(self.lengths)[:-1]])
        self.perimeter = float(self.lengths.sum())
        #: +1 when increasing arc length runs counter-clockwise
        self.orientation = 1.0 if signed_area(polygon) > 0.0 else -1.0
        pts: list[FloatArray] = []
        weights: list[FloatArray] = []
        counts: list[int] = []
        for (ax, ay, bx, by), length in zip(self.edges.tolist(), self.lengths.tolist(), strict=True):
            n = max(1, math.ceil(length / spacing_m))
            s = (np.arange(n) + 0.5) / n
            pts.append(np.stack([ax + s * (bx - ax), ay + s * (by - ay)], axis=1))
            weights.append(np.full(n, length / n))
            counts.append(n)
        self.samples: FloatArray = np.vstack(pts)
        self.weights: FloatArray = np.concatenate(weights)
        #: the edge each sample lies on
        self.sample_edges: IntArray = np.repeat(np.arange(len(counts)), counts)

    def project(self, xy: FloatArray, heading: FloatArray, side: float) -> tuple[FloatArray, FloatArray]:
        """Arc length of the closest boundary point on one side of each pose (``side`` +1: left
        of the heading, -1: right), and its distance (inf when no boundary lies on that side)."""
        a = self.edges[:, 0:2]
        e = self.edges[:, 2:4] - a
        l2 = np.where(self.lengths > 0.0, self.lengths**2, 1.0)
        wx = a[:, 0] - xy[:, 0:1]  # (samples, edges): edge start relative to the robot
        wy = a[:, 1] - xy[:, 1:2]
        nx = (-side * np.sin(heading))[:, None]
        ny = (side * np.cos(heading))[:, None]
        sa = wx * nx + wy * ny  # how far on the side the edge's ends lie
        sb = sa + e[:, 0] * nx + e[:, 1] * ny
        with np.errstate(divide="ignore", invalid="ignore"):
            cut = np.where(sa != sb, sa / (sa - sb), 0.0)  # where the edge crosses the heading line
        lo = np.where(sa >= 0.0, 0.0, np.where(sb >= 0.0, cut, np.inf))
        hi = np.where(sb >= 0.0, 1.0, np.where(sa >= 0.0, cut, -np.inf))
        on_side = lo <= hi
        t = np.where(on_side, np.clip(-(wx * e[:, 0] + wy * e[:, 1]) / l2, lo, hi), 0.0)
        d2 = np.where(on_side, (wx + t * e[:, 0]) ** 2 + (wy + t * e[:, 1]) ** 2, np.inf)
        best = np.argmin(d2, axis=1)
        rows = np.arange(len(xy))
        s: FloatArray = self.starts[best] + t[rows, best] * self.lengths[best]
        d: FloatArray = np.sqrt(d2[rows, best])
        return s, d


class _Progress:
    """The net progress of the closest boundary point on one side round the boundary, the way
    that keeps the wall on that side (``sense``: +1 in the direction of increasing arc length,
    -1 against it): each move counts the shorter way round, signed.

    A move longer than ``JUMP_M`` (a corridor's mouth skipped, a corner) counts only once the
    point stays there while the robot drives ``CONFIRM_M``: at a junction the closest point
    flickers between walls metres apart for a few samples, and each flicker, the shorter way
    round, could add up to a perimeter that was never driven."""

    JUMP_M = 0.5
    CONFIRM_M = 0.3

    def __init__(self, perimeter: float, sense: float) -> None:
        self.perimeter = perimeter
        self.sense = sense
        self.net_m = 0.0
        self._last: float | None = None
        self._jump: tuple[float, float] | None = None  # (where the point jumped to, odometer there)

    def _step(self, a: float, b: float) -> float:
        half = 0.5 * self.perimeter
        return (b - a + half) % self.perimeter - half

    def add(self, s: FloatArray, odometer: FloatArray) -> None:
        """Projected points ``s`` and the distance driven when each was reached."""
        for si, oi in zip(s.tolist(), odometer.tolist(), strict=True):
            if self._last is None:
                self._last = si
                continue
            step = self._step(self._last, si)
            if abs(step) <= self.JUMP_M:
                self.net_m += self.sense * step
                self._last, self._jump = si, None
            elif self._jump is None or abs(self._step(self._jump[0], si)) > self.JUMP_M:
                self._jump = (si, oi)  # somewhere new: count it once it holds
            elif oi - self._jump[1] >= self.CONFIRM_M:
                self.net_m += self.sense * step
                self._last, self._jump = si, None


def _wrap_pi(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


class LapDetector:
    """The honest lap, fed one sample at a time (used while simulating, to stop at the lap).

    The cheap conditions (left and back near the start with the start heading and one winding)
    are tested per sample; only then are the samples since the last test projected onto the
    boundary in one batch and progress and coverage brought up to date."""

    #: the side a tracker keeps the wall on: +1 left (the robot goes clockwise), -1 right
    SIDES = (1.0, -1.0)

    def __init__(
        self,
        start: tuple[float, float, float],
        boundary: Sequence[Point],
        reach_m: float,
        criteria: LapCriteria = DEFAULT_CRITERIA,
    ) -> None:
        self.start = start
        self.boundary = Boundary(boundary)
        self.reach_m = reach_m
        self.criteria = criteria
        self.has_left = False
        self.lap_index: int | None = None
        #: first sample back near the start with the start heading and one winding, lap or not
        self.return_index: int | None = None
        # Clockwise (way -1) with the wall on the left; arc length runs that way when the
        # boundary's vertices run clockwise.
        self.progress = {
            side: _Progress(self.boundary.perimeter, -side * self.boundary.orientation) for side in self.SIDES
        }
        self._covered = np.zeros(len(self.boundary.samples), dtype=bool)
        self._pending: list[tuple[float, float, float]] = []
        self._projected = 0  # pending samples already in the progress
        self._last_xy = np.asarray([start[:2]], dtype=np.float64)
        self._odometer = 0.0  # metres driven up to the last projected sample
        self._n = 0
        self._leave = criteria.strict_leave_m
        self._radius = criteria.strict_radius_m
        self._heading = math.radians(criteria.strict_heading_deg)
        self._winding = math.radians(criteria.winding_deg)
        self._winding_tol = math.radians(criteria.winding_tol_deg)
        self._lap_coverage: float | None = None

    @property
    def coverage(self) -> float:
        """Share of the outer boundary passed within ``reach_m`` by the samples so far."""
        self._flush()
        b = self.boundary
        return float(b.weights[self._covered].sum() / b.weights.sum())

    @property
    def lap_coverage(self) -> float:
        """The coverage when the lap closed, or so far if it has not."""
        return self.coverage if self._lap_coverage is None else self._lap_coverage

    def _flush(self) -> None:
        """Progress and coverage up to date with every sample so far."""
        self._flush_progress()
        if not self._pending:
            return
        pose = np.asarray(self._pending, dtype=np.float64)
        self._pending.clear()
        self._projected = 0
        b = self.boundary
        open_ = np.flatnonzero(~self._covered)
        self._covered[open_[within(b.samples[open_], pose[:, :2], self.reach_m)]] = True

    def _flush_progress(self) -> None:
        """Progress alone up to date (the stuck watch's question; coverage waits for the lap's)."""
        if self._projected == len(self._pending):
            return
        pose = np.asarray(self._pending[self._projected :], dtype=np.float64)
        self._projected = len(self._pending)
        b = self.boundary
        # Only samples the robot drove to: turning in place sweeps the side's half-plane along
        # the wall, which is no progress (and would read as backtracking when it turns back).
        before = np.vstack([self._last_xy, pose[:-1, :2]])
        step = np.hypot(*(pose[:, :2] - before).T)
        moving = step > MOVED_M
        moved = pose[moving]
        odometer = self._odometer + np.cumsum(step)[moving]
        self._odometer += float(step.sum())
        self._last_xy = pose[-1:, :2]
        for side, progress in self.progress.items():
            s, d = b.project(moved[:, :2], moved[:, 2], side)
            near = d <= self.reach_m
            progress.add(s[near], odometer[near])

    def furthest_m(self) -> float:
        """The net progress of the side that has gone further round the outer wall, so far."""
        self._flush_progress()
        return max(p.net_m for p in self.progress.values())

    def went_round(self, side: float, turned: float) -> bool:
        """Has the closest boundary point on ``side`` gone once round net, the way that keeps the
        wall on that side, with the heading ``turned`` (radians) the same way round?"""
        self._flush()
        perimeter = self.boundary.perimeter
        return (
            turned * side < 0.0  # clockwise with the wall on the left
            and abs(self.progress[side].net_m - perimeter) <= self.criteria.progress_tol * perimeter
        )

    def update(self, x: float, y: float, heading: float) -> bool:
        """Add a sample; True when the lap closes at it (only the first time)."""
        i = self._n
        self._n += 1
        self._pending.append((x, y, heading))
        if self.lap_index is not None:
            return False
        x0, y0, h0 = self.start
        d = math.hypot(x - x0, y - y0)
        if not self.has_left:
            self.has_left = d > self._leave
            return False
        turned = heading - h0
        if (
            d > self._radius
            or abs(_wrap_pi(turned)) > self._heading
            or abs(abs(turned) - self._winding) > self._winding_tol
        ):
            return False
        if self.return_index is None:
            self.return_index = i
        if (
            not any(self.went_round(side, turned) for side in self.SIDES)
            or self.coverage < self.criteria.coverage_threshold
        ):
            return False
        self.lap_index = i
        self._lap_coverage = self.coverage
        return True


class StuckWatch:
    """Is the run stuck? It is when for ``after_s`` the robot drove onto no ground it had not
    been on (a square of ``STUCK_GROUND_M``) and the lap rule's net progress round the outer
    wall (the further side, :meth:`LapDetector.furthest_m`) did not beat its best by
    ``progress_m``. Dithering or spinning in place does neither; circling an obstacle does
    neither after the first time round. A robot that crosses open space, out of the wall's
    reach, is on new ground; one that goes round the room a second time makes progress.

    The progress is projected only when the ground has been stale for ``after_s`` (then at most
    once per ``after_s``), so the watch costs next to nothing; a record counts from the check
    that sees it, which can only make a run stuck later than the rule says, never earlier."""

    def __init__(self, detector: LapDetector, after_s: float = STUCK_AFTER_S, progress_m: float = STUCK_PROGRESS_M):
        if not after_s > 0.0:
            raise ValueError(f"stuck after {after_s} s: use a positive time")
        self.detector = detector
        self.after_s = after_s
        self.progress_m = progress_m
        self._ground: set[tuple[int, int]] = set()
        self._ground_since = 0.0  # when the robot last drove onto new ground
        self._best = 0.0
        self._progress_since = 0.0  # the check that saw the last progress record

    def stuck(self, x: float, y: float, t: float) -> bool:
        """The robot is at (x, y) at time ``t`` (s), after the detector got this sample: once a scan."""
        square = (math.floor(x / STUCK_GROUND_M), math.floor(y / STUCK_GROUND_M))
        if square not in self._ground:
            self._ground.add(square)
            self._ground_since = t
            return False
        if t - self._ground_since < self.after_s or t - self._progress_since < self.after_s:
            return False
        furthest = self.detector.furthest_m()
        if furthest >= self._best + self.progress_m:
            self._best, self._progress_since = furthest, t
            return False
        return True


def strict_lap_index(
    xy: ArrayLike,
    heading: ArrayLike,
    boundary: Sequence[Point],
    reach_m: float,
    criteria: LapCriteria = DEFAULT_CRITERIA,
) -> int | None:
    """First sample at which the honest lap closes, or None."""
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    heading = np.asarray(heading, dtype=np.float64).reshape(-1)
    if not len(xy):
        return None
    detector = LapDetector((float(xy[0, 0]), float(xy[0, 1]), float(heading[0])), boundary, reach_m, criteria)
    for (x, y), h in zip(xy.tolist(), heading.tolist(), strict=True):
        if detector.update(x, y, h):
            return detector.lap_index
    return None


def lap_completed(
    xy: ArrayLike,
    heading: ArrayLike,
    collisions: int,
    boundary: Sequence[Point],
    reach_m: float,
    criteria: LapCriteria = DEFAULT_CRITERIA,
) -> bool:
    """Honest lap: closed (see :func:`strict_lap_index`) and no collision during the run."""
    return collisions == 0 and strict_lap_index(xy, heading, boundary, reach_m, criteria) is not None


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


def _confirm_witnesses(
    queries: FloatArray, points: FloatArray, radius: float, r2: float, cap: IntArray, hit: BoolArray
) -> None:
    """Set ``hit`` for the queries whose witness (see :func:`within`) counts and is near: a point
    that shares a cell ``radius / sqrt(2)`` wide with a query is within ``radius`` of it up to
    rounding, which the exact comparison settles."""
    cell = radius / math.sqrt(2.0)
    origin = np.minimum(queries.min(axis=0), points.min(axis=0))
    cp = np.floor((points - origin) / cell).astype(np.int64)
    cq = np.floor((queries - origin) / cell).astype(np.int64)
    width = int(max(cp[:, 1].max(), cq[:, 1].max())) + 1
    keys, first = np.unique(cp[:, 0] * width + cp[:, 1], return_index=True)  # earliest point per cell
    key_q = cq[:, 0] * width + cq[:, 1]
    slot = np.minimum(np.searchsorted(keys, key_q), len(keys) - 1)
    witness = first[slot]
    d = queries - points[witness]
    hit |= (keys[slot] == key_q) & (witness < cap) & (d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] <= r2)


def within(
    queries: FloatArray, points: FloatArray, radius: float, limit: IntArray | None = None, max_pairs: int = 1 << 20
) -> BoolArray:
    """Per query: is one of ``points`` within ``radius`` (``<=``)?  With ``limit``, only the
    first ``limit[i]`` points count for query i.

    First, each query is offered one witness: the earliest point of its cell in a grid of
    cells ``radius / sqrt(2)`` wide, which is within ``radius`` of every point in that cell.
    Then, for the queries without a confirmed witness, a uniform grid of cell size ``radius``
    puts every such point in the 3 x 3 cells round the query's cell.  The query's own cell is
    searched first, and a query that has its answer drops out.  Every pair that decides an
    answer, witness or not, is compared exactly as all pairs would compare it."""
    hit = np.zeros(len(queries), dtype=bool)
    if not len(queries) or not len(points) or not radius > 0.0:
        return hit
    n = len(points)
    cap = np.full(len(queries), n, dtype=np.int64) if limit is None else np.asarray(limit, dtype=np.int64)
    r2 = radius * radius
    _confirm_witnesses(queries, points, radius, r2, cap, hit)
    cell = radius * (1.0 + 1e-9)  # a hair wider, so rounding never puts a neighbour 2 cells off
    origin = np.minimum(queries.min(axis=0), points.min(axis=0))
    cp = np.floor((points - origin) / cell).astype(np.int64)
    cq = np.floor((queries - origin) / cell).astype(np.int64)
    width = int(max(cp[:, 1].max(), cq[:, 1].max())) + 3
    # Points sorted by cell, in index order within a cell: cell k's first m points are the
    # sorted positions from searchsorted(k * n) to searchsorted(k * n + m).
    key_p = ((cp[:, 0] + 1) * width + cp[:, 1] + 1) * n + np.arange(n)
    order = np.argsort(key_p)
    sorted_keys = key_p[order]
    key_q = (cq[:, 0] + 1) * width + cq[:, 1] + 1
    for dx, dy in ((0, 0), (-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)):
        active = np.flatnonzero(~hit & (cap > 0))
        if not len(active):
            break
        k = (key_q[active] + dx * width + dy) * n
        lo = np.searchsorted(sorted_keys, k, side="left")
        counts = np.searchsorted(sorted_keys, k + cap[active], side="left") - lo
        cum = np.cumsum(counts)
        start = 0
        while start < len(active):
            base = int(cum[start - 1]) if start else 0
            stop = max(start + 1, int(np.searchsorted(cum, base + max_pairs, side="right")))
            c = counts[start:stop]
            total = int(c.sum())
            if total:
                q = np.repeat(active[start:stop], c)
                p = order[np.repeat(lo[start:stop], c) + np.arange(total) - np.repeat(np.cumsum(c) - c, c)]
                d = queries[q] - points[p]
                hit[q[d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] <= r2]] = True
            start = stop
    return hit


def wall_coverage(xy: ArrayLike, boundary: Sequence[Point], reach_m: float, spacing_m: float = 0.05) -> float:
    """Share of the closed ``boundary`` polyline's length lying within ``reach_m`` of some
    trajectory sample (the boundary is sampled every ``spacing_m``)."""
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    if not len(boundary) or not len(xy):
        return 0.0
    b = Boundary(boundary, spacing_m)
    covered = within(b.samples, xy, reach_m)
    return float(b.weights[covered].sum() / b.weights.sum())


def repeated_path(t: ArrayLike, xy: ArrayLike, radius_m: float = 0.2, min_age_s: float = 3.0) -> float:
    """Length share of the path whose pieces pass within ``radius_m`` of a sample visited
    more than ``min_age_s`` earlier (``t`` is non-decreasing).  A piece is the step between consecutive samples,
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
    # The samples visited more than min_age_s before each piece: a prefix, t being in order.
    older = np.searchsorted(t, t[moving] - min_age_s, side="left")
    hit = within(xy[moving], xy, radius_m, older)
    return float(step[moving[hit] - 1].sum()) / total

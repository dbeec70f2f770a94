"""Lappability oracle: could any wall follower lap this world at follow distance d?

Two ideal paths, both driven from the start once round and back (wall on the start's side):

* **strict** -- the robot keeps d from every wall surface: the outer wall's inward offset at d,
  minus the obstacles' outward offsets, in the free region nearest the start (its outer ring;
  obstacles standing free in it are not followed).
* **motion** -- what the spec's motion law drives at best: d from the wall where there is room,
  and along the middle of a passage narrower than 2d (``centre_below_m``) wherever the body
  (``robot_radius_m`` plus ``clearance_m``) fits.  The middles are the medial axis of the free
  space (the Voronoi edges of the wall surface sampled every 5 cm, shapely/GEOS) where the two
  nearest walls face each other (more than 100 degrees apart as seen from the axis), each loose
  end joined to the strict region by its shortest free line if that is at most d long; the path
  is the outer ring of the strict region with these lines added, so it goes up a passage's
  middle and comes back.

Each path is sampled every 5 cm and judged as a run is (:mod:`sim.laps`): its coverage of the
outer wall within the campaign's reach, and whether the honest lap closes on it.  Every stretch
of outer wall it leaves uncovered gets a cause: ``obstacle`` (an obstacle stands within 2d of
that wall), ``corridor`` (most of the stretch faces the outer wall within 2d: a passage too
narrow), ``alcove`` (a recess that the room's opening at d leaves out) or ``other``.
Deterministic: the same world and distances give the same result.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry import LinearRing, LineString, MultiPoint, Polygon
from shapely.geometry.base import BaseGeometry
from shapely.geometry.polygon import orient

from wallspec.sim.geometry import FloatArray
from wallspec.sim.laps import DEFAULT_CRITERIA, Boundary, LapCriteria, strict_lap_index, within
from wallspec.sim.robot import DEFAULT_ROBOT_RADIUS_M
from wallspec.sim.world import WALL_RADIUS_M, World

#: Margin the body keeps from a wall in a passage, beyond its radius, unless a caller declares one.
BODY_CLEARANCE_M = 0.05
SAMPLE_M = 0.05
#: The two nearest walls, seen from a medial-axis point, are a passage's sides when more than
#: this far apart (a room corner's bisector sees its two walls 90 degrees apart).
PASSAGE_FEET_DEG = 100.0
CAUSES = ("corridor", "obstacle", "alcove", "other")
MIN_MIDDLE_M = 0.1


@dataclass(frozen=True)
class Stretch:
    """A stretch of outer wall the ideal path does not pass within reach."""

    start_m: float  # arc length along the outer boundary, from its first vertex
    length_m: float
    x: float  # its middle
    y: float
    cause: str  # one of CAUSES


@dataclass(frozen=True)
class IdealPath:
    xy: FloatArray = field(repr=False)
    heading: FloatArray = field(repr=False)  # unwrapped, radians
    coverage: float
    laps: bool  # the honest lap closes on it (coverage included)
    uncovered: tuple[Stretch, ...]
    uncovered_xy: FloatArray = field(repr=False)  # the outer wall's samples it does not pass

    def causes(self) -> dict[str, float]:
        """Uncovered metres of outer wall per cause."""
        found: dict[str, float] = {}
        for s in self.uncovered:
            found[s.cause] = found.get(s.cause, 0.0) + s.length_m
        return found


@dataclass(frozen=True)
class Lappability:
    distance_m: float
    strict: IdealPath
    motion: IdealPath

    @property
    def lappable(self) -> bool:
        """Lappable with the motion law: the ceiling campaigns compare against."""
        return self.motion.laps

    def summary(self) -> dict[str, object]:
        """JSON-ready: the verdicts, coverages and uncovered causes (metres)."""
        return {
            "distance_m": self.distance_m,
            "lappable": self.lappable,
            "lappable_strict": self.strict.laps,
            "ideal_coverage": self.motion.coverage,
            "ideal_coverage_strict": self.strict.coverage,
            "uncovered": {k: round(v, 3) for k, v in sorted(self.motion.causes().items())},
            "uncovered_strict": {k: round(v, 3) for k, v in sorted(self.strict.causes().items())},
        }


def _walls(world: World) -> tuple[Polygon, list[Polygon]]:
    return Polygon(world.boundary), [Polygon(o) for o in world.obstacles]


def free_region(world: World, offset_m: float) -> BaseGeometry:
    """Where the robot's centre is at least ``offset_m`` from every wall surface."""
    room, obstacles = _walls(world)
    inner = room.buffer(-(offset_m + WALL_RADIUS_M))
    blocked = [o.buffer(offset_m + WALL_RADIUS_M) for o in obstacles]
    blocked += [LineString(s).buffer(offset_m + WALL_RADIUS_M) for s in world.segments]
    return inner.difference(shapely.union_all(blocked)) if blocked else inner


def _wall_lines(world: World) -> BaseGeometry:
    lines = [LinearRing(w) for w in world.walls] + [LineString(s) for s in world.segments]
    return shapely.union_all(lines)


def _voronoi_edges(points: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The Voronoi diagram's finite edges, each once: their two ends and a point whose cell
    they bound.  Each is the dual of a Delaunay edge that two triangles share: it joins their
    circumcentres.  GEOS builds its Voronoi cells from the same triangulation at several times
    the cost, and its edge output nodes them all in an overlay on top (the oracle's main cost
    once)."""
    triangles = shapely.get_parts(shapely.delaunay_triangles(MultiPoint(points)))
    corners = shapely.get_coordinates(shapely.get_exterior_ring(triangles)).reshape(-1, 4, 2)[:, :3]
    p, q, r = corners[:, 0], corners[:, 1], corners[:, 2]
    pq, pr = q - p, r - p
    l_pq, l_pr = (pq * pq).sum(axis=1), (pr * pr).sum(axis=1)
    cross = pq[:, 0] * pr[:, 1] - pq[:, 1] * pr[:, 0]
    flat = cross * cross <= 1e-18 * l_pq * l_pr  # three points on a line: the centre is at infinity
    den = 2.0 * np.where(flat, 1.0, cross)
    centre = p + np.stack([pr[:, 1] * l_pq - pq[:, 1] * l_pr, pq[:, 0] * l_pr - pr[:, 0] * l_pq], axis=1) / den[:, None]
    # Each corner's point as one number (x + iy), so a triangle edge is a pair of them.
    z = (corners[..., 0] + 1j * corners[..., 1]).reshape(-1)
    ends = np.stack([z.reshape(-1, 3), np.roll(z.reshape(-1, 3), -1, axis=1)], axis=-1).reshape(-1, 2)
    ends = np.sort_complex(ends)  # the same pair, whichever way a triangle runs it
    owner = np.repeat(np.arange(len(triangles)), 3)
    order = np.lexsort((ends[:, 1].imag, ends[:, 1].real, ends[:, 0].imag, ends[:, 0].real))
    ends, owner = ends[order], owner[order]
    shared = (ends[1:] == ends[:-1]).all(axis=1)
    first, second = owner[:-1][shared], owner[1:][shared]
    finite = ~flat[first] & ~flat[second]
    first, second = first[finite], second[finite]
    generator = ends[:-1][shared][finite][:, 0]
    return centre[first], centre[second], np.stack([generator.real, generator.imag], axis=1)


def passage_middles(world: World, distance_m: float, body_m: float, strict: BaseGeometry) -> BaseGeometry:
    """The medial axis of the passages narrower than 2d where a body of radius ``body_m`` fits,
    each piece joined to the strict region (:func:`free_region` at d)."""
    walls = _wall_lines(world)
    a, b, generator = _voronoi_edges(shapely.get_coordinates(shapely.segmentize(walls, SAMPLE_M)))
    # An edge's generator is the sample nearest to it, and the wall is at most half a sample
    # spacing nearer: a cheap bound that drops most edges before the exact distance.
    mid_xy = 0.5 * (a + b)
    near = np.hypot(*(mid_xy - generator).T) - WALL_RADIUS_M
    maybe = (near >= body_m) & (near < distance_m + SAMPLE_M)
    if not maybe.any():
        return shapely.GeometryCollection()
    edges = shapely.linestrings(np.stack([a[maybe], b[maybe]], axis=1))
    mids = shapely.points(mid_xy[maybe])
    clearance = shapely.distance(mids, walls) - WALL_RADIUS_M
    body_free = free_region(world, body_m)
    keep = (clearance >= body_m) & (clearance < distance_m) & shapely.contains(body_free, mids)
    edges, mids = edges[keep], mids[keep]
    if not len(edges):
        return shapely.GeometryCollection()
    foot = shapely.get_coordinates(shapely.shortest_line(mids, walls))[1::2]
    m = shapely.get_coordinates(mids)
    along = shapely.get_coordinates(shapely.get_point(edges, -1)) - shapely.get_coordinates(shapely.get_point(edges, 0))
    to_foot = foot - m
    norm = np.hypot(*along.T) * np.hypot(*to_foot.T)
    # The edge bisects its two generators, so they are 2 * angle(edge, foot) apart; a point-like
    # edge has no direction and faces nothing.
    cos = np.abs((along * to_foot).sum(axis=1)) / np.where(norm > 0.0, norm, 1.0)
    facing = (norm > 1e-9) & (cos < math.cos(math.radians(0.5 * PASSAGE_FEET_DEG)))
    axis = shapely.line_merge(shapely.union_all(edges[facing]))
    if strict.is_empty:
        return axis
    # Where the two walls stop facing each other (a passage's mouth) the middle stops short of
    # the region at d: each loose end is joined to it by its shortest free line, if that is short.
    # Bits of middle shorter than MIN_MIDDLE_M (near a corner, where the sampled walls' Voronoi
    # edges are point-like and point any way) are no passage.
    joined: list[BaseGeometry] = []
    reach = strict.buffer(1e-6)
    room = body_free.buffer(1e-6)
    pieces = shapely.get_parts(axis)
    for part in shapely.get_parts(axis.buffer(1e-6)):
        middle = pieces[shapely.intersects(pieces, part)]
        if sum(m.length for m in middle) < MIN_MIDDLE_M:
            continue
        joined.extend(middle)
        for end in shapely.get_parts(shapely.union_all([shapely.get_point(middle, 0), shapely.get_point(middle, -1)])):
            if reach.contains(end):
                continue
            bridge = shapely.shortest_line(end, strict)
            if bridge is not None and bridge.length <= distance_m + WALL_RADIUS_M and room.covers(bridge):
                joined.append(bridge)
    return shapely.union_all(joined)


def _ring_near(region: BaseGeometry, x: float, y: float) -> LinearRing | None:
    """The outer ring of the region's part nearest to (x, y), counter-clockwise."""
    parts = [p for p in shapely.get_parts(region) if isinstance(p, Polygon) and not p.is_empty]
    if not parts:
        return None
    here = shapely.Point(x, y)
    nearest = min(parts, key=lambda p: (p.distance(here), -p.area))
    ring = orient(nearest, sign=1.0).exterior
    return ring if isinstance(ring, LinearRing) else LinearRing(ring.coords)


def _drive(ring: LinearRing, world: World, distance_m: float) -> tuple[FloatArray, FloatArray]:
    """From the start onto the ring, once round it with the outer wall on the start's side, and
    back. A start farther than d from the ring (in a passage the path does not enter) is no
    start of this path: it starts and ends on the ring, at the point nearest the start."""
    s = world.start
    at = ring.project(shapely.Point(s.x, s.y))
    coords = np.asarray(shapely.get_coordinates(shapely.segmentize(ring, SAMPLE_M)))[:-1]
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(coords, axis=0).T))])
    i = int(np.searchsorted(arc, at)) % len(coords)
    loop = np.vstack([coords[i:], coords[:i]])
    # The outer wall nearest the start is on the side the robot keeps it: on the left it goes
    # round clockwise (the ring runs counter-clockwise as it comes).
    here = shapely.Point(s.x, s.y)
    wx, wy = shapely.get_coordinates(shapely.shortest_line(here, Polygon(world.boundary).exterior))[1]
    left = math.cos(s.heading_rad) * (wy - s.y) - math.sin(s.heading_rad) * (wx - s.x) > 0.0
    sense = -1.0 if left else 1.0
    if left:
        loop = np.vstack([loop[:1], loop[:0:-1]])
    start = np.array([[s.x, s.y]])
    on_ring = ring.distance(here) > distance_m
    xy = np.vstack([loop, loop[:1]]) if on_ring else np.vstack([start, loop, loop[:1], start])
    step = np.diff(xy, axis=0)
    moving = np.hypot(*step.T) > 1e-9
    directions = np.arctan2(step[moving, 1], step[moving, 0])
    xy = np.vstack([xy[:1], xy[1:][moving]])
    heading0 = float(directions[0]) if on_ring else s.heading_rad
    turns = np.diff(np.concatenate([[heading0], directions]))
    turns = (turns + math.pi) % (2.0 * math.pi) - math.pi
    # A reversal (the tip of a passage's middle, a spike of the ring) turns the way the ring runs.
    turns[np.abs(turns) > math.pi - 1e-6] = sense * math.pi
    heading = heading0 + np.concatenate([[0.0], np.cumsum(turns)])
    # Back at the start: turn in place to the start heading, a whole number of turns round.
    final = heading0 + 2.0 * math.pi * round((heading[-1] - heading0) / (2.0 * math.pi))
    return np.vstack([xy, xy[-1:]]), np.concatenate([heading, [final]])


def _uncovered(
    world: World, boundary: Boundary, covered: np.ndarray, distance_m: float
) -> tuple[Stretch, ...]:
    """Runs of uncovered boundary samples (round the closed boundary), each with its cause."""
    n = len(covered)
    if covered.all():
        return ()
    first = int(np.flatnonzero(covered)[0]) if covered.any() else 0
    order = np.roll(np.arange(n), -first)  # start on a covered sample, so no run wraps
    runs: list[list[int]] = []
    for i in order.tolist():
        if covered[i]:
            if runs and runs[-1]:
                runs.append([])
            continue
        if not runs:
            runs.append([])
        runs[-1].append(i)
    room, obstacles = _walls(world)
    obstacle_walls = shapely.union_all([o.exterior for o in obstacles]) if obstacles else None
    opened = room.buffer(-(distance_m + WALL_RADIUS_M)).buffer(distance_m + WALL_RADIUS_M + 2 * WALL_RADIUS_M)
    outer = room.exterior
    across = 2.0 * (distance_m + WALL_RADIUS_M)
    stretches = []
    cum = np.concatenate([[0.0], np.cumsum(boundary.weights)])
    for run in (r for r in runs if r):
        idx = np.asarray(run)
        pts = boundary.samples[idx]
        mid = pts[len(pts) // 2]
        cause = _cause(pts, boundary, idx, obstacle_walls, outer, opened, across)
        length = float(boundary.weights[idx].sum())
        stretches.append(Stretch(float(cum[idx[0]]), length, float(mid[0]), float(mid[1]), cause))
    return tuple(stretches)


def _cause(
    pts: FloatArray,
    boundary: Boundary,
    idx: np.ndarray,
    obstacle_walls: BaseGeometry | None,
    outer: BaseGeometry,
    opened: BaseGeometry,
    across: float,
) -> str:
    points = shapely.points(pts)
    if obstacle_walls is not None:
        near = shapely.distance(points, obstacle_walls) - 2 * WALL_RADIUS_M < across
        if near.mean() >= 0.5:
            return "obstacle"
    # Facing the outer wall within 2d along the inward normal: a passage too narrow.
    edge = boundary.sample_edges[idx]
    ex = boundary.edges[edge]
    u = (ex[:, 2:4] - ex[:, 0:2]) / boundary.lengths[edge, None]
    inward = boundary.orientation * np.stack([-u[:, 1], u[:, 0]], axis=1)
    rays = shapely.linestrings(np.stack([pts + 1e-3 * inward, pts + across * inward], axis=1))
    narrow = shapely.intersects(rays, outer)
    if narrow.mean() >= 0.5:
        return "corridor"
    if (~shapely.intersects(points, opened)).mean() >= 0.5:
        return "alcove"
    return "other"


def _judge(
    world: World, boundary: Boundary, region: BaseGeometry, distance_m: float, reach_m: float, criteria: LapCriteria
) -> IdealPath:
    ring = _ring_near(region, world.start.x, world.start.y)
    if ring is None:
        none = np.zeros(len(boundary.samples), dtype=bool)
        empty = np.zeros((0, 2))
        stretches = _uncovered(world, boundary, none, distance_m)
        return IdealPath(empty, np.zeros(0), 0.0, False, stretches, boundary.samples)
    xy, heading = _drive(ring, world, distance_m)
    covered = within(boundary.samples, xy, reach_m)
    coverage = float(boundary.weights[covered].sum() / boundary.weights.sum())
    # The lap needs the coverage when it closes, which the whole path's bounds: below it, no
    # lap to look for (most strict paths at 0.7 m).
    laps = coverage >= criteria.coverage_threshold and (
        strict_lap_index(xy, heading, world.boundary, reach_m, criteria) is not None
    )
    stretches = _uncovered(world, boundary, covered, distance_m)
    return IdealPath(xy, heading, coverage, laps, stretches, boundary.samples[~covered])


def lappability(
    world: World,
    distance_m: float,
    reach_m: float,
    *,
    robot_radius_m: float = DEFAULT_ROBOT_RADIUS_M,
    clearance_m: float = BODY_CLEARANCE_M,
    criteria: LapCriteria = DEFAULT_CRITERIA,
) -> Lappability:
    """Both ideal paths at ``distance_m`` from the wall surface, judged with ``reach_m`` (the
    coverage reach of a run) and ``criteria``."""
    if not distance_m > 0.0:
        raise ValueError(f"distance {distance_m} m: use a positive follow distance")
    strict = free_region(world, distance_m)
    middles = passage_middles(world, distance_m, robot_radius_m + clearance_m, strict)
    boundary = Boundary(world.boundary, SAMPLE_M)
    strict_path = _judge(world, boundary, strict, distance_m, reach_m, criteria)
    if middles.is_empty:  # no passage to centre in: the motion law drives the strict path
        return Lappability(distance_m, strict_path, strict_path)
    motion = strict.union(middles.buffer(0.01))
    return Lappability(distance_m, strict_path, _judge(world, boundary, motion, distance_m, reach_m, criteria))

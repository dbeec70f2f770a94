"""Seeded random rooms for stress-testing wall following.

``random_room(seed)`` draws one valid world (it passes exactly the validation of world files):

* the outline is an axis-aligned rectangle, a rectangle with a corner cut away (L-shape), or an
  irregular star-shaped polygon with non-orthogonal walls; 6-12 m across;
* 0-3 wall features are cut into the outline: *notches* (the wall steps into the room, which
  makes corners jut into it), *alcoves* (the wall steps out) and dead-end *corridors* narrower
  than twice the follow distance (0.8-1.35 m wide, 1.5-3.5 m deep);
* 0-3 free-standing obstacles (boxes, triangles, pentagons), some placed 0.8-1.35 m off a wall
  so that they form a narrow corridor with it, the others anywhere at least 0.5 m from
  everything;
* the start is 0.45 m off a random wall, heading along it, with the wall on the left or on
  the right at random.

The generator is not tuned to avoid rooms that are hard for the rule base: features are drawn
from fixed distributions and kept whenever the result is a valid world.  ``RoomInfo`` records
what was drawn, for failure analysis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from wallspec.sim.geometry import (
    Point,
    closed_edges,
    point_in_polygon,
    point_segment_distances,
    self_intersection,
    signed_area,
)
from wallspec.sim.robot import DEFAULT_ROBOT_RADIUS_M
from wallspec.sim.world import Pose, World, WorldError, validate_world

CORRIDOR_WIDTH_M = (0.8, 1.35)  # narrower than twice the 0.7 m follow distance
START_OFFSET_M = 0.45


@dataclass
class RoomInfo:
    seed: int
    outline: str  # "rectangle", "l-shape" or "irregular"
    features: list[str] = field(default_factory=list)  # "notch", "alcove", "corridor"
    obstacles: list[str] = field(default_factory=list)  # "near-wall" or "free"
    start_side: str = ""  # "left" (clockwise) or "right" (counter-clockwise)

    @property
    def orthogonal(self) -> bool:
        return self.outline != "irregular"


def _rect(w: float, h: float) -> list[Point]:
    return [(0.0, 0.0), (w, 0.0), (w, h), (0.0, h)]


def _l_shape(rng: np.random.Generator, w: float, h: float) -> list[Point]:
    cw = rng.uniform(0.25, 0.5) * w
    ch = rng.uniform(0.25, 0.5) * h
    return [(0.0, 0.0), (w, 0.0), (w, h - ch), (w - cw, h - ch), (w - cw, h), (0.0, h)]


def _irregular(rng: np.random.Generator, w: float, h: float) -> list[Point]:
    """A star-shaped polygon: 5-10 vertices at increasing angles round an ellipse of the room's
    size, each at 70-100 % of the ellipse radius (so some corners jut into the room)."""
    n = int(rng.integers(5, 11))
    drawn = np.sort(rng.uniform(0.0, 2.0 * math.pi, n))
    even = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False) + rng.uniform(0, 2 * math.pi)
    # Half evenly spaced, half random: irregular, but without slivers.
    ang = 0.5 * even + 0.5 * (drawn - drawn[0] + even[0])
    rad = rng.uniform(0.7, 1.0, n)
    return [(0.5 * w * r * math.cos(a), 0.5 * h * r * math.sin(a)) for a, r in zip(ang, rad, strict=True)]


def _edge_feature(poly: list[Point], edge: int, offset: float, width: float, depth: float) -> list[Point]:
    """Insert a rectangular step of ``width`` at ``offset`` along ``edge``; positive ``depth``
    goes outwards (the outline is counter-clockwise, so outwards is to the right)."""
    a = np.asarray(poly[edge])
    b = np.asarray(poly[(edge + 1) % len(poly)])
    u = (b - a) / np.linalg.norm(b - a)
    out = np.array([u[1], -u[0]])
    p1 = a + offset * u
    p2 = p1 + depth * out
    p4 = a + (offset + width) * u
    p3 = p4 + depth * out
    new = [tuple(map(float, p)) for p in (p1, p2, p3, p4)]
    return poly[: edge + 1] + [(x, y) for x, y in new] + poly[edge + 1 :]


def _poly_distance(p: list[Point], q: list[Point]) -> float:
    pa, qa = np.asarray(p), np.asarray(q)
    d1 = point_segment_distances(pa, closed_edges(q)).min()
    d2 = point_segment_distances(qa, closed_edges(p)).min()
    return float(min(d1, d2))


def _shape(rng: np.random.Generator, orthogonal: bool) -> tuple[list[Point], str]:
    kind = ("box", "box", "triangle", "pentagon")[int(rng.integers(0, 4))]
    if kind == "box":
        w, h = rng.uniform(0.3, 1.8, 2)
        pts = np.array([[-w / 2, -h / 2], [w / 2, -h / 2], [w / 2, h / 2], [-w / 2, h / 2]])
    else:
        n = 3 if kind == "triangle" else 5
        r = rng.uniform(0.3, 0.9)
        a = np.arange(n) * 2 * math.pi / n
        pts = np.stack([r * np.cos(a), r * np.sin(a)], axis=1)
    rot = 0.0 if (orthogonal and kind == "box") else rng.uniform(0, 2 * math.pi)
    c, s = math.cos(rot), math.sin(rot)
    pts = pts @ np.array([[c, s], [-s, c]])
    return [(float(x), float(y)) for x, y in pts], kind


def _place_obstacles(
    rng: np.random.Generator, boundary: list[Point], orthogonal: bool, info: RoomInfo
) -> list[list[Point]]:
    obstacles: list[list[Point]] = []
    bedges = closed_edges(boundary)
    bpts = np.asarray(boundary)
    lo, hi = bpts.min(axis=0), bpts.max(axis=0)
    for _ in range(int(rng.integers(0, 4))):
        near_wall = bool(rng.random() < 0.5)
        for _attempt in range(40):
            shape, _kind = _shape(rng, orthogonal)
            sp = np.asarray(shape)
            if near_wall:
                e = int(rng.integers(0, len(boundary)))
                ax, ay, bx, by = bedges[e]
                length = math.hypot(bx - ax, by - ay)
                if length < 1.0:
                    continue
                u = np.array([bx - ax, by - ay]) / length
                inward = np.array([-u[1], u[0]])
                gap = rng.uniform(*CORRIDOR_WIDTH_M)
                # Place the shape so that its nearest point is ``gap`` from the wall line.
                extent = float((sp @ -inward).max())
                along = rng.uniform(0.0, length)
                centre = np.array([ax, ay]) + along * u + (gap + extent) * inward
                min_gap = gap - 1e-6
            else:
                centre = rng.uniform(lo, hi)
                min_gap = 0.5
            cand = [(float(x), float(y)) for x, y in sp + centre]
            if not all(point_in_polygon(p, boundary) for p in cand):
                continue
            if _poly_distance(cand, boundary) < min_gap:
                continue
            if any(_poly_distance(cand, o) < 0.5 for o in obstacles):
                continue
            if self_intersection(cand) is not None:
                continue
            obstacles.append(cand)
            info.obstacles.append("near-wall" if near_wall else "free")
            break
    return obstacles


def _place_start(
    rng: np.random.Generator,
    boundary: list[Point],
    obstacles: list[list[Point]],
    robot_radius_m: float,
    info: RoomInfo,
) -> Pose | None:
    edges = closed_edges(boundary)
    lengths = np.hypot(edges[:, 2] - edges[:, 0], edges[:, 3] - edges[:, 1])
    all_edges = np.vstack([edges] + [closed_edges(o) for o in obstacles])
    order = rng.permutation(len(edges))
    left = bool(rng.random() < 0.5)
    for e in order:
        if lengths[e] < 2.0:
            continue
        ax, ay, bx, by = edges[e]
        u = np.array([bx - ax, by - ay]) / lengths[e]
        inward = np.array([-u[1], u[0]])  # counter-clockwise outline
        s = rng.uniform(1.0, lengths[e] - 1.0)
        p = np.array([ax, ay]) + s * u + START_OFFSET_M * inward
        d = float(point_segment_distances(p[None, :], all_edges).min())
        if d < START_OFFSET_M - 1e-9 or d < robot_radius_m + 0.1:
            continue
        # Wall on the left: heading against the outline direction (clockwise traversal).
        direction = -u if left else u
        info.start_side = "left" if left else "right"
        heading = math.degrees(math.atan2(direction[1], direction[0]))
        return Pose(float(p[0]), float(p[1]), heading)
    return None


def random_room_info(seed: int, *, robot_radius_m: float = DEFAULT_ROBOT_RADIUS_M) -> tuple[World, RoomInfo]:
    """A random valid room and a description of what it contains."""
    rng = np.random.default_rng(seed)
    for _attempt in range(100):
        info = RoomInfo(seed=seed, outline=("rectangle", "l-shape", "irregular")[int(rng.integers(0, 3))])
        w, h = rng.uniform(6.0, 12.0, 2)
        if info.outline == "rectangle":
            poly = _rect(w, h)
        elif info.outline == "l-shape":
            poly = _l_shape(rng, w, h)
        else:
            poly = _irregular(rng, w, h)
        if signed_area(poly) < 0:
            poly = poly[::-1]
        if self_intersection(poly) is not None:
            continue
        for _ in range(int(rng.integers(0, 4))):
            kind = ("notch", "alcove", "corridor")[int(rng.integers(0, 3))]
            if kind == "corridor":
                width, depth = rng.uniform(*CORRIDOR_WIDTH_M), rng.uniform(1.5, 3.5)
            elif kind == "alcove":
                width, depth = rng.uniform(0.8, 2.5), rng.uniform(0.3, 1.2)
            else:
                width, depth = rng.uniform(0.5, 2.0), -rng.uniform(0.3, 1.2)
            edges = closed_edges(poly)
            lengths = np.hypot(edges[:, 2] - edges[:, 0], edges[:, 3] - edges[:, 1])
            ok = np.flatnonzero(lengths >= width + 1.2)
            if not len(ok):
                continue
            e = int(rng.choice(ok))
            offset = rng.uniform(0.6, lengths[e] - width - 0.6)
            cand = _edge_feature(poly, e, offset, width, depth)
            if self_intersection(cand) is None and _min_wall_gap(cand) >= 0.6:
                poly = cand
                info.features.append(kind)
        obstacles = _place_obstacles(rng, poly, info.orthogonal, info)
        start = _place_start(rng, poly, obstacles, robot_radius_m, info)
        if start is None:
            continue
        world = World(
            name=f"room-{seed}",
            walls=tuple(tuple(p) for p in [poly, *obstacles]),
            segments=(),
            start=start,
            source=f"<random room {seed}>",
        )
        try:
            return validate_world(world, robot_radius_m=robot_radius_m), info
        except WorldError:
            continue
    raise RuntimeError(f"could not generate a valid room for seed {seed}")


def random_room(seed: int, *, robot_radius_m: float = DEFAULT_ROBOT_RADIUS_M) -> World:
    """A random valid room (see the module docstring); the same seed gives the same room."""
    return random_room_info(seed, robot_radius_m=robot_radius_m)[0]


def _min_wall_gap(poly: list[Point]) -> float:
    """Smallest distance between non-adjacent edges: walls closer than this pinch the room."""
    e = closed_edges(poly)
    n = len(e)
    best = math.inf
    pts = np.asarray(poly)
    d = point_segment_distances(pts, e)
    for i in range(n):
        for j in range(n):
            if j in (i, (i - 1) % n):  # vertex i belongs to edges i - 1 and i
                continue
            best = min(best, float(d[i, j]))
    return best

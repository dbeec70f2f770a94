"""Small, exact-enough planar geometry helpers shared by the world validator, the lidar and the
metrics.  Points are ``(x, y)`` in metres; segments are rows ``(ax, ay, bx, by)``."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
Point = tuple[float, float]

_EPS = 1e-12


PointsLike = Sequence[Point] | FloatArray


def closed_edges(polygon: PointsLike) -> FloatArray:
    """Edges of a closed polygon (last vertex joined back to the first), shape (n, 4)."""
    p = np.asarray(polygon, dtype=np.float64).reshape(-1, 2)
    return np.hstack([p, np.roll(p, -1, axis=0)])


def open_edges(polyline: PointsLike) -> FloatArray:
    """Edges of an open polyline, shape (n - 1, 4)."""
    p = np.asarray(polyline, dtype=np.float64).reshape(-1, 2)
    return np.hstack([p[:-1], p[1:]])


def signed_area(polygon: PointsLike) -> float:
    """Shoelace area; positive for counter-clockwise vertex order."""
    p = np.asarray(polygon, dtype=np.float64).reshape(-1, 2)
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def _orient(a: Point, b: Point, c: Point) -> float:
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def _on_segment(a: Point, b: Point, p: Point) -> bool:
    return (
        min(a[0], b[0]) - _EPS <= p[0] <= max(a[0], b[0]) + _EPS
        and min(a[1], b[1]) - _EPS <= p[1] <= max(a[1], b[1]) + _EPS
    )


def segments_touch(a: Point, b: Point, c: Point, d: Point) -> bool:
    """True when the closed segments ab and cd share at least one point."""
    scale = max(1.0, *(abs(v) for v in (*a, *b, *c, *d)))
    tol = _EPS * scale * scale
    o1, o2 = _orient(a, b, c), _orient(a, b, d)
    o3, o4 = _orient(c, d, a), _orient(c, d, b)
    if ((o1 > tol and o2 < -tol) or (o1 < -tol and o2 > tol)) and (
        (o3 > tol and o4 < -tol) or (o3 < -tol and o4 > tol)
    ):
        return True
    return (
        (abs(o1) <= tol and _on_segment(a, b, c))
        or (abs(o2) <= tol and _on_segment(a, b, d))
        or (abs(o3) <= tol and _on_segment(c, d, a))
        or (abs(o4) <= tol and _on_segment(c, d, b))
    )


def self_intersection(polygon: Sequence[Point]) -> tuple[int, int] | None:
    """First pair of edges (i, j), i < j, of the closed polygon that cross or touch other than at
    the vertex they legitimately share; None for a simple polygon.  Edge i runs from vertex i to
    vertex i + 1."""
    pts = [(float(x), float(y)) for x, y in polygon]
    n = len(pts)
    for i in range(n):
        a, b = pts[i], pts[(i + 1) % n]
        for j in range(i + 1, n):
            c, d = pts[j], pts[(j + 1) % n]
            adjacent = j == i + 1 or (i == 0 and j == n - 1)
            if adjacent:
                # Adjacent edges share one vertex; they are bad only if they fold back on
                # each other (collinear and overlapping beyond the shared vertex).
                shared = b if j == i + 1 else a
                other_i = a if j == i + 1 else b
                other_j = d if j == i + 1 else c
                if abs(_orient(other_i, shared, other_j)) <= _EPS * max(
                    1.0, *(abs(v) for v in (*other_i, *shared, *other_j))
                ) ** 2 and (
                    (other_j[0] - shared[0]) * (other_i[0] - shared[0])
                    + (other_j[1] - shared[1]) * (other_i[1] - shared[1])
                    > 0.0
                ):
                    return (i, j)
                continue
            if segments_touch(a, b, c, d):
                return (i, j)
    return None


def point_in_polygon(p: Point, polygon: Sequence[Point]) -> bool:
    """Even-odd rule; points exactly on the boundary may go either way (callers check the
    distance to the boundary separately)."""
    x, y = p
    inside = False
    n = len(polygon)
    for i in range(n):
        x1, y1 = polygon[i]
        x2, y2 = polygon[(i + 1) % n]
        if (y1 > y) != (y2 > y):
            xc = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
            if xc > x:
                inside = not inside
    return inside


def point_segment_distances(points: FloatArray, segments: FloatArray) -> FloatArray:
    """Distances from each point (m, 2) to each segment (s, 4): shape (m, s)."""
    ax, ay = segments[:, 0], segments[:, 1]
    ex, ey = segments[:, 2] - ax, segments[:, 3] - ay
    l2 = ex * ex + ey * ey
    safe_l2 = np.where(l2 > 0.0, l2, 1.0)
    wx = points[:, 0:1] - ax
    wy = points[:, 1:2] - ay
    t = np.clip((wx * ex + wy * ey) / safe_l2, 0.0, 1.0)
    t = np.where(l2 > 0.0, t, 0.0)
    dx = wx - t * ex
    dy = wy - t * ey
    d: FloatArray = np.hypot(dx, dy)
    return d


def min_distance_to_segments(point: Point, segments: FloatArray) -> tuple[float, int]:
    """Smallest distance from a point to any segment and the index of that segment."""
    d = point_segment_distances(np.asarray([point], dtype=np.float64), segments)[0]
    i = int(np.argmin(d))
    return float(d[i]), i

"""World files: the pinned YAML format, its validation and the built-in worlds.

Format (all lengths in metres, angles in degrees)::

    name: l-room
    walls:              # closed polygons: the outer boundary first, then obstacles
      - [[0, 0], [10, 0], [10, 4], [5, 4], [5, 8], [0, 8]]
      - [[3, 2], [4, 2], [4, 2.5], [3, 2.5]]
    segments: []        # optional open polylines (thin walls)
    start: {x: 0.6, y: 2.0, heading_deg: 90}   # heading counter-clockwise from +x

Every polygon edge and polyline edge becomes a wall of radius :data:`WALL_RADIUS_M` centred on
the edge.  A polygon may repeat its first vertex at the end; the repeat is dropped.

Validation rejects, each with a one-line :class:`WorldError` ``file:line:col: what — how to fix``:
YAML syntax errors, duplicate keys, unknown keys, missing keys, wrong types, non-finite numbers,
polygons with fewer than 3 distinct points, zero-length edges, self-intersecting polygons,
obstacles (or thin walls) that are not inside the outer boundary, and a start pose outside the
boundary, inside an obstacle, or whose clearance to the nearest wall surface is smaller than the
robot radius.  Obstacles may overlap each other.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from wallspec.sim.geometry import (
    FloatArray,
    Point,
    closed_edges,
    min_distance_to_segments,
    open_edges,
    point_in_polygon,
    segments_touch,
    self_intersection,
)
from wallspec.sim.robot import DEFAULT_ROBOT_RADIUS_M
from wallspec.spec import yamlsafe
from wallspec.spec.errors import Refusal, SpecError
from wallspec.spec.validation import Placed, placed_errors
from wallspec.spec.yamlsafe import Positions

#: Half-thickness of every wall (walls are 4 cm thick, centred on the polygon edges).
WALL_RADIUS_M = 0.02

WORLDS_DIR = Path(__file__).with_name("worlds")

_MIN_EDGE_M = 1e-6


class WorldError(Refusal):
    """An invalid world, at its file, line and column.  ``str(err)`` is one line:
    ``file:line:col: what — how to fix``."""


@dataclass(frozen=True)
class Pose:
    x: float
    y: float
    heading_deg: float

    @property
    def heading_rad(self) -> float:
        return math.radians(self.heading_deg)


@dataclass(frozen=True)
class World:
    """A validated world.  ``walls[0]`` is the outer boundary, ``walls[1:]`` the obstacles."""

    name: str
    walls: tuple[tuple[Point, ...], ...]
    segments: tuple[tuple[Point, ...], ...]
    start: Pose
    source: str = field(default="<memory>", compare=False)

    @property
    def boundary(self) -> tuple[Point, ...]:
        return self.walls[0]

    @property
    def obstacles(self) -> tuple[tuple[Point, ...], ...]:
        return self.walls[1:]

    def wall_segments(self) -> FloatArray:
        """Every wall edge (polygon edges, then polyline edges) as rows (ax, ay, bx, by)."""
        parts = [closed_edges(p) for p in self.walls] + [open_edges(s) for s in self.segments]
        return np.vstack(parts) if parts else np.zeros((0, 4))

    def with_start(self, start: Pose) -> World:
        return World(self.name, self.walls, self.segments, start, self.source)


# --------------------------------------------------------------------------------------------
# YAML -> plain data with marks

_Loc = tuple[int | str, ...]


@dataclass
class _Marks:
    """Positions of a world document's nodes (from the shared safe YAML reader)."""

    source: str
    positions: Positions

    def at(self, loc: Sequence[int | str], *, key: bool = False) -> tuple[int, int]:
        """1-based (line, col) of the node at ``loc``; for a key, of the key itself; falls
        back to the closest enclosing node."""
        where = self.positions.key_of(tuple(loc)) if key else self.positions.of(tuple(loc))
        return where.line, where.col

    def error(self, loc: Sequence[int | str], what: str, fix: str, *, key: bool = False) -> WorldError:
        line, col = self.at(loc, key=key)
        return WorldError(what, fix, file=self.source, line=line, col=col)


# --------------------------------------------------------------------------------------------
# Schema (types only; geometry is checked afterwards)

# Rooms are metres across; a bound keeps the geometry's arithmetic far from overflow.
MAX_COORDINATE_M = 10_000.0
_Num = Annotated[float, Field(allow_inf_nan=False, ge=-MAX_COORDINATE_M, le=MAX_COORDINATE_M)]
_PointModel = Annotated[list[_Num], Field(min_length=2, max_length=2)]


class _StartModel(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)
    x: _Num
    y: _Num
    heading_deg: _Num


class _WorldModel(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)
    # Names end up in file names (plots, reports), so they are kept to a safe alphabet.
    name: Annotated[str, Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")]
    walls: Annotated[list[list[_PointModel]], Field(min_length=1)]
    segments: list[Annotated[list[_PointModel], Field(min_length=2)]] = Field(default_factory=list)
    start: _StartModel


_ALLOWED: dict[_Loc, str] = {
    (): "name, walls, segments, start",
    ("start",): "x, y, heading_deg",
}


def _where(loc: _Loc) -> str:
    if not loc:
        return "the document"
    head = loc[0]
    if head in ("walls", "segments") and len(loc) >= 2:
        kind = "polygon" if head == "walls" else "polyline"
        s = f"{head}[{loc[1]}] ({kind})"
        if len(loc) >= 3:
            s += f" point {loc[2]}"
        if len(loc) >= 4:
            s += f" {'xy'[int(loc[3])] if loc[3] in (0, 1) else loc[3]}"
        return s
    return ".".join(str(p) for p in loc)


def _pydantic_error(err: ValidationError, data: Any, marks: _Marks) -> WorldError:
    """The first of pydantic's errors, in the world format's words."""

    def order(placed: Placed) -> tuple[bool, tuple[int, int]]:
        # A wrong or misspelt key explains a "missing" one, so report those first.
        return placed.err["type"] == "missing", marks.at(placed.path)

    first = min(placed_errors(err, data, marks.positions), key=order)
    what, fix = _worded(first.path, first.err)
    return WorldError(what, fix, file=marks.source, line=first.where.line, col=first.where.col)


def _worded(loc: _Loc, e: Any) -> tuple[str, str]:
    """(what, fix) for a pydantic error ``e`` about the node at ``loc``."""
    kind = e["type"]
    where = _where(loc)
    got = e.get("input")
    ctx = e.get("ctx") or {}
    if kind == "missing":
        parent = loc[:-1]
        return (
            f"missing key '{loc[-1]}' in {_where(parent)}",
            f"add `{loc[-1]}:` (required keys here: {_ALLOWED.get(parent, '?')})",
        )
    if kind == "extra_forbidden":
        parent = loc[:-1]
        return (
            f"unknown key '{loc[-1]}' in {_where(parent)}",
            f"remove it or fix its spelling (allowed: {_ALLOWED.get(parent, '?')})",
        )
    if kind in ("greater_than_equal", "less_than_equal"):
        return (
            f"{where} is {got!r}, beyond ±{MAX_COORDINATE_M:g} m",
            "give coordinates in metres, as a room is drawn",
        )
    if kind in ("float_type", "finite_number", "float_parsing"):
        what = "a non-finite number" if kind == "finite_number" else f"{got!r}"
        return (
            f"{where} must be a finite number, got {what}",
            "write a plain number such as 1.5 (no quotes, no true/false)",
        )
    if kind in ("string_type", "string_too_short", "string_pattern_mismatch"):
        return (
            f"{where} must be a word of letters, digits, '-', '_' or '.', got {got!r}",
            "write a name such as `name: my-room`",
        )
    if kind in ("list_type", "tuple_type"):
        return (
            f"{where} must be a list, got {type(got).__name__}",
            "write it as a YAML list, e.g. [[0, 0], [1, 0], [1, 1]]",
        )
    if kind in ("model_type", "dict_type", "model_attributes_type"):
        return (
            f"{where} must be a mapping, got {type(got).__name__}",
            "write it as `key: value` pairs, e.g. {x: 1, y: 1, heading_deg: 0}",
        )
    if kind in ("too_short", "too_long"):
        n = ctx.get("actual_length")
        if len(loc) == 3:
            return f"{where} has {n} coordinates, a point needs exactly 2", "write each point as [x, y]"
        if loc == ("walls",):
            return "walls is empty", "give at least the outer boundary polygon"
        if len(loc) == 2 and loc[0] == "walls":
            return f"{where} has {n} points, a polygon needs at least 3", "add vertices, or remove the polygon"
        if len(loc) == 2 and loc[0] == "segments":
            return f"{where} has {n} points, a polyline needs at least 2", "add points, or remove the polyline"
    return f"{where}: {e['msg']}", "fix the value to match the world format"


# --------------------------------------------------------------------------------------------
# Geometry checks


def _dedupe_closing(points: list[Point]) -> list[Point]:
    if len(points) >= 2 and points[0] == points[-1]:
        return points[:-1]
    return points


def _check_edges(pts: Sequence[Point], closed: bool, loc: _Loc, marks: _Marks) -> None:
    n = len(pts)
    for i in range(n if closed else n - 1):
        a, b = pts[i], pts[(i + 1) % n]
        if math.hypot(b[0] - a[0], b[1] - a[1]) < _MIN_EDGE_M:
            raise marks.error(
                (*loc, (i + 1) % n),
                f"{_where(loc)} repeats point {i} at point {(i + 1) % n}",
                "remove the duplicate point (zero-length wall)",
            )


def _check_world(data: dict[str, Any], marks: _Marks, robot_radius_m: float) -> World:
    walls: list[list[Point]] = []
    for wi, poly in enumerate(data["walls"]):
        pts = _dedupe_closing([(float(x), float(y)) for x, y in poly])
        loc: _Loc = ("walls", wi)
        if len(pts) < 3:
            raise marks.error(
                loc,
                f"{_where(loc)} has {len(pts)} distinct points, a polygon needs at least 3",
                "add vertices, or remove the polygon",
            )
        _check_edges(pts, True, loc, marks)
        hit = self_intersection(pts)
        if hit is not None:
            i, j = hit
            raise marks.error(
                (*loc, j),
                f"{_where(loc)} self-intersects: edge {i}->{(i + 1) % len(pts)} meets edge {j}->{(j + 1) % len(pts)}",
                "reorder or move the vertices so the outline does not cross itself",
            )
        walls.append(pts)
    segs: list[list[Point]] = []
    for si, line in enumerate(data.get("segments", [])):
        pts = [(float(x), float(y)) for x, y in line]
        _check_edges(pts, False, ("segments", si), marks)
        segs.append(pts)

    boundary = walls[0]
    bedges = closed_edges(boundary)
    for wi, poly in enumerate(walls[1:], start=1):
        _check_inside(poly, True, boundary, bedges, ("walls", wi), marks, allow_touch=False)
    for si, line in enumerate(segs):
        _check_inside(line, False, boundary, bedges, ("segments", si), marks, allow_touch=True)

    s = data["start"]
    start = Pose(float(s["x"]), float(s["y"]), float(s["heading_deg"]))
    world = World(
        name=data["name"],
        walls=tuple(tuple(p) for p in walls),
        segments=tuple(tuple(p) for p in segs),
        start=start,
        source=marks.source,
    )
    _check_start(world, marks, robot_radius_m)
    return world


def _check_inside(
    pts: Sequence[Point],
    closed: bool,
    boundary: Sequence[Point],
    bedges: FloatArray,
    loc: _Loc,
    marks: _Marks,
    *,
    allow_touch: bool,
) -> None:
    kind = "obstacle" if closed else "thin wall"
    for i, p in enumerate(pts):
        d, _ = min_distance_to_segments(p, bedges)
        on_boundary = d <= 1e-9
        if on_boundary and not allow_touch:
            raise marks.error(
                (*loc, i),
                f"{kind} {_where(loc)} point {i} lies on the outer boundary",
                "move the obstacle fully inside walls[0] (or make it part of the boundary)",
            )
        if not on_boundary and not point_in_polygon(p, boundary):
            raise marks.error(
                (*loc, i),
                f"{kind} {_where(loc)} point {i} {list(p)} is outside the outer boundary",
                "move it inside walls[0]; the outer boundary must be listed first",
            )
    n = len(pts)
    for i in range(n if closed else n - 1):
        a, b = pts[i], pts[(i + 1) % n]
        for e in bedges:
            c, d_ = (float(e[0]), float(e[1])), (float(e[2]), float(e[3]))
            if segments_touch(a, b, c, d_):
                if allow_touch and (_near(a, c, d_) or _near(b, c, d_)):
                    continue
                raise marks.error(
                    (*loc, i),
                    f"{kind} {_where(loc)} edge {i} crosses the outer boundary",
                    "move it fully inside walls[0]",
                )


def _near(p: Point, a: Point, b: Point) -> bool:
    d, _ = min_distance_to_segments(p, np.asarray([[a[0], a[1], b[0], b[1]]]))
    return d <= 1e-9


def _check_start(world: World, marks: _Marks, robot_radius_m: float) -> None:
    s = world.start
    p = (s.x, s.y)
    loc: _Loc = ("start",)
    if not point_in_polygon(p, world.boundary):
        raise marks.error(loc, f"start ({s.x}, {s.y}) is outside the outer boundary", "put the start inside walls[0]")
    for wi, poly in enumerate(world.obstacles, start=1):
        if point_in_polygon(p, poly):
            raise marks.error(
                loc, f"start ({s.x}, {s.y}) is inside obstacle walls[{wi}]", "move the start into free space"
            )
    d, _ = min_distance_to_segments(p, world.wall_segments())
    clearance = d - WALL_RADIUS_M
    if clearance < robot_radius_m:
        raise marks.error(
            loc,
            f"start ({s.x}, {s.y}) is {clearance:.3f} m from the nearest wall surface, "
            f"less than the robot radius {robot_radius_m} m",
            f"move the start at least {robot_radius_m} m away from every wall",
        )


# --------------------------------------------------------------------------------------------
# Public API


def parse_world(text: str, source: str = "<string>", *, robot_radius_m: float = DEFAULT_ROBOT_RADIUS_M) -> World:
    """Parse and validate a world from YAML text; ``source`` names it in error messages."""
    return _parse(text.encode("utf-8", "surrogatepass"), source, robot_radius_m)


def _parse(raw: bytes, source: str, robot_radius_m: float) -> World:
    try:
        document = yamlsafe.parse(raw, source, example="sim/worlds/simple_room.yaml")
    except SpecError as e:  # the reader's problems, in the world's error type
        raise _reader_problem(e, source) from None
    marks = _Marks(source, document.positions)
    data = document.data
    if not isinstance(data, dict):
        raise marks.error(
            (),
            f"the document must be a mapping, got {type(data).__name__}",
            "write `name:`, `walls:` and `start:` at the top level",
        )
    try:
        _WorldModel.model_validate(data)
    except ValidationError as exc:
        raise _pydantic_error(exc, data, marks) from None
    return _check_world(data, marks, robot_radius_m)


def load_world(path: str | Path, *, robot_radius_m: float = DEFAULT_ROBOT_RADIUS_M) -> World:
    """Load and validate a world file."""
    p = Path(path)
    try:
        raw = yamlsafe.read_capped(p, str(p))
    except SpecError as e:
        raise _reader_problem(e, str(p)) from None
    return _parse(raw, str(p), robot_radius_m)


def _reader_problem(error: SpecError, source: str) -> WorldError:
    """The shared YAML reader's first problem, in the world's error type."""
    first = error.problems[0]
    return WorldError(first.what, first.fix, file=source, line=first.location.line, col=first.location.col)


def builtin_world_names() -> tuple[str, ...]:
    """Names of the worlds shipped in ``sim/worlds``."""
    return tuple(sorted(p.stem for p in WORLDS_DIR.glob("*.yaml")))


def builtin_world(name: str, *, robot_radius_m: float = DEFAULT_ROBOT_RADIUS_M) -> World:
    """A built-in world by name (``corners``, ``irregular``, ``central_wall``, ``simple_room``,
    ``complex_room``)."""
    path = WORLDS_DIR / f"{name}.yaml"
    if not path.is_file():
        raise KeyError(f"no built-in world {name!r}; known: {', '.join(builtin_world_names())}")
    return load_world(path, robot_radius_m=robot_radius_m)


def resolve_world(name_or_path: str, *, robot_radius_m: float = DEFAULT_ROBOT_RADIUS_M) -> World:
    """A built-in world name, or else a path to a world file."""
    if name_or_path in builtin_world_names():
        return builtin_world(name_or_path, robot_radius_m=robot_radius_m)
    return load_world(name_or_path, robot_radius_m=robot_radius_m)


def validate_world(world: World, *, robot_radius_m: float = DEFAULT_ROBOT_RADIUS_M) -> World:
    """Validate an in-memory world (e.g. a generated one) by round-tripping it through the
    file format, so that exactly the same rules apply."""
    return parse_world(dump_world(world), world.source, robot_radius_m=robot_radius_m)


def _fmt(v: float) -> str:
    r = round(float(v), 6)
    return str(int(r)) if r == int(r) else repr(r)


def _fmt_points(pts: Iterable[Point]) -> str:
    return "[" + ", ".join(f"[{_fmt(x)}, {_fmt(y)}]" for x, y in pts) + "]"


def dump_world(world: World) -> str:
    """The world in the pinned YAML format (coordinates rounded to 1 µm)."""
    lines = [f"name: {world.name}", "walls:"]
    lines += [f"  - {_fmt_points(p)}" for p in world.walls]
    if world.segments:
        lines.append("segments:")
        lines += [f"  - {_fmt_points(s)}" for s in world.segments]
    else:
        lines.append("segments: []")
    s = world.start
    lines.append(f"start: {{x: {_fmt(s.x)}, y: {_fmt(s.y)}, heading_deg: {_fmt(s.heading_deg)}}}")
    return "\n".join(lines) + "\n"

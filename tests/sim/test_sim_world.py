"""World files: the pinned format, one test per kind of invalid world, built-in worlds."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from wallspec.sim.robot import DEFAULT_ROBOT_RADIUS_M
from wallspec.sim.world import (
    WorldError,
    builtin_world,
    builtin_world_names,
    dump_world,
    load_world,
    parse_world,
    resolve_world,
)

PINNED_EXAMPLE = """\
name: l-room
walls:              # closed polygons in metres: the outer boundary first, then obstacles
  - [[0, 0], [10, 0], [10, 4], [5, 4], [5, 8], [0, 8]]
  - [[3, 2], [4, 2], [4, 2.5], [3, 2.5]]
segments: []        # optional open polylines (thin walls)
start: {x: 0.6, y: 2.0, heading_deg: 90}   # heading counter-clockwise from +x
"""

ONE_LINE = re.compile(r"^(?P<file>[^\n]+?):(?P<line>\d+):(?P<col>\d+): (?P<what>[^\n]+) — (?P<fix>[^\n]+)$")


def test_pinned_example_loads() -> None:
    w = parse_world(PINNED_EXAMPLE, "l-room.yaml")
    assert w.name == "l-room"
    assert len(w.walls) == 2 and w.segments == ()
    assert w.start.heading_deg == 90.0
    assert w.wall_segments().shape == (10, 4)


def test_segments_are_optional_and_closing_vertex_may_repeat() -> None:
    w = parse_world(
        "name: r\nwalls:\n  - [[0, 0], [4, 0], [4, 3], [0, 3], [0, 0]]\nstart: {x: 1, y: 1, heading_deg: 0}\n"
    )
    assert len(w.boundary) == 4


def check(text: str, line: int, col: int, *words: str, source: str = "bad.yaml") -> WorldError:
    with pytest.raises(WorldError) as info:
        parse_world(text, source)
    msg = str(info.value)
    m = ONE_LINE.match(msg)
    assert m is not None, msg
    assert (m["file"], int(m["line"]), int(m["col"])) == (source, line, col), msg
    for w in words:
        assert w in msg, msg
    return info.value


BOX = "[[0, 0], [8, 0], [8, 6], [0, 6]]"
START = "start: {x: 1, y: 3, heading_deg: 90}"


def test_yaml_syntax_error() -> None:
    check("name: x\nwalls: [[0, 0], [1, 0]\n" + START + "\n", 3, 1, "YAML syntax error")


def test_empty_file() -> None:
    check("", 1, 1, "no YAML document")


def test_document_not_a_mapping() -> None:
    check("- 1\n- 2\n", 1, 1, "must be a mapping")


def test_duplicate_key() -> None:
    check(f"name: x\nwalls:\n  - {BOX}\nname: y\n{START}\n", 4, 1, "duplicate key 'name'")


def test_unknown_key() -> None:
    check(f"name: x\nwalls:\n  - {BOX}\n{START}\ncolour: red\n", 5, 1, "unknown key 'colour'")


def test_unknown_key_in_start() -> None:
    check(
        f"name: x\nwalls:\n  - {BOX}\nstart: {{x: 1, y: 3, heading: 90}}\n",
        4,
        21,
        "unknown key 'heading'",
        "heading_deg",
    )


def test_missing_key() -> None:
    check(f"name: x\nwalls:\n  - {BOX}\n", 1, 1, "missing key 'start'")


def test_coordinate_is_a_string() -> None:
    check(
        f"name: x\nwalls:\n  - [[0, 0], [8, '0'], [8, 6], [0, 6]]\n{START}\n",
        3,
        18,
        "walls[0] (polygon) point 1 y",
        "finite number",
    )


def test_coordinate_is_a_bool() -> None:
    check(f"name: x\nwalls:\n  - {BOX}\nstart: {{x: true, y: 3, heading_deg: 90}}\n", 4, 12, "start.x")


def test_coordinate_is_not_finite() -> None:
    check(f"name: x\nwalls:\n  - [[0, 0], [.inf, 0], [8, 6]]\n{START}\n", 3, 15, "non-finite")


def test_name_wrong_type() -> None:
    check(f"name: 12\nwalls:\n  - {BOX}\n{START}\n", 1, 7, "name")


def test_name_unsafe_for_file_names() -> None:
    check(f"name: ../up\nwalls:\n  - {BOX}\n{START}\n", 1, 7, "letters, digits")


def test_walls_empty() -> None:
    check(f"name: x\nwalls: []\n{START}\n", 2, 8, "walls is empty")


def test_polygon_with_fewer_than_three_points() -> None:
    check(
        f"name: x\nwalls:\n  - {BOX}\n  - [[1, 1], [2, 2]]\n{START}\n",
        4,
        5,
        "walls[1] (polygon) has 2 distinct points",
        "at least 3",
    )


def test_polygon_degenerate_after_closing_vertex() -> None:
    check(f"name: x\nwalls:\n  - {BOX}\n  - [[1, 1], [2, 2], [1, 1]]\n{START}\n", 4, 5, "2 distinct points")


def test_point_with_three_coordinates() -> None:
    check(f"name: x\nwalls:\n  - [[0, 0], [8, 0, 1], [8, 6]]\n{START}\n", 3, 14, "point 1 has 3 coordinates")


def test_zero_length_edge() -> None:
    check(f"name: x\nwalls:\n  - [[0, 0], [8, 0], [8, 0], [8, 6], [0, 6]]\n{START}\n", 3, 22, "repeats point")


def test_self_intersecting_polygon() -> None:
    # A bow tie: edge 1 ([8, 0] -> [0, 6]) crosses edge 3 ([8, 6] -> [0, 0]).
    check(
        f"name: x\nwalls:\n  - [[0, 0], [8, 0], [0, 6], [8, 6]]\n{START}\n",
        3,
        30,
        "self-intersects",
        "edge 1->2 meets edge 3->0",
    )


def test_self_intersecting_obstacle() -> None:
    check(
        f"name: x\nwalls:\n  - {BOX}\n  - [[3, 3], [4, 3], [3, 4], [4, 4]]\n{START}\n",
        4,
        30,
        "walls[1] (polygon) self-intersects",
    )


def test_obstacle_outside_boundary() -> None:
    check(f"name: x\nwalls:\n  - {BOX}\n  - [[9, 1], [10, 1], [10, 2]]\n{START}\n", 4, 6, "outside the outer boundary")


def test_obstacle_crossing_boundary() -> None:
    check(
        f"name: x\nwalls:\n  - {BOX}\n  - [[7, 1], [9, 1], [7, 2]]\n{START}\n", 4, 14, "point 1 [9.0, 1.0] is outside"
    )


def test_obstacle_edge_crossing_boundary_notch() -> None:
    # All obstacle vertices are inside the U-shaped boundary, but an edge crosses its notch.
    u = "[[0, 0], [8, 0], [8, 6], [5, 6], [5, 2], [3, 2], [3, 6], [0, 6]]"
    check(
        f"name: x\nwalls:\n  - {u}\n  - [[2, 4], [6, 4], [6, 5], [2, 5]]\n{START}\n", 4, 6, "crosses the outer boundary"
    )


def test_thin_wall_outside_boundary() -> None:
    check(f"name: x\nwalls:\n  - {BOX}\nsegments:\n  - [[1, 1], [9, 1]]\n{START}\n", 5, 14, "thin wall", "outside")


def test_start_outside_boundary() -> None:
    check(f"name: x\nwalls:\n  - {BOX}\nstart: {{x: 9, y: 3, heading_deg: 0}}\n", 4, 8, "outside the outer boundary")


def test_start_inside_obstacle() -> None:
    check(
        f"name: x\nwalls:\n  - {BOX}\n  - [[3, 2], [5, 2], [5, 4], [3, 4]]\nstart: {{x: 4, y: 3, heading_deg: 0}}\n",
        5,
        8,
        "inside obstacle walls[1]",
    )


def test_start_closer_to_a_wall_than_the_robot_radius() -> None:
    err = check(
        f"name: x\nwalls:\n  - {BOX}\nstart: {{x: 0.15, y: 3, heading_deg: 90}}\n", 4, 8, "less than the robot radius"
    )
    assert f"{DEFAULT_ROBOT_RADIUS_M}" in err.fix


def test_start_clearance_uses_the_given_radius() -> None:
    text = f"name: x\nwalls:\n  - {BOX}\nstart: {{x: 0.5, y: 3, heading_deg: 90}}\n"
    parse_world(text)
    with pytest.raises(WorldError, match=r"robot radius 0\.5"):
        parse_world(text, robot_radius_m=0.5)


def test_load_world_names_the_file(tmp_path: Path) -> None:
    p = tmp_path / "room.yaml"
    p.write_text(f"name: x\nwalls:\n  - {BOX}\n  - [[1, 1], [2, 2]]\n{START}\n")
    with pytest.raises(WorldError) as info:
        load_world(p)
    assert str(info.value).startswith(f"{p}:4:5: ")
    with pytest.raises(WorldError, match="cannot read"):
        load_world(tmp_path / "missing.yaml")


PINNED_NAMES = ("central_wall", "complex_room", "corners", "irregular", "simple_room")


def test_builtin_worlds() -> None:
    assert builtin_world_names() == PINNED_NAMES
    for name in PINNED_NAMES:
        w = builtin_world(name)
        assert w.name == name
        assert resolve_world(name) == w
    with pytest.raises(KeyError):
        builtin_world("nope")


@pytest.mark.parametrize("name", PINNED_NAMES)
def test_dump_round_trips(name: str) -> None:
    w = builtin_world(name)
    assert parse_world(dump_world(w)) == w

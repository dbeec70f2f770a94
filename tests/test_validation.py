"""The one translation of pydantic's errors into document positions, which the spec loader and
the world loader both word in their own terms: a missing key at the mapping that lacks it, an
unknown key at the key, a bad value at the value."""

from __future__ import annotations

from typing import Any

import pytest
from pydantic import BaseModel, ConfigDict, ValidationError

from wallspec.sim.world import WorldError, parse_world
from wallspec.spec.validation import document_path, placed_errors
from wallspec.spec.yamlsafe import parse


class Point(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)
    x: float
    y: float


class Shape(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)
    name: str
    points: list[Point]


TEXT = """name: square
points:
  - {x: 0, y: 0}
  - {x: 1}
  - {x: 1, y: 1, z: 2}
  - {x: "one", y: 1}
"""


def placed(text: str) -> list[tuple[Any, int, int, str]]:
    document = parse(text.encode(), "shape.yaml")
    with pytest.raises(ValidationError) as caught:
        Shape.model_validate(document.data)
    found = placed_errors(caught.value, document.data, document.positions)
    return [(p.path, p.where.line, p.where.col, p.err["type"]) for p in found]


def test_each_error_is_placed_at_its_mapping_key_or_value() -> None:
    assert placed(TEXT) == [
        (("points", 1, "y"), 4, 5, "missing"),  # at the mapping that lacks it
        (("points", 2, "z"), 5, 18, "extra_forbidden"),  # at the key
        (("points", 3, "x"), 6, 9, "float_type"),  # at the value
    ]


def test_a_document_path_follows_the_data_and_marks_a_key_error() -> None:
    data = {"table": {1: ["a", "b"]}}
    assert document_path(data, ("table", "1", 1)) == (("table", 1, 1), False)  # a YAML int key
    assert document_path(data, ("table", "[key]")) == (("table",), True)
    assert document_path(data, ("table", "function-after[check]", "1", 0)) == (("table", 1, 0), False)


@pytest.mark.parametrize(
    "world,line,col",
    [
        ("name: r\nwalls: [[[0, 0], [4, 0], [4, 4]]]\nstart: {x: 1, y: 1}\n", 3, 8),
        ("name: r\nwalls: [[[0, 0], [4, 0], [4, 4]]]\nstart: {x: 1, y: 1, heading_deg: 0, z: 0}\n", 3, 37),
        ("name: r\nwalls: [[[0, 0], [4, 0], [4, true]]]\nstart: {x: 1, y: 1, heading_deg: 0}\n", 2, 30),
    ],
    ids=["missing", "unknown", "wrong type"],
)
def test_the_world_loader_places_its_errors_the_same_way(world: str, line: int, col: int) -> None:
    with pytest.raises(WorldError) as caught:
        parse_world(world, "room.yaml")
    assert (caught.value.line, caught.value.col) == (line, col), str(caught.value)

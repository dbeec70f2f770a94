"""Bounded fuzzing of the loader and checker, and of world files: mutated valid inputs are
accepted, or refused with well-formed one-line problems, never with another exception.
`tests/fuzz/run.py` runs the same strategies for as long as asked."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings

from tests.fuzz.mutations import (
    ERROR_LINE,
    WORLDS,
    check_spec_file,
    check_world_file,
    spec_mutations,
    world_mutations,
)
from wallspec.sim.world import WorldError, load_world

FUZZ = settings(
    max_examples=150,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
HAS_WORLDS = WORLDS.is_dir()
# Inputs that once broke the world loader (found by the world fuzzing): now clean errors.
FORMER_WORLD_BUGS = {
    "overflow_on_huge_coordinate": (
        b"name: r\nwalls:\n  - [[1e300, 0], [9, 0], [10, 8], [0, 6]]\nstart: {x: 5, y: 3, heading_deg: 0}\n"
    ),
    "line_separator_in_message": (
        b'name: r\nwalls:\n  - [[0, 0], [9, 0], [9, 8], [0, 8]]\nstart: {x: 5, y: 3, heading_deg: 0}\n"s\\u2028x": []\n'
    ),
}


@pytest.fixture(scope="module")
def scratch(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("fuzz")


@pytest.mark.slow
@FUZZ
@given(spec_mutations())
def test_mutated_spec_is_accepted_or_refused_cleanly(scratch: Path, content: bytes) -> None:
    path = scratch / "spec.yaml"
    path.write_bytes(content)
    check_spec_file(path)


@pytest.mark.skipif(not HAS_WORLDS, reason="no sim/worlds to mutate")
@FUZZ
@given(world_mutations())
def test_mutated_world_is_accepted_or_refused_cleanly(scratch: Path, content: bytes) -> None:
    path = scratch / "world.yaml"
    path.write_bytes(content)
    check_world_file(path)


@pytest.mark.skipif(not HAS_WORLDS, reason="no sim/worlds")
@pytest.mark.parametrize("name", sorted(FORMER_WORLD_BUGS))
def test_former_world_bug_is_a_clean_error(tmp_path: Path, name: str) -> None:
    path = tmp_path / "world.yaml"
    path.write_bytes(FORMER_WORLD_BUGS[name])
    with pytest.raises(WorldError) as caught:
        load_world(path)
    assert len(str(caught.value).splitlines()) == 1 and ERROR_LINE.match(str(caught.value))


def test_world_alias_bomb_is_refused_quickly(tmp_path: Path) -> None:
    levels = ["a0: &a0 [[0, 0], [1, 0], [1, 1]]"] + [
        f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 9)}]" for i in range(1, 9)
    ]
    path = tmp_path / "bomb.yaml"
    path.write_text("\n".join(levels) + "\n")
    with pytest.raises(WorldError, match="anchor"):
        load_world(path)

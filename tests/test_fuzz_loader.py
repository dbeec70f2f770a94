"""Bounded fuzzing of the loader and checker, and of world files: mutated valid inputs are
accepted, or refused with well-formed one-line problems, never with another exception.
`tests/fuzz/run.py` runs the same strategies for as long as asked."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings

from tests.fuzz.mutations import WORLDS, check_spec_file, check_world_file, spec_mutations, world_mutations

FUZZ = settings(
    max_examples=150,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
HAS_WORLDS = WORLDS.is_dir()
# Reproducers of the sim/world.py bugs that check_world_file tolerates (see _known_world_bug).
KNOWN_WORLD_BUGS = {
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
@pytest.mark.xfail(strict=True, raises=(OverflowError, AssertionError), reason="a known sim/world.py bug")
@pytest.mark.parametrize("name", sorted(KNOWN_WORLD_BUGS))
def test_known_world_bug_still_reproduces(tmp_path: Path, name: str) -> None:
    """Fails while the bug is there; once sim/world.py is fixed this XPASSes, which strict
    makes a failure: then remove the reproducer here and its entry in _known_world_bug."""
    path = tmp_path / "world.yaml"
    path.write_bytes(KNOWN_WORLD_BUGS[name])
    check_world_file(path, tolerate_known=False)

"""Bounded fuzzing of the loader and checker (and of world files): mutated valid inputs
are accepted or refused with well-formed one-line problems, never with another exception.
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


@pytest.fixture(scope="module")
def scratch(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("fuzz")


@FUZZ
@given(spec_mutations())
def test_mutated_spec_is_accepted_or_refused_cleanly(scratch: Path, content: bytes) -> None:
    path = scratch / "spec.yaml"
    path.write_bytes(content)
    check_spec_file(path)


@pytest.mark.skipif(not WORLDS.is_dir(), reason="no sim/worlds to mutate")
@FUZZ
@given(world_mutations())
def test_mutated_world_is_accepted_or_refused_cleanly(scratch: Path, content: bytes) -> None:
    path = scratch / "world.yaml"
    path.write_bytes(content)
    check_world_file(path)

"""Firmware in the loop: the generated C, built for an ATmega2560 and run in simavr,
gives the vectors' actions and final states for every step sequence."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from tests.conftest import ROOT
from wallspec.codegen.vectors import expand
from wallspec.verify.conformance import read_vectors
from wallspec.verify.firmware import FirmwareResult, run_firmware, toolchain_missing

MISSING = toolchain_missing()
pytestmark = pytest.mark.skipif(MISSING is not None, reason=MISSING or "")
GENERATED = ROOT / "generated"


@pytest.fixture(scope="module")
def vectors() -> dict[str, Any]:
    return read_vectors(GENERATED / "vectors.json")


@pytest.fixture(scope="module")
def firmware(vectors: dict[str, Any], tmp_path_factory: pytest.TempPathFactory) -> FirmwareResult:
    sequences = [expand(seq["steps"]) for seq in vectors["sequences"]]
    return run_firmware(GENERATED / "c" / "wallfollow.c", GENERATED / "c", sequences, tmp_path_factory.mktemp("fw"))


def test_simavr_actions_match_the_vectors(firmware: FirmwareResult, vectors: dict[str, Any]) -> None:
    for got, seq in zip(firmware.actions, vectors["sequences"], strict=True):
        assert got == expand(seq["actions"]), seq["name"]


def test_simavr_final_states_match_the_vectors(firmware: FirmwareResult, vectors: dict[str, Any]) -> None:
    finals = [(seq["final"]["k1"], seq["final"]["fx"]) for seq in vectors["sequences"]]
    assert firmware.final_states == finals


def test_firmware_figures_are_reported(firmware: FirmwareResult) -> None:
    # The targets themselves are checked in `make bench`; here only that the figures are real.
    assert 0 < firmware.cycles_min <= firmware.cycles_mean <= firmware.cycles_max
    assert firmware.state_bytes == 2
    assert firmware.flash_bytes > 64  # at least the 64-byte rules table
    assert firmware.ram_bytes == firmware.state_bytes  # no static RAM beyond the caller's state


def test_firmware_rejects_a_controller_that_disagrees(tmp_path: Path, vectors: dict[str, Any]) -> None:
    # A one-cell edit of the generated C must be caught by the same comparison.
    source = (GENERATED / "c" / "wallfollow.c").read_text()
    edited = source.replace(
        "{ CELL(FORWARD, FORWARD), CELL(LEFT, LEFT),", "{ CELL(FORWARD, FORWARD), CELL(RIGHT, RIGHT),", 1
    )
    assert edited != source
    (tmp_path / "wallfollow.c").write_text(edited)
    seq = next(s for s in vectors["sequences"] if s["name"] == "every_state_twice_then_each_pair")
    result = run_firmware(tmp_path / "wallfollow.c", GENERATED / "c", [expand(seq["steps"])], tmp_path / "build")
    assert result.actions[0] != expand(seq["actions"])

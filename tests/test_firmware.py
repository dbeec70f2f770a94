"""Firmware in the loop: the generated C, built for an ATmega2560 and run in simavr,
gives the vectors' actions and final states for every step sequence, and the vectors'
percepts and commands through wf_perceive_ex, wf_perceive and wf_command (with the cycles
and the flash of the perception and motion code)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from tests.conftest import ROOT
from wallspec.codegen.vectors import expand
from wallspec.report.collect import FIRMWARE_TARGETS
from wallspec.verify.conformance import read_vectors
from wallspec.verify.firmware import FirmwareResult, run_firmware, toolchain_missing
from wallspec.verify.firmware.motion import MotionFirmwareResult, run_motion_firmware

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


def test_the_decision_code_keeps_its_flash_budget_without_the_perception(
    firmware: FirmwareResult, motion_firmware: MotionFirmwareResult
) -> None:
    # Sizes are exact (no timing): the report's <= 320 B is the decision controller alone;
    # perception and motion are a figure of their own, far larger than the budget.
    assert firmware.flash_bytes <= FIRMWARE_TARGETS["flash_bytes"]
    assert firmware.flash_bytes + motion_firmware.motion_flash_bytes > FIRMWARE_TARGETS["flash_bytes"]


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


# -- perception and motion ---------------------------------------------------------------


@pytest.fixture(scope="module")
def motion_firmware(vectors: dict[str, Any], tmp_path_factory: pytest.TempPathFactory) -> MotionFirmwareResult:
    return run_motion_firmware(GENERATED / "c" / "wallfollow.c", GENERATED / "c", vectors, tmp_path_factory.mktemp("m"))


def test_simavr_percepts_match_the_vectors(motion_firmware: MotionFirmwareResult, vectors: dict[str, Any]) -> None:
    for got, case in zip(motion_firmware.percepts, vectors["perceive"], strict=True):
        assert got == case["percept"], case["name"]
    assert motion_firmware.perceive_k == [case["percept"][0] for case in vectors["perceive"]]  # one perception


def test_simavr_commands_match_the_vectors(motion_firmware: MotionFirmwareResult, vectors: dict[str, Any]) -> None:
    assert motion_firmware.commands == [(case["v"], case["omega"]) for case in vectors["command"]]


def test_motion_figures_are_reported(motion_firmware: MotionFirmwareResult, vectors: dict[str, Any]) -> None:
    full = [
        c
        for c, case in zip(motion_firmware.perceive_cycles, vectors["perceive"], strict=True)
        if len(case["ranges_mm"]) == 360
    ]
    empty = [
        c for c, case in zip(motion_firmware.perceive_cycles, vectors["perceive"], strict=True) if not case["ranges_mm"]
    ]
    # The set-up (angle wrapping, the only divisions) is paid once; every beam costs on top.
    assert 0 < max(empty) < min(full) - 360 * 20
    assert 0 < min(motion_firmware.command_cycles) <= max(motion_firmware.command_cycles)
    assert motion_firmware.motion_flash_bytes > 200


def test_firmware_rejects_a_perception_that_disagrees(tmp_path: Path, vectors: dict[str, Any]) -> None:
    source = (GENERATED / "c" / "wallfollow.c").read_text()
    edited = source.replace("if (r < 700u) {", "if (r <= 700u) {", 1)  # the threshold itself counted as near
    assert edited != source
    (tmp_path / "wallfollow.c").write_text(edited)
    result = run_motion_firmware(tmp_path / "wallfollow.c", GENERATED / "c", vectors, tmp_path / "build")
    wrong = [
        case["name"] for got, case in zip(result.percepts, vectors["perceive"], strict=True) if got != case["percept"]
    ]
    assert "all_at_threshold" in wrong

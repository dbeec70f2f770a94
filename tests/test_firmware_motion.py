"""Firmware in the loop for perception and motion: the generated wf_perceive_ex, wf_perceive
and wf_command, built for an ATmega2560 and run in simavr, give the vectors' percepts and
commands; the cycles and the flash of the perception and motion code are reported."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from tests.conftest import ROOT
from wallspec.verify.conformance import read_vectors
from wallspec.verify.firmware import toolchain_missing
from wallspec.verify.firmware.motion import MotionFirmwareResult, run_motion_firmware

MISSING = toolchain_missing()
pytestmark = pytest.mark.skipif(MISSING is not None, reason=MISSING or "")
GENERATED = ROOT / "generated"


@pytest.fixture(scope="module")
def vectors() -> dict[str, Any]:
    return read_vectors(GENERATED / "vectors.json")


@pytest.fixture(scope="module")
def firmware(vectors: dict[str, Any], tmp_path_factory: pytest.TempPathFactory) -> MotionFirmwareResult:
    return run_motion_firmware(GENERATED / "c" / "wallfollow.c", GENERATED / "c", vectors, tmp_path_factory.mktemp("m"))


def test_simavr_percepts_match_the_vectors(firmware: MotionFirmwareResult, vectors: dict[str, Any]) -> None:
    for got, case in zip(firmware.percepts, vectors["perceive"], strict=True):
        assert got == case["percept"], case["name"]
    assert firmware.perceive_k == [case["percept"][0] for case in vectors["perceive"]]  # one perception


def test_simavr_commands_match_the_vectors(firmware: MotionFirmwareResult, vectors: dict[str, Any]) -> None:
    assert firmware.commands == [(case["v"], case["omega"]) for case in vectors["command"]]


def test_motion_figures_are_reported(firmware: MotionFirmwareResult, vectors: dict[str, Any]) -> None:
    full = [
        c
        for c, case in zip(firmware.perceive_cycles, vectors["perceive"], strict=True)
        if len(case["ranges_mm"]) == 360
    ]
    empty = [c for c, case in zip(firmware.perceive_cycles, vectors["perceive"], strict=True) if not case["ranges_mm"]]
    # The set-up (angle wrapping, the only divisions) is paid once; every beam costs on top.
    assert 0 < max(empty) < min(full) - 360 * 20
    assert 0 < min(firmware.command_cycles) <= max(firmware.command_cycles)
    assert firmware.motion_flash_bytes > 200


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

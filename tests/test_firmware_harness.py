"""Firmware-in-the-loop harness: the hand-written baseline on a simulated ATmega2560."""

from __future__ import annotations

from pathlib import Path

import pytest

from wallspec.verify.firmware import FirmwareError, FirmwareResult, run_firmware, toolchain_missing

ROOT = Path(__file__).resolve().parents[1]
NESTED_IF = ROOT / "verify" / "firmware" / "nested_if.c"
GENERATED = ROOT / "generated" / "c"

MISSING = toolchain_missing()
pytestmark = pytest.mark.skipif(MISSING is not None, reason=MISSING or "")

# The pinned controller ABI, so that the baseline runs before the generated header exists.
ABI_H = """\
#ifndef WALLFOLLOW_H
#define WALLFOLLOW_H
#include <stdint.h>
#define WF_FX_MIN (INT8_MIN)
#define WF_FX_MAX (INT8_MAX)
typedef struct { uint8_t k1; int8_t fx; } wf_state_t;
void wf_init(wf_state_t *s);
uint8_t wf_classify(uint8_t front, uint8_t left, uint8_t right);
int8_t wf_decide(uint8_t k, uint8_t k1, int32_t fx);
int8_t wf_step(wf_state_t *s, uint8_t k);
#endif
"""

F, R, L, STOP = 0, -1, -2, 1

# (steps from wf_init, actions, final (k1, fx)), worked out by hand from Tables 1-3.
# fx moves by the previous state k1 (+1 after 2, -1 after 4), after the decision.
CASES: list[tuple[list[int], list[int], tuple[int, int]]] = [
    ([2, 2, 5, 5, 2], [F, F, R, R, F], (2, 2)),
    ([3, 3], [R, R], (3, 0)),  # fx cells (3,1), (3,3) at fx = 0: clockwise, Table 2
    ([4, 4, 3, 3], [F, F, R, L], (3, -2)),  # (3,3) at fx = -2: counter-clockwise, Table 3
    ([2, 2, 8, 8], [F, F, R, R], (8, 2)),  # (8,8) at fx = 2: Table 2
    ([4, 4, 8, 8], [F, F, L, L], (8, -2)),  # (8,8) at fx = -2: Table 3
    ([1, 8, 7, 6, 4, 1], [F, R, F, L, F, R], (1, -1)),
    ([2, 0, 2, 9, 2], [F, STOP, F, STOP, F], (2, 2)),  # invalid k: stop, state kept
    ([], [], (1, 0)),
]


def _abi_dir(root: Path) -> Path:
    inc = root / "inc"
    inc.mkdir()
    (inc / "wallfollow.h").write_text(ABI_H)
    return inc


@pytest.fixture(scope="module")
def baseline(tmp_path_factory: pytest.TempPathFactory) -> FirmwareResult:
    root = tmp_path_factory.mktemp("fw")
    return run_firmware(NESTED_IF, _abi_dir(root), [c[0] for c in CASES], root / "build")


@pytest.mark.parametrize("index", range(len(CASES)), ids=[str(c[0]) for c in CASES])
def test_baseline_matches_hand_derived_actions(baseline: FirmwareResult, index: int) -> None:
    _, actions, final = CASES[index]
    assert baseline.actions[index] == actions
    assert baseline.final_states[index] == final


def test_baseline_reports_cycles_and_sizes(baseline: FirmwareResult) -> None:
    assert 0 < baseline.cycles_min <= baseline.cycles_mean <= baseline.cycles_max < 1000
    assert baseline.state_bytes == 2  # uint8_t + int8_t
    assert baseline.ram_bytes == baseline.state_bytes  # no static RAM of its own
    assert 0 < baseline.flash_bytes < 2048


@pytest.mark.parametrize(("steps", "final"), [([2] * 130 + [3], (3, 127)), ([4] * 130, (4, -128))])
def test_baseline_counter_saturates(tmp_path: Path, steps: list[int], final: tuple[int, int]) -> None:
    result = run_firmware(NESTED_IF, _abi_dir(tmp_path), [steps], tmp_path / "build")
    assert result.final_states == [final]
    assert result.actions[0][-1] == (L if steps[-1] == 3 else F)


@pytest.mark.skipif(not (GENERATED / "wallfollow.c").is_file(), reason="generated/c/wallfollow.c not generated")
@pytest.mark.parametrize("controller", ["nested_if", "generated"])
def test_against_generated_header(tmp_path: Path, controller: str) -> None:
    # The real ABI header: the baseline must build against it, the generated code pass the same cases.
    source = NESTED_IF if controller == "nested_if" else GENERATED / "wallfollow.c"
    result = run_firmware(source, GENERATED, [c[0] for c in CASES], tmp_path)
    assert result.actions == [c[1] for c in CASES]
    assert result.final_states == [c[2] for c in CASES]


STUBS = """\
#include "wallfollow.h"
void wf_init(wf_state_t *s) { s->k1 = 1; s->fx = 0; }
uint8_t wf_classify(uint8_t f, uint8_t l, uint8_t r) { return (uint8_t)(1 + f + l + r); }
int8_t wf_decide(uint8_t k, uint8_t k1, int32_t fx) { return (int8_t)(k + k1 + fx); }
"""


def _controller(tmp_path: Path, step_body: str) -> Path:
    source = tmp_path / "controller.c"
    source.write_text(
        "#include <avr/interrupt.h>\n#include <avr/sleep.h>\n"
        + STUBS
        + "int8_t wf_step(wf_state_t *s, uint8_t k) {\n(void)s; (void)k;\n"
        + step_body
        + "\n}\n"
    )
    return source


def test_controller_compile_error_is_reported(tmp_path: Path) -> None:
    source = _controller(tmp_path, "return 0")  # missing ';'
    with pytest.raises(FirmwareError, match="compiling the controller"):
        run_firmware(source, _abi_dir(tmp_path), [[1]], tmp_path / "build")


def test_harness_compile_error_is_reported(tmp_path: Path) -> None:
    inc = tmp_path / "inc"
    inc.mkdir()
    # An ABI header without the k1 field the harness reports: the harness cannot compile.
    (inc / "wallfollow.h").write_text(ABI_H.replace("k1;", "prev;").replace("fx;", "count;"))
    source = tmp_path / "controller.c"
    source.write_text(
        STUBS.replace("s->k1 = 1; s->fx = 0;", "s->prev = 1; s->count = 0;")
        + "int8_t wf_step(wf_state_t *s, uint8_t k) { (void)s; (void)k; return 0; }\n"
    )
    with pytest.raises(FirmwareError, match=r"(?s)compiling the harness.*k1"):
        run_firmware(source, inc, [[1]], tmp_path / "build")


def test_firmware_stopping_early_is_reported(tmp_path: Path) -> None:
    source = _controller(tmp_path, "cli(); sleep_enable(); sleep_cpu(); return 0;")
    with pytest.raises(FirmwareError, match="no end record"):
        run_firmware(source, _abi_dir(tmp_path), [[1, 2]], tmp_path / "build")


def test_hanging_firmware_times_out(tmp_path: Path) -> None:
    source = _controller(tmp_path, "for (;;) {\n}")
    with pytest.raises(FirmwareError, match="timed out"):
        run_firmware(source, _abi_dir(tmp_path), [[1]], tmp_path / "build", timeout_s=1.0)

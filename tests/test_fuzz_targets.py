"""The generated code under hostile input: arbitrary bytes for k and k1 and arbitrary int32
fx into decide and step, in C under AddressSanitizer and UBSan, in Rust with overflow
checks and debug assertions, and across the reference, Python, C and Rust through one
interface. Every target must keep the declared invalid-input policy: k or k1 outside
1..N gives the invalid-input action, and an invalid k leaves (k1, fx) untouched."""

from __future__ import annotations

import os
import random
import shutil
import struct
import subprocess
from pathlib import Path

import pytest

from tests.conftest import ROOT
from wallspec.codegen.build import C_FLAGS, SANITIZE
from wallspec.codegen.load import load_target
from wallspec.codegen.targets import IMPLEMENTATIONS, Target
from wallspec.spec import Spec
from wallspec.spec.semantics import Controller, decide, resolve

GENERATED = ROOT / "generated"
BUILD = ROOT / "build"
FUZZ = ROOT / "tests" / "fuzz"
RUST_FUZZ = FUZZ / "rust_overflow"
HAS_CARGO = shutil.which("cargo") is not None
NATIVE_INPUTS = 10_000_000  # per native self-checking run
REPLAY_INPUTS = 20_000  # per kind of record, compared with the reference one by one
INT32_MIN, INT32_MAX = -(2**31), 2**31 - 1


def test_declared_policy_is_the_one_fuzzed(paper: Spec) -> None:
    """The policy the issue pins: invalid input -> code 1 ("stop"), history kept."""
    assert (paper.invalid_action, paper.code(paper.invalid_action), paper.invalid_history) == ("stop", 1, "keep")


# -- inputs ---------------------------------------------------------------------------


def any_state(rng: random.Random, n: int) -> int:
    """Any byte, biased to the edges and to valid states (as in decide_fuzz.c)."""
    return rng.choice([rng.choice([0, 1, n, n + 1, 127, 128, 255]), rng.randrange(256), rng.randint(1, n)])


def any_fx(rng: random.Random, spec: Spec) -> int:
    c = spec.counter
    edges = [INT32_MIN, c.min - 1, c.min, c.min + 1, c.clockwise_when_at_least - 1, c.clockwise_when_at_least]
    edges += [-1, 0, 1, c.max - 1, c.max, c.max + 1, INT32_MAX]
    return rng.choice(edges) if rng.random() < 0.3 else rng.randint(INT32_MIN, INT32_MAX)


def clamp(spec: Spec, fx: int) -> int:
    return max(spec.counter.min, min(spec.counter.max, fx))


def records(spec: Spec, seed: int) -> tuple[bytes, bytes]:
    """Replay records for the native drivers and the answers the reference gives."""
    rng, n = random.Random(seed), len(spec.states)
    given, expected = bytearray(), bytearray()
    for _ in range(REPLAY_INPUTS):
        k, k1, fx = any_state(rng, n), any_state(rng, n), any_fx(rng, spec)
        given += b"d" + struct.pack("<BBi", k, k1, fx)
        expected += struct.pack("<b", decide(spec, k, k1, fx))
    for _ in range(REPLAY_INPUTS):
        k1, fx, k = any_state(rng, n), clamp(spec, any_fx(rng, spec)), any_state(rng, n)
        ctl = Controller(spec)
        ctl.k1, ctl.fx = k1, fx  # any state, as after a corrupted write
        action = ctl.step(k)
        given += b"s" + struct.pack("<BiB", k1, fx, k)
        expected += struct.pack("<bBi", action, ctl.k1, ctl.fx)
    return bytes(given), bytes(expected)


def first_difference(got: bytes, expected: bytes, given: bytes) -> str:
    """The first record whose answer differs, decoded."""
    decide_size, step_size = 1, 6
    for i in range(2 * REPLAY_INPUTS):
        record = given[7 * i : 7 * i + 7]
        at = i if i < REPLAY_INPUTS else REPLAY_INPUTS * decide_size + (i - REPLAY_INPUTS) * step_size
        size = decide_size if i < REPLAY_INPUTS else step_size
        if got[at : at + size] != expected[at : at + size]:
            return f"record {i} {record!r}: got {got[at : at + size]!r}, reference {expected[at : at + size]!r}"
    return f"lengths differ: {len(got)} vs {len(expected)}"


# -- C under sanitizers -----------------------------------------------------------------


def model_header(spec: Spec) -> str:
    """model.h for decide_fuzz.c: the resolved table and the counter, from the reference."""
    ids = list(spec.state_ids)
    rows = ",\n".join(
        "    {"
        + ", ".join(
            f"{{{spec.code(resolve(spec, k, k1, 'cw'))}, {spec.code(resolve(spec, k, k1, 'ccw'))}}}" for k1 in ids
        )
        + "}"
        for k in ids
    )
    c = spec.counter

    def member(states: frozenset[int]) -> str:
        return " || ".join(f"k1 == {k}u" for k in sorted(states)) or "0"

    return f"""/* Written by tests/test_fuzz_targets.py from the reference semantics. */
#include <stdint.h>
#define MODEL_N {len(ids)}
#define MODEL_INVALID {spec.code(spec.invalid_action)}
#define MODEL_CW_AT_LEAST ({c.clockwise_when_at_least})
#define MODEL_FX_MIN ({c.min})
#define MODEL_FX_MAX ({c.max})
#define MODEL_SATURATE {int(c.saturate)}
static const int8_t model_rules[MODEL_N][MODEL_N][2] = {{
{rows}
}};
static int model_increments(uint8_t k1) {{ return {member(c.increment_when_k1)}; }}
static int model_decrements(uint8_t k1) {{ return {member(c.decrement_when_k1)}; }}
"""


@pytest.fixture(scope="module")
def c_fuzzer(paper: Spec, tmp_path_factory: pytest.TempPathFactory) -> Path:
    work = tmp_path_factory.mktemp("c-fuzz")
    (work / "model.h").write_text(model_header(paper), encoding="utf-8")
    exe = work / "decide_fuzz"
    sources = [str(FUZZ / "decide_fuzz.c"), str(GENERATED / "c" / "wallfollow.c")]
    cmd = [os.environ.get("CC", "gcc"), *C_FLAGS, "-O1", "-g", *SANITIZE, "-I", str(work), "-I", str(GENERATED / "c")]
    build = subprocess.run([*cmd, "-o", str(exe), *sources], capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    return exe


def test_c_build_really_has_ubsan(c_fuzzer: Path) -> None:
    run = subprocess.run([str(c_fuzzer), "selftest"], capture_output=True, text=True)
    assert run.returncode != 0 and "runtime error" in run.stderr


def test_c_survives_millions_of_hostile_inputs_under_sanitizers(c_fuzzer: Path) -> None:
    run = subprocess.run([str(c_fuzzer), "random", "2020", str(NATIVE_INPUTS)], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    assert run.stderr == ""  # an AddressSanitizer or UBSan report would land here
    assert run.stdout.strip() == f"{NATIVE_INPUTS} inputs, 0 mismatches"


def test_c_answers_like_the_reference(paper: Spec, c_fuzzer: Path) -> None:
    given, expected = records(paper, 1)
    run = subprocess.run([str(c_fuzzer), "replay"], input=given, capture_output=True)
    assert run.returncode == 0 and run.stderr == b"", run.stderr
    assert run.stdout == expected, first_difference(run.stdout, expected, given)


# -- Rust with overflow checks ----------------------------------------------------------


@pytest.fixture(scope="module")
def rust_fuzzer() -> Path:
    if not HAS_CARGO:
        pytest.skip("cargo is not installed")
    target = BUILD / "cargo" / "rust-overflow-fuzz"
    env = {**os.environ, "CARGO_TARGET_DIR": str(target)}
    build = subprocess.run(
        ["cargo", "build", "--offline", "--quiet"], cwd=RUST_FUZZ, env=env, capture_output=True, text=True
    )
    assert build.returncode == 0, build.stderr
    return target / "debug" / "wallfollow-overflow-fuzz"


def test_rust_build_really_checks_overflow(rust_fuzzer: Path) -> None:
    run = subprocess.run([str(rust_fuzzer), "selftest"], capture_output=True, text=True)
    assert run.returncode != 0 and "attempt to add with overflow" in run.stderr


def test_rust_survives_millions_of_hostile_inputs_with_overflow_checks(paper: Spec, rust_fuzzer: Path) -> None:
    invalid = str(paper.code(paper.invalid_action))
    run = subprocess.run(
        [str(rust_fuzzer), "random", "2020", str(NATIVE_INPUTS), invalid], capture_output=True, text=True
    )
    assert run.returncode == 0, run.stdout + run.stderr  # a panic aborts: SIGABRT, -6
    assert run.stdout.strip() == f"{NATIVE_INPUTS} inputs, 0 mismatches"


def test_rust_answers_like_the_reference(paper: Spec, rust_fuzzer: Path) -> None:
    given, expected = records(paper, 2)
    run = subprocess.run([str(rust_fuzzer), "replay"], input=given, capture_output=True)
    assert run.returncode == 0, run.stderr
    assert run.stdout == expected, first_difference(run.stdout, expected, given)


# -- every target, one interface ---------------------------------------------------------


@pytest.fixture(scope="module")
def targets(paper: Spec) -> dict[str, Target]:
    impls = [i for i in IMPLEMENTATIONS if i != "rust" or HAS_CARGO]
    return {impl: load_target(impl, paper, GENERATED, BUILD) for impl in impls}


def test_every_target_decides_alike_on_hostile_input(paper: Spec, targets: dict[str, Target]) -> None:
    rng, n, invalid = random.Random(3), len(paper.states), paper.code(paper.invalid_action)
    for _ in range(20_000):
        k, k1, fx = any_state(rng, n), any_state(rng, n), any_fx(rng, paper)
        answers = {name: t.decide(k, k1, fx) for name, t in targets.items()}
        assert len(set(answers.values())) == 1, (k, k1, fx, answers)
        if not (1 <= k <= n and 1 <= k1 <= n):
            assert answers["reference"] == invalid, (k, k1, fx)


def test_every_target_steps_alike_on_hostile_input(paper: Spec, targets: dict[str, Target]) -> None:
    rng, n, invalid = random.Random(4), len(paper.states), paper.code(paper.invalid_action)
    for _ in range(150):
        controllers = {name: t.controller() for name, t in targets.items()}
        for _ in range(rng.randint(1, 300)):
            k = any_state(rng, n)
            before = {name: (c.k1, c.fx) for name, c in controllers.items()}
            answers = {name: c.step(k) for name, c in controllers.items()}
            after = {name: (c.k1, c.fx) for name, c in controllers.items()}
            assert len(set(answers.values())) == 1 and len(set(after.values())) == 1, (k, before, answers, after)
            if not 1 <= k <= n:
                assert answers["reference"] == invalid and after == before, (k, before, answers, after)

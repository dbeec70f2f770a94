"""All five implementations pass the same vectors (generated/vectors.json): the reference,
the Python module, the C library and the Rust cdylib through one ctypes harness, and Rust
natively through `cargo test`. Hypothesis then drives all of them with random sequences."""

from __future__ import annotations

import ctypes
import hashlib
import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.conftest import PAPER, ROOT
from wallspec.codegen.build import C_FLAGS, SANITIZE
from wallspec.codegen.c.target import NativeLibrary
from wallspec.codegen.load import load_target
from wallspec.codegen.python.target import PythonModule
from wallspec.codegen.rust.target import cargo_target_dir
from wallspec.codegen.targets import IMPLEMENTATIONS, Target
from wallspec.spec import Spec, semantics
from wallspec.verify.conformance import c_header, read_vectors, run_vectors

GENERATED = ROOT / "generated"
BUILD = ROOT / "build"
HAS_CARGO = shutil.which("cargo") is not None


@pytest.fixture(scope="module")
def vectors() -> dict[str, Any]:
    return read_vectors(GENERATED / "vectors.json")


@pytest.fixture(scope="module")
def targets(paper: Spec) -> dict[str, Target]:
    impls = [i for i in IMPLEMENTATIONS if i != "rust" or HAS_CARGO]
    return {impl: load_target(impl, paper, GENERATED, BUILD) for impl in impls}


def test_vectors_come_from_the_paper_spec(vectors: dict[str, Any], paper: Spec) -> None:
    assert vectors["sha256"] == paper.sha256
    assert len(vectors["decide"]) >= 64 * 9  # every cell at every probed fx, plus invalid inputs
    assert {c["fx"] for c in vectors["decide"]} >= {-(2**31), -128, -1, 0, 127, 2**31 - 1}
    assert sum(c["contradicted"] for c in vectors["examples"]) == 1


@pytest.mark.parametrize("impl", IMPLEMENTATIONS)
def test_target_passes_every_vector(targets: dict[str, Target], vectors: dict[str, Any], impl: str) -> None:
    # For the reference this checks the committed vectors.json against the semantics it was
    # made from: a hand-edited or stale vector file fails here.
    if impl not in targets:
        pytest.skip("cargo is not installed")
    assert run_vectors(targets[impl], vectors) == []


@pytest.mark.skipif(not HAS_CARGO, reason="cargo is not installed")
def test_rust_natively_passes_the_same_vectors() -> None:
    env = {**os.environ, "CARGO_TARGET_DIR": str(cargo_target_dir(GENERATED, BUILD))}
    result = subprocess.run(
        ["cargo", "test", "--offline", "--quiet"],
        cwd=GENERATED / "rust",
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stdout + result.stderr
    # classify, decide, step and batch run sequences, spec hash, perceive, command, float conversions
    assert "8 passed" in result.stdout


@pytest.mark.skipif(not HAS_CARGO, reason="cargo is not installed")
def test_rust_is_clippy_clean() -> None:
    env = {**os.environ, "CARGO_TARGET_DIR": str(cargo_target_dir(GENERATED, BUILD))}
    result = subprocess.run(
        ["cargo", "clippy", "--offline", "--quiet", "--all-targets", "--", "-D", "warnings"],
        cwd=GENERATED / "rust",
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stderr


def test_rust_has_no_dependencies_and_unsafe_only_in_ffi() -> None:
    cargo = (GENERATED / "rust" / "Cargo.toml").read_text()
    assert re.search(r"^\[dependencies\]\n(\n|\Z|\[)", cargo, re.M)
    lib = (GENERATED / "rust" / "src" / "lib.rs").read_text()
    ffi = lib.index("#[allow(unsafe_code)]\npub mod ffi {")
    end = lib.index("\n}\n", ffi)
    assert not re.search(r"\bunsafe\s*(fn|\{|impl|extern)", lib[:ffi] + lib[end:])
    assert lib.count("#[allow(unsafe_code)]") == 1
    assert "#![deny(unsafe_code)]" in lib  # the compiler enforces it
    assert '#![cfg_attr(not(any(test, feature = "std")), no_std)]' in lib


@pytest.mark.skipif(not HAS_CARGO, reason="cargo is not installed")
def test_rust_cdylib_exports_exactly_the_c_abi(targets: dict[str, Target]) -> None:
    rust = targets["rust"]
    assert isinstance(rust, NativeLibrary)
    library = rust.path
    result = subprocess.run(["nm", "-D", "--defined-only", str(library)], capture_output=True, text=True, check=True)
    exported = {line.split()[-1] for line in result.stdout.splitlines() if " T " in line}
    assert exported == {
        "wf_init", "wf_classify", "wf_decide", "wf_step", "wf_run", "wf_perceive", "wf_perceive_ex", "wf_command"
    }


@pytest.mark.parametrize("compiler", ["gcc", "avr-gcc"])
def test_c_builds_warning_free(tmp_path: Path, compiler: str) -> None:
    if shutil.which(compiler) is None:
        pytest.skip(f"{compiler} is not installed (.ci/run installs gcc-avr)")
    flags = [*C_FLAGS, *(["-mmcu=atmega2560", "-Os"] if compiler == "avr-gcc" else ["-O2"])]
    result = subprocess.run(
        [compiler, *flags, "-c", str(GENERATED / "c" / "wallfollow.c"), "-o", str(tmp_path / "o")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0 and result.stderr == "", result.stderr


def test_c_has_no_heap_and_no_floating_point_in_the_decision_path() -> None:
    source = (GENERATED / "c" / "wallfollow.c").read_text()
    assert not re.search(r"\b(malloc|calloc|realloc|free|float|double)\b", source)
    assert "PROGMEM" in source


def test_c_conforms_under_address_and_undefined_sanitizers(tmp_path: Path, vectors: dict[str, Any]) -> None:
    (tmp_path / "vectors.h").write_text(c_header(vectors, "wallfollow", "wf"))
    exe = tmp_path / "conformance"
    build = subprocess.run(
        [
            "gcc",
            *C_FLAGS,
            *SANITIZE,
            "-g",
            f"-I{tmp_path}",
            f"-I{GENERATED / 'c'}",
            str(ROOT / "verify" / "c_driver" / "conformance.c"),
            str(GENERATED / "c" / "wallfollow.c"),
            "-o",
            str(exe),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert build.returncode == 0, build.stderr
    run = subprocess.run([str(exe)], capture_output=True, text=True, check=False)
    assert run.returncode == 0, run.stdout + run.stderr
    assert run.stderr == ""  # a sanitizer report would land here
    assert re.search(r"^\d+ checked, 0 failed$", run.stdout, re.M)


def test_python_module_is_mypy_strict_clean(tmp_path: Path) -> None:
    result = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--cache-dir", str(tmp_path / "cache"), "-p", "wallfollow"],
        cwd=GENERATED / "python",
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stdout


def test_python_module_is_pip_installable(tmp_path: Path) -> None:
    source = shutil.copytree(GENERATED / "python", tmp_path / "src")  # builds write beside the sources
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "--quiet",
            "-w",
            str(tmp_path / "dist"),
            str(source),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    version = f"0.2.0+spec.{hashlib.sha256(PAPER.read_bytes()).hexdigest()[:12]}"  # the spec-derived version
    (wheel,) = (tmp_path / "dist").glob("*.whl")
    assert wheel.name == f"wallfollow-{version}-py3-none-any.whl"
    with zipfile.ZipFile(wheel) as z:
        assert "wallfollow/py.typed" in z.namelist()
        assert f"\nVersion: {version}\n" in z.read(f"wallfollow-{version}.dist-info/METADATA").decode()


# -- every target, random input ------------------------------------------------------------

ks = st.integers(min_value=0, max_value=255)
valid_ks = st.integers(min_value=1, max_value=8)
runs = st.lists(st.tuples(st.one_of(valid_ks, ks), st.integers(1, 300)), min_size=1, max_size=12)


def trace(target: Target, steps: list[int]) -> tuple[list[int], tuple[int, int]]:
    ctl = target.controller()
    return [ctl.step(k) for k in steps], (ctl.k1, ctl.fx)


@settings(max_examples=60, deadline=None)
@given(runs=runs)
def test_all_targets_agree_on_random_sequences(targets: dict[str, Target], runs: list[tuple[int, int]]) -> None:
    steps = [k for k, n in runs for _ in range(n)]  # long runs of 2 or 4 drive fx to its bounds
    reference = trace(targets["reference"], steps)
    for name, target in targets.items():
        assert trace(target, steps) == reference, name


@settings(max_examples=60, deadline=None)
@given(runs=runs, split=st.integers(0, 3600))
def test_batch_run_equals_step_by_step(targets: dict[str, Target], runs: list[tuple[int, int]], split: int) -> None:
    # Two batch calls (the second continuing from the state the first left) give the per-step
    # actions and final state, in every target; invalid k (0, 9..255) included.
    steps = [k for k, n in runs for _ in range(n)]
    for name, target in targets.items():
        expected = trace(target, steps)
        ctl = target.controller()
        actions = ctl.run(steps[:split]) + ctl.run(steps[split:])
        assert (actions, (ctl.k1, ctl.fx)) == expected, name


def test_batch_run_of_nothing_changes_nothing(targets: dict[str, Target]) -> None:
    for name, target in targets.items():
        ctl = target.controller()
        ctl.run([2, 2, 2])
        assert ctl.run([]) == [] and (ctl.k1, ctl.fx) == (2, 2), name


@pytest.mark.parametrize("impl", ["c", "rust"])
def test_native_run_returns_the_last_action(targets: dict[str, Target], impl: str) -> None:
    if impl not in targets:
        pytest.skip("cargo is not installed")
    lib = targets[impl]
    assert isinstance(lib, NativeLibrary)
    state = lib.state_type()
    lib.fn("init")(ctypes.byref(state))
    ks = (ctypes.c_uint8 * 3)(3, 1, 9)
    out = (ctypes.c_int8 * 3)()
    assert lib.fn("run")(ctypes.byref(state), ks, out, 3) == out[2] == lib.decide(9, 1, 0)
    assert lib.fn("run")(ctypes.byref(state), None, None, 0) == lib.decide(0, 1, 0)  # n = 0: the invalid action


@settings(max_examples=200, deadline=None)
@given(k=ks, k1=ks, fx=st.integers(-(2**31), 2**31 - 1))
def test_all_targets_agree_on_decide(targets: dict[str, Target], k: int, k1: int, fx: int) -> None:
    expected = targets["reference"].decide(k, k1, fx)
    for name, target in targets.items():
        assert target.decide(k, k1, fx) == expected, name


def test_long_runs_reach_both_bounds(targets: dict[str, Target]) -> None:
    for target in targets.values():
        assert trace(target, [2] * 200)[1] == (2, 127)
        assert trace(target, [4] * 400)[1] == (4, -128)


def _float(value: float | str) -> float:
    return float(value)  # "nan", "inf" and "-inf" are strings in JSON


def test_python_float_api_converts_as_the_vectors(targets: dict[str, Target], vectors: dict[str, Any]) -> None:
    from wallspec.spec import semantics

    python = targets["python"]
    assert isinstance(python, PythonModule)
    for case in vectors["range_codes"]:
        assert python.module.range_code(_float(case["m"])) == case["mm"] == semantics.range_code(_float(case["m"]))
    for case in vectors["angle_codes"]:
        assert (
            python.module.angle_code(_float(case["rad"])) == case["mdeg"] == semantics.angle_code(_float(case["rad"]))
        )
    # The float perception is the integer one behind the conversion, in every target.
    ranges = [0.5, float("nan"), float("inf"), 0.0, -1.0, 0.7, 0.6996, 2.0] * 45
    expected = targets["reference"].perceive(
        [semantics.range_code(r) for r in ranges], semantics.angle_code(-3.0), semantics.angle_code(0.0174533)
    )
    for name, target in targets.items():
        assert target.perceive_scan(ranges, -3.0, 0.0174533) == expected, name


def test_vectors_cover_the_perception_edge_cases(vectors: dict[str, Any]) -> None:
    names = {c["name"] for c in vectors["perceive"]}
    assert {"n0", "all_invalid", "all_no_return", "front_no_valid_beam", "left_start_edge_700"} <= names
    assert any(len(c["ranges_mm"]) == 1 for c in vectors["perceive"])
    by_name = {c["name"]: c["percept"] for c in vectors["perceive"]}
    assert by_name["n0"][0] == by_name["all_invalid"][0] == 8  # blind: every sector blocked
    assert by_name["all_no_return"][0] == 1  # nothing within range: clear
    assert by_name["all_at_threshold"][0] == 1 and by_name["all_below_threshold"][0] == 8
    assert len({(c["v"], c["omega"]) for c in vectors["command"]}) > 20


@settings(max_examples=300, deadline=None)
@given(ranges=st.lists(st.floats(allow_nan=True, allow_infinity=True, width=64), max_size=40))
def test_the_harness_conversion_is_the_reference_one(ranges: list[float]) -> None:
    from wallspec.codegen.c.target import range_codes
    from wallspec.spec import semantics

    edges = [0.0004999, 0.0005, 65.5344999, 65.5345, 65.535, 5e-324, -5e-324]
    values = ranges + edges
    assert range_codes(values).tolist() == [semantics.range_code(r) for r in values]


def test_a_spec_without_motion_perceives_and_moves_as_declared(tmp_path: Path) -> None:
    from tests.conftest import PAPER
    from wallspec.codegen.vectors import vectors as make_vectors
    from wallspec.spec import load

    text = PAPER.read_text(encoding="utf-8")
    start = text.index("\nmotion:")
    path = tmp_path / "straight.yaml"
    path.write_text(text[:start] + text[text.index("\n\n", start) :], encoding="utf-8")
    spec = load(path)
    assert spec.motion is None
    data = make_vectors(spec)
    assert {len(c["percept"]) for c in data["perceive"] + data["command"]} == {2}  # k and the guard's clear_mm
    forward = [c for c in data["command"] if c["action"] == spec.code("forward")]
    lookahead = semantics.milli(spec.safety.lookahead_m)
    clear = [c for c in forward if c["percept"][1] >= lookahead]
    assert clear and all((c["v"], c["omega"]) == (200, 0) for c in clear)  # straight, whatever the sectors see
    assert all(c["omega"] == 0 and 0 <= c["v"] <= 200 for c in forward)  # the guard only slows it
    for impl in ("reference", "python", "c"):
        assert run_vectors(load_target(impl, spec, GENERATED, tmp_path / "build"), data) == [], impl

"""The generality sweep: for N = 1..6 sensors with counter widths 1, 8, 16 and 32, seven
sensors with 16 bits, and a one-state table, every target is generated and compiled (C as c99, gnu99, C++ and for
AVR; the Rust cdylib) and runs the spec's own vectors. Builds are cached under
build/generality/ by source hash, and each case is its own test (xdist spreads them)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from tests.conftest import ROOT
from tests.support.compile import compile_errors, missing_compilers
from tests.support.specgen import general, one_state, write
from wallspec.codegen.c.target import NativeLibrary, build_c
from wallspec.codegen.generate import render_all
from wallspec.codegen.python.target import PythonModule, load_python
from wallspec.codegen.rust.target import build_rust
from wallspec.spec import Spec, load
from wallspec.verify.conformance import run_vectors

BUILD = ROOT / "build" / "generality"
# Seven sensors (a 128 x 128 table) once: each of its cases costs as much as all of 1..5.
CASES = [(n, width) for n in range(1, 7) for width in (1, 8, 16, 32)] + [(7, 16)]


def _tree(name: str, document: dict[str, object]) -> tuple[Spec, Path, dict[str, object]]:
    """The spec written and generated at a fixed path, so unchanged cases hit the build cache."""
    BUILD.mkdir(parents=True, exist_ok=True)
    spec = load(write(document, BUILD / f"{name}.yaml").relative_to(ROOT))
    tree = BUILD / name
    for rel, data in render_all(spec).items():
        path = tree / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        if not path.exists() or path.read_bytes() != data:
            path.write_bytes(data)
    return spec, tree, json.loads((tree / "vectors.json").read_text())


def _check_every_target(spec: Spec, tree: Path, vectors: dict[str, object], tmp_path: Path) -> None:
    source = tree / "c" / f"{spec.name}.c"
    assert compile_errors(source, tmp_path) == {}
    assert run_vectors(PythonModule(load_python(spec, tree)), vectors) == []
    assert run_vectors(NativeLibrary("c", build_c(spec, tree, BUILD), spec), vectors) == []
    if shutil.which("cargo") is not None:
        assert run_vectors(NativeLibrary("rust", build_rust(spec, tree, BUILD), spec), vectors) == []


@pytest.fixture(autouse=True)
def _tools() -> None:
    missing = missing_compilers()
    if missing:  # CI installs all of them; never skipped there
        pytest.skip(f"not installed: {', '.join(missing)}")


@pytest.mark.parametrize(("n", "width"), CASES, ids=[f"{n}sensors-{w}bits" for n, w in CASES])
def test_every_target_runs_its_vectors(n: int, width: int, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    spec, tree, vectors = _tree(f"n{n}_w{width}", general(n, width, saturate=width != 8))
    assert spec.counter.width_bits == width and len(spec.states) == 2**n
    _check_every_target(spec, tree, vectors, tmp_path)


def test_a_one_state_table_runs_in_every_target(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    spec, tree, vectors = _tree("one_state", one_state())
    assert "    (_NO_STATE, (RIGHT, LEFT)),\n" in (tree / "python" / spec.name / "__init__.py").read_text()
    _check_every_target(spec, tree, vectors, tmp_path)

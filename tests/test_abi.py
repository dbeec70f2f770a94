"""The C ABI is described once (codegen/c/abi.py): the header declares exactly it, the Rust cdylib
exports the same signatures and struct members, and the ctypes structs the loader builds from it
lay out as the C compiler lays out the header's."""

from __future__ import annotations

import ctypes
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from tests.conftest import ROOT
from tests.support.specgen import general, one_state, write
from wallspec.codegen import c, rust
from wallspec.codegen.build import C_FLAGS
from wallspec.codegen.c import abi
from wallspec.codegen.c.target import load_c
from wallspec.codegen.view import build
from wallspec.spec import Spec, load

Signature = tuple[str, str, tuple[tuple[str, str], ...]]  # (returns, name, ((type, name), ...))
Members = tuple[tuple[str, str], ...]  # ((type, name), ...)

COMMITTED = sorted((ROOT / "spec").glob("*.yaml"))
SYNTHETIC = {"1 sensor, 1 state, 1 bit": one_state(width=1), "3 sensors, 32 bits": general(3, width=32)}

# The paper's ABI as docs/abi.md pins it, written out by hand.
PAPER_FUNCTIONS = [
    "void wf_init(wf_state_t *s);",
    "uint8_t wf_classify(uint8_t front, uint8_t left, uint8_t right);",
    "int8_t wf_decide(uint8_t k, uint8_t k1, int32_t fx);",
    "int8_t wf_step(wf_state_t *s, uint8_t k);",
    "uint8_t wf_perceive(const uint16_t *ranges_mm, uint16_t n, int32_t angle_min_mdeg, int32_t angle_increment_mdeg);",
    "void wf_perceive_ex(const uint16_t *ranges_mm, uint16_t n, int32_t angle_min_mdeg, int32_t angle_increment_mdeg,"
    " wf_percept_t *out);",
    "void wf_command(const wf_state_t *s, int8_t action, const wf_percept_t *p, int16_t *v_mmps,"
    " int16_t *omega_mradps);",
    "int8_t wf_run(wf_state_t *s, const uint8_t *ks, int8_t *actions, size_t n);",
]
PAPER_PERCEPT = [
    ("uint8_t", "k"),
    ("uint16_t", "left_mm"),
    ("int32_t", "left_mdeg"),
    ("uint16_t", "right_mm"),
    ("int32_t", "right_mdeg"),
    ("uint16_t", "clear_mm"),
]
RUST_TYPES = {"u8": "uint8_t", "i8": "int8_t", "u16": "uint16_t", "i16": "int16_t", "i32": "int32_t", "usize": "size_t"}


def specs(tmp_path: Path) -> dict[str, Spec]:
    found = {path.name: load(path) for path in COMMITTED}
    for name, document in SYNTHETIC.items():
        found[name] = load(write(document, tmp_path / f"{len(found)}.yaml"))
    return found


def header(spec: Spec) -> str:
    return c.emit(build(spec))[f"c/{spec.name}.h"]


def header_functions(text: str) -> list[Signature]:
    """Every prototype of a header, parsed from its text."""
    found = []
    for returns, name, params in re.findall(r"^(void|u?int\d+_t) (\w+)\((.*)\);$", text, re.MULTILINE):
        parsed = []
        for param in params.split(", "):
            m = re.fullmatch(r"(.*?)\s*(\w+)", param)
            assert m is not None, param
            parsed.append((m.group(1), m.group(2)))
        found.append((returns, name, tuple(parsed)))
    return found


def header_struct(text: str, name: str) -> Members:
    body = re.search(r"typedef struct \{\n([^}]*)\n\} " + name + ";", text)
    assert body is not None, name
    return tuple(re.findall(r"^\s+(\w+) (\w+);", body.group(1), re.MULTILINE))


def described_functions(described: abi.Abi) -> list[Signature]:
    return [
        (f.returns, f"{described.prefix}_{f.short}", tuple((p.ctype, p.name) for p in f.params))
        for f in described.functions
    ]


def test_the_paper_abi_is_the_pinned_one(paper: Spec) -> None:
    text = header(paper)
    described = abi.describe(paper)
    assert [described.declaration(f.short) for f in described.functions] == PAPER_FUNCTIONS
    assert [line for line in text.splitlines() if line in PAPER_FUNCTIONS] == PAPER_FUNCTIONS
    assert list(header_struct(text, "wf_percept_t")) == PAPER_PERCEPT
    assert header_struct(text, "wf_state_t") == (("uint8_t", "k1"), ("int8_t", "fx"))


def test_the_header_declares_exactly_the_described_abi(tmp_path: Path) -> None:
    for name, spec in specs(tmp_path).items():
        text, described = header(spec), abi.describe(spec)
        assert header_functions(text) == described_functions(described), name
        for struct, members in ((described.state_type, described.state), (described.percept_type, described.percept)):
            assert header_struct(text, struct) == tuple((f.ctype, f.name) for f in members), (name, struct)


def _rust_type(text: str, described: abi.Abi) -> str:
    structs = {"Controller": described.state_type, "Percept": described.percept_type}
    m = re.fullmatch(r"\*(const|mut) (\w+)", text)
    if m:
        base = structs.get(m.group(2)) or RUST_TYPES[m.group(2)]
        return f"const {base} *" if m.group(1) == "const" else f"{base} *"
    return RUST_TYPES[text]


def test_the_rust_cdylib_exports_the_described_abi(tmp_path: Path) -> None:
    """The Rust crate's ``extern "C"`` functions and ``#[repr(C)]`` structs, read from its text."""
    for name, spec in specs(tmp_path).items():
        lib, described = rust.emit(build(spec))["rust/src/lib.rs"], abi.describe(spec)
        exported = []
        for fn, params, returns in re.findall(r'extern "C" fn (\w+)\((.*?)\)(?: -> (\w+))?', lib):
            args = [tuple(p.split(": ")) for p in params.split(", ")]
            typed = tuple((_rust_type(t, described), n) for n, t in args)
            exported.append((_rust_type(returns, described) if returns else "void", fn, typed))
        assert sorted(exported) == sorted(described_functions(described)), name
        for rust_name, members in (("Controller", described.state), ("Percept", described.percept)):
            body = re.search(r"pub struct " + rust_name + r" \{\n([^}]*)\n\}", lib)
            assert body is not None
            fields = tuple((RUST_TYPES[t], n) for n, t in re.findall(r"^\s+pub (\w+): (\w+),", body.group(1), re.M))
            assert fields == tuple((f.ctype, f.name) for f in members), (name, rust_name)


@pytest.mark.skipif(shutil.which("gcc") is None, reason="gcc is not installed")
def test_the_loaders_structs_lay_out_as_the_compilers(tmp_path: Path) -> None:
    """sizeof and offsetof of every member, printed by a C program over the header, equal the
    ctypes structs the loader builds (a wrong type or order would shift them)."""
    for i, (name, spec) in enumerate(specs(tmp_path).items()):
        tree = tmp_path / f"tree{i}"
        for rel, text in c.emit(build(spec)).items():
            (tree / rel).parent.mkdir(parents=True, exist_ok=True)
            (tree / rel).write_text(text, encoding="utf-8")
        text = header(spec)
        p = spec.c_prefix
        structs = {"state": header_struct(text, f"{p}_state_t"), "percept": header_struct(text, f"{p}_percept_t")}
        lines = [
            f'printf("%zu\\n", {probe});'
            for kind, members in structs.items()
            for probe in (f"sizeof({p}_{kind}_t)", *(f"offsetof({p}_{kind}_t, {m})" for _t, m in members))
        ]
        probe = tree / "probe.c"
        probe.write_text(
            f'#include <stddef.h>\n#include <stdio.h>\n#include "{spec.name}.h"\n'
            "int main(void) {\n" + "\n".join(lines) + "\nreturn 0;\n}\n",
            encoding="utf-8",
        )
        exe = tree / "probe"
        subprocess.run(["gcc", *C_FLAGS, "-I", str(tree / "c"), "-o", str(exe), str(probe)], check=True)
        out = subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout
        printed = [int(v) for v in out.split()]
        lib = load_c(spec, tree, tmp_path / "build")
        loaded: list[int] = []
        for struct, members in ((lib.state_type, structs["state"]), (lib.percept_type, structs["percept"])):
            loaded += [ctypes.sizeof(struct), *(getattr(struct, m).offset for _t, m in members)]
        assert printed == loaded, name


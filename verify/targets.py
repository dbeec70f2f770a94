"""The implementations of a spec, behind one interface: the reference semantics, the
generated Python module, and the generated C and Rust libraries through one ctypes
harness over the pinned C ABI. Native libraries are built on demand into ``build/``.
"""

from __future__ import annotations

import ctypes
import hashlib
import importlib.util
import os
import shutil
import subprocess
import sys
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any, Protocol

import numpy as np
import numpy.typing as npt

from wallspec.spec import semantics
from wallspec.spec.model import Spec
from wallspec.spec.project import build_dir, generated_dir

IMPLEMENTATIONS = ("reference", "python", "c", "rust")
SANITIZE = ("-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-fno-omit-frame-pointer")
C_FLAGS = ("-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic")


class BuildError(Exception):
    """A generated target failed to build; the message carries the compiler's output."""


PerceptTuple = tuple[int, ...]
"""A percept in every target's terms: (k, then per followed side, cw side first: mm, mdeg)."""


class Stepper(Protocol):
    k1: int
    fx: int

    def step(self, k: int) -> int: ...
    def run(self, ks: Sequence[int]) -> list[int]: ...
    def command(self, action: int, percept: PerceptTuple) -> tuple[int, int]:
        """(v mm/s, omega mrad/s) for the action just returned by ``step``."""
        ...


class Target(Protocol):
    @property
    def name(self) -> str: ...
    @property
    def fx_bits(self) -> int | None:
        """Bits of the stored counter, or None when it holds any integer (Python)."""

    def classify(self, flags: Sequence[bool]) -> int: ...
    def decide(self, k: int, k1: int, fx: int) -> int: ...
    def controller(self) -> Stepper: ...
    def perceive(self, ranges_mm: Sequence[int], angle_min_mdeg: int, angle_increment_mdeg: int) -> PerceptTuple:
        """The integer perception (the C ABI's units)."""
        ...

    def perceive_scan(self, ranges_m: Iterable[float], angle_min: float, angle_increment: float) -> PerceptTuple:
        """The float perception (sensor_msgs/LaserScan units)."""
        ...


def _as_tuple(spec: Spec, p: semantics.Percept) -> PerceptTuple:
    return tuple(semantics.percept_values(spec, p))


def _as_percept(spec: Spec, t: PerceptTuple) -> semantics.Percept:
    return semantics.percept_of(spec, t)


class _ReferenceStepper(semantics.Controller):
    def command(self, action: int, percept: PerceptTuple) -> tuple[int, int]:
        return semantics.command(self.spec, self.fx, action, _as_percept(self.spec, percept))


@dataclass(frozen=True)
class Reference:
    spec: Spec
    name: str = "reference"
    fx_bits: int | None = None

    def classify(self, flags: Sequence[bool]) -> int:
        return semantics.classify(self.spec, flags)

    def decide(self, k: int, k1: int, fx: int) -> int:
        return semantics.decide(self.spec, k, k1, fx)

    def controller(self) -> Stepper:
        return _ReferenceStepper(self.spec)

    def perceive(self, ranges_mm: Sequence[int], angle_min_mdeg: int, angle_increment_mdeg: int) -> PerceptTuple:
        return _as_tuple(self.spec, semantics.perceive(self.spec, ranges_mm, angle_min_mdeg, angle_increment_mdeg))

    def perceive_scan(self, ranges_m: Iterable[float], angle_min: float, angle_increment: float) -> PerceptTuple:
        return _as_tuple(self.spec, semantics.perceive_scan(self.spec, ranges_m, angle_min, angle_increment))


@dataclass(frozen=True)
class PythonModule:
    module: ModuleType
    name: str = "python"
    fx_bits: int | None = None

    def classify(self, flags: Sequence[bool]) -> int:
        return int(self.module.classify(*flags))

    def decide(self, k: int, k1: int, fx: int) -> int:
        return int(self.module.decide(k, k1, fx))

    def controller(self) -> Stepper:
        return _PythonStepper(self.module)

    def perceive(self, ranges_mm: Sequence[int], angle_min_mdeg: int, angle_increment_mdeg: int) -> PerceptTuple:
        return tuple(self.module.perceive_mm(ranges_mm, angle_min_mdeg, angle_increment_mdeg))

    def perceive_scan(self, ranges_m: Iterable[float], angle_min: float, angle_increment: float) -> PerceptTuple:
        if isinstance(ranges_m, np.ndarray):  # the simulator's scan: Python floats at once, not one by one
            ranges_m = ranges_m.tolist()
        return tuple(self.module.perceive_ex(ranges_m, angle_min, angle_increment))


class _PythonStepper:
    """The generated Controller, with the module's command_mm bound to it."""

    def __init__(self, module: ModuleType) -> None:
        self._module = module
        self._ctl = module.Controller()

    @property
    def k1(self) -> int:
        return int(self._ctl.k1)

    @k1.setter
    def k1(self, value: int) -> None:
        self._ctl.k1 = value

    @property
    def fx(self) -> int:
        return int(self._ctl.fx)

    @fx.setter
    def fx(self, value: int) -> None:
        self._ctl.fx = value

    def step(self, k: int) -> int:
        return int(self._ctl.step(k))

    def run(self, ks: Sequence[int]) -> list[int]:
        return [int(a) for a in self._ctl.run(ks)]

    def command(self, action: int, percept: PerceptTuple) -> tuple[int, int]:
        v, omega = self._module.command_mm(self._ctl, action, self._module.Percept(*percept))
        return int(v), int(omega)


class NativeController:
    """A wf_state_t owned by Python, stepped through the C ABI."""

    def __init__(self, lib: NativeLibrary) -> None:
        self._lib = lib
        self._state = lib.state_type()
        self._ref = ctypes.byref(self._state)  # built once: a ctypes call costs per argument object
        self._step = lib.fn("step")
        self._tick: _Tick | None = None
        lib.fn("init")(self._ref)

    @property
    def k1(self) -> int:
        return int(self._state.k1)

    @k1.setter
    def k1(self, value: int) -> None:
        self._state.k1 = value

    @property
    def fx(self) -> int:
        return int(self._state.fx)

    @fx.setter
    def fx(self, value: int) -> None:
        self._state.fx = value

    def step(self, k: int) -> int:
        return int(self._step(self._ref, k))

    def run(self, ks: Sequence[int]) -> list[int]:
        """One ``<prefix>_run`` call for the whole sequence."""
        n = len(ks)
        actions = (ctypes.c_int8 * n)()
        self._lib.fn("run")(self._ref, (ctypes.c_uint8 * n)(*ks), actions, n)
        return list(actions)

    def command(self, action: int, percept: PerceptTuple) -> tuple[int, int]:
        v, omega = ctypes.c_int16(), ctypes.c_int16()
        p = self._lib.percept_type(*percept)
        self._lib.fn("command")(
            ctypes.byref(self._state), action, ctypes.byref(p), ctypes.byref(v), ctypes.byref(omega)
        )
        return v.value, omega.value

    def tick(self, ranges_m: npt.NDArray[np.float64], angle_min: float, angle_increment: float) -> list[int]:
        """perceive_scan, step and command of one scan in one foreign call (native_tick.c):
        [k, action, v mm/s, omega mrad/s]."""
        tick = self._tick
        if tick is None or tick.angles != (angle_min, angle_increment) or tick.beams != len(ranges_m):
            tick = self._tick = _Tick(self._lib, self._state, len(ranges_m), angle_min, angle_increment)
        tick.ranges[:] = ranges_m
        tick.call(tick.ptr)
        return list(tick.out)


class _TickStruct(ctypes.Structure):
    _fields_ = [
        ("perceive_ex", ctypes.c_void_p),
        ("step", ctypes.c_void_p),
        ("command", ctypes.c_void_p),
        ("state", ctypes.c_void_p),
        ("percept", ctypes.c_void_p),
        ("ranges", ctypes.c_void_p),
        ("codes", ctypes.c_void_p),
        ("n", ctypes.c_int64),
        ("angle_min_mdeg", ctypes.c_int32),
        ("angle_increment_mdeg", ctypes.c_int32),
        ("out", ctypes.c_int32 * 4),
    ]


class _Tick:
    """The nt_tick_t of one controller and scan shape: buffers it owns, pointers into the target."""

    def __init__(
        self, lib: NativeLibrary, state: ctypes.Structure, beams: int, angle_min: float, angle_increment: float
    ) -> None:
        if not 0 < beams <= 0xFFFF:
            raise ValueError(f"a scan has 1 to 65535 beams, got {beams}")
        self.angles = (angle_min, angle_increment)
        self.beams = beams
        self.ranges = np.zeros(beams)
        self._codes = np.zeros(beams, dtype=np.uint16)
        self._percept = lib.percept_type()
        self._state = state  # kept alive: the struct points into these
        fns = [ctypes.cast(lib.fn(name), ctypes.c_void_p).value for name in ("perceive_ex", "step", "command")]
        self._struct = _TickStruct(
            *fns,
            ctypes.addressof(state),
            ctypes.addressof(self._percept),
            self.ranges.ctypes.data,
            self._codes.ctypes.data,
            beams,
            semantics.angle_code(angle_min),
            semantics.angle_code(angle_increment),
        )
        self.out = self._struct.out
        self.ptr = ctypes.addressof(self._struct)
        self.call = lib.tick_function()


class NativeLibrary:
    """A shared library exporting the pinned C ABI with the spec's prefix."""

    def __init__(self, name: str, path: Path, spec: Spec) -> None:
        self.name = name
        self.path = path
        self._lib = ctypes.CDLL(str(path))
        self.fx_bits: int | None = spec.counter.storage_bits
        fx_type = {8: ctypes.c_int8, 16: ctypes.c_int16, 32: ctypes.c_int32}[spec.counter.storage_bits]
        self.state_type: type[ctypes.Structure] = type(
            "State", (ctypes.Structure,), {"_fields_": [("k1", ctypes.c_uint8), ("fx", fx_type)]}
        )
        self._prefix = spec.c_prefix
        self._spec = spec
        c_types = {"uint8_t": ctypes.c_uint8, "uint16_t": ctypes.c_uint16, "int32_t": ctypes.c_int32}
        self.percept_type: type[ctypes.Structure] = type(
            "Percept",
            (ctypes.Structure,),
            {"_fields_": [(name, c_types[ctype]) for name, ctype in semantics.percept_fields(spec)]},
        )
        pointer = ctypes.POINTER(self.state_type)
        percept = ctypes.POINTER(self.percept_type)
        ranges = ctypes.POINTER(ctypes.c_uint16)
        scan = [ranges, ctypes.c_uint16, ctypes.c_int32, ctypes.c_int32]
        i16 = ctypes.POINTER(ctypes.c_int16)
        signatures: dict[str, tuple[Any, list[Any]]] = {
            "init": (None, [pointer]),
            "classify": (ctypes.c_uint8, [ctypes.c_uint8] * len(spec.sensors)),
            "decide": (ctypes.c_int8, [ctypes.c_uint8, ctypes.c_uint8, ctypes.c_int32]),
            "step": (ctypes.c_int8, [pointer, ctypes.c_uint8]),
            "perceive": (ctypes.c_uint8, scan),
            "perceive_ex": (None, [*scan, percept]),
            "command": (None, [pointer, ctypes.c_int8, percept, i16, i16]),
            "run": (
                ctypes.c_int8,
                [pointer, ctypes.POINTER(ctypes.c_uint8), ctypes.POINTER(ctypes.c_int8), ctypes.c_size_t],
            ),
        }
        self._fns: dict[str, Any] = {}  # looked up once: attribute lookup on a CDLL is slow
        for short, (restype, argtypes) in signatures.items():
            fn = self.fn(short)
            fn.restype, fn.argtypes = restype, argtypes
        self._classify, self._decide = self.fn("classify"), self.fn("decide")
        self._tick: Any = None

    def tick_function(self) -> Any:
        """``nt_tick`` of native_tick.c, built next to this library on first use."""
        if self._tick is None:
            tick = ctypes.CDLL(str(build_tick(self.path.parent))).nt_tick
            tick.restype, tick.argtypes = None, [ctypes.c_void_p]
            self._tick = tick
        return self._tick

    def fn(self, short: str) -> Any:
        """The ctypes function ``<prefix>_<short>``."""
        if short not in self._fns:
            self._fns[short] = getattr(self._lib, f"{self._prefix}_{short}")
        return self._fns[short]

    def classify(self, flags: Sequence[bool]) -> int:
        return int(self._classify(*[int(bool(f)) for f in flags]))

    def decide(self, k: int, k1: int, fx: int) -> int:
        return int(self._decide(k, k1, fx))

    def controller(self) -> Stepper:
        return NativeController(self)

    def perceive(self, ranges_mm: Sequence[int], angle_min_mdeg: int, angle_increment_mdeg: int) -> PerceptTuple:
        """wf_perceive_ex; also checks that wf_perceive returns the same k."""
        n = len(ranges_mm)
        if n > 0xFFFF:
            raise ValueError(f"a scan has at most 65535 beams, got {n}")
        buf = (ctypes.c_uint16 * max(n, 1))(*ranges_mm)
        out = self.percept_type()
        self.fn("perceive_ex")(buf, n, angle_min_mdeg, angle_increment_mdeg, ctypes.byref(out))
        k = int(self.fn("perceive")(buf, n, angle_min_mdeg, angle_increment_mdeg))
        if k != out.k:
            raise BuildError(f"{self.name}: {self._prefix}_perceive gave k={k} but _perceive_ex k={out.k}")
        return tuple(int(getattr(out, field[0])) for field in out._fields_)

    def perceive_scan(self, ranges_m: Iterable[float], angle_min: float, angle_increment: float) -> PerceptTuple:
        """The C ABI has integers only: the float API's conversion (``range_codes``), then
        wf_perceive_ex on the codes in place."""
        codes = range_codes(ranges_m)
        n = len(codes)
        if n > 0xFFFF:
            raise ValueError(f"a scan has at most 65535 beams, got {n}")
        out = self.percept_type()
        buf = codes.ctypes.data_as(ctypes.POINTER(ctypes.c_uint16))
        amin, ainc = semantics.angle_code(angle_min), semantics.angle_code(angle_increment)
        self.fn("perceive_ex")(buf, n, amin, ainc, ctypes.byref(out))
        return tuple(int(getattr(out, field[0])) for field in out._fields_)


def range_codes(ranges_m: Iterable[float]) -> npt.NDArray[np.uint16]:
    """``semantics.range_code`` of every beam at once (the simulator's scans are numpy arrays);
    tests/test_conformance.py checks that the two agree on every float."""
    r = np.asarray(list(ranges_m) if not isinstance(ranges_m, np.ndarray) else ranges_m, dtype=np.float64)
    with np.errstate(invalid="ignore", over="ignore"):
        mm = r * 1000.0
        codes = np.floor(mm + 0.5)
        np.maximum(codes, 1.0, out=codes)
        codes[~(mm < semantics.RANGE_NONE - 0.5)] = semantics.RANGE_NONE  # inf and beyond
        codes[~(r > 0.0)] = semantics.RANGE_INVALID  # NaN, 0 and negative
    return np.ascontiguousarray(codes.astype(np.uint16))


def _digest(paths: Sequence[Path], *extra: str) -> str:
    h = hashlib.sha256()
    for p in paths:
        h.update(p.read_bytes())
    for e in extra:
        h.update(e.encode())
    return h.hexdigest()[:16]


def _run(cmd: Sequence[str], cwd: Path | None = None, env: dict[str, str] | None = None) -> None:
    try:
        proc = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, check=False)
    except (FileNotFoundError, PermissionError) as e:  # no such tool: a build error, not a write error
        raise BuildError(
            f"{cmd[0]}: cannot run it ({e.strerror}) — install it (scripts/setup-system), or set CC to a C compiler"
        ) from e
    if proc.returncode != 0:
        raise BuildError(f"{' '.join(cmd)} failed:\n{proc.stdout}{proc.stderr}".strip())


def c_compiler() -> str:
    """The C compiler: ``$CC``, else gcc."""
    return os.environ.get("CC", "gcc")


def build_c(spec: Spec, generated: Path, build: Path, sanitize: bool = False) -> Path:
    """Compile generated/c into a shared library (cached by source hash)."""
    source = generated / "c" / f"{spec.name}.c"
    header = source.with_suffix(".h")
    flags = [*C_FLAGS, "-O2", "-shared", "-fPIC", *(SANITIZE if sanitize else ())]
    return compile_library([source], build / f"lib{spec.name}-c-{_digest([source, header], *flags)}.so", flags)


TICK_SOURCE = Path(__file__).with_name("native_tick.c")
TICK_FLAGS = (*C_FLAGS, "-O2", "-ffp-contract=off", "-shared", "-fPIC")


def build_tick(build: Path) -> Path:
    """Compile native_tick.c (cached by source hash)."""
    return compile_library(
        [TICK_SOURCE], build / f"libnativetick-{_digest([TICK_SOURCE], *TICK_FLAGS)}.so", TICK_FLAGS
    )


def compile_library(sources: Sequence[Path], out: Path, flags: Sequence[str]) -> Path:
    """``$CC flags -o out sources -lm`` unless ``out`` exists; written whole, so parallel builds
    share it. Raises BuildError when the compiler fails or cannot be run."""
    if not out.exists():
        out.parent.mkdir(parents=True, exist_ok=True)
        tmp = out.with_suffix(f".{os.getpid()}.tmp")
        _run([c_compiler(), *flags, "-o", str(tmp), *map(str, sources), "-lm"])
        os.replace(tmp, out)
    return out


def cargo_target_dir(generated: Path, build: Path) -> Path:
    """One cargo target directory per generated tree: two trees of the same crate name
    must never overwrite each other's library."""
    key = hashlib.sha256(str(generated.resolve()).encode()).hexdigest()[:12]
    return (build / "cargo" / key).absolute()


def build_rust(spec: Spec, generated: Path, build: Path) -> Path:
    """``cargo build --release`` of generated/rust/cdylib; the cdylib is copied to a name unique to
    its sources, so a process never dlopens a stale library of the same path."""
    crate = generated / "rust"
    if shutil.which("cargo") is None:
        raise BuildError("cargo is not installed — install Rust 1.78 or newer (scripts/setup-system, or rustup)")
    sources = [crate / "Cargo.toml", crate / "src" / "lib.rs", crate / "cdylib" / "Cargo.toml"]
    out = build / f"lib{spec.name}-rust-{_digest(sources)}.so"
    if not out.exists():
        target_dir = cargo_target_dir(generated, build)
        env = {**os.environ, "CARGO_TARGET_DIR": str(target_dir)}
        _run(["cargo", "build", "--release", "--quiet", "--offline"], cwd=crate / "cdylib", env=env)
        tmp = out.with_suffix(f".{os.getpid()}.tmp")
        shutil.copyfile(target_dir / "release" / f"lib{spec.name}_ffi.so", tmp)
        os.replace(tmp, out)
    return out


def load_python(spec: Spec, generated: Path) -> ModuleType:
    """Import generated/python/<name> under a name unique to its spec hash."""
    init = generated / "python" / spec.name / "__init__.py"
    unique = f"_wallspec_{spec.name}_{spec.sha256[:12]}"
    if unique in sys.modules:
        return sys.modules[unique]
    loader_spec = importlib.util.spec_from_file_location(unique, init)
    if loader_spec is None or loader_spec.loader is None:
        raise BuildError(f"cannot import {init}")
    module = importlib.util.module_from_spec(loader_spec)
    sys.modules[unique] = module
    loader_spec.loader.exec_module(module)
    return module


def generated_for(spec: Spec, generated: Path, build: Path) -> Path:
    """The generated tree for this spec: ``generated`` if it was made from it, else a
    fresh rendering under build/ (e.g. for spec/current_only.yaml)."""
    vectors = generated / "vectors.json"
    if vectors.exists() and f'"sha256": "{spec.sha256}"' in vectors.read_text(encoding="utf-8"):
        return generated
    from wallspec.codegen.generate import render_all
    from wallspec.codegen.writer import write_tree

    tree = build / f"generated-{spec.name}-{spec.sha256[:12]}"
    write_tree(tree, render_all(spec))
    return tree


def load_target(
    impl: str, spec: Spec, generated: Path | None = None, build: Path | None = None, sanitize: bool = False
) -> Target:
    """One implementation of the spec by name: reference, python, c or rust. ``generated`` and
    ``build`` default to the spec's project's (see wallspec.spec.project)."""
    if impl == "reference":
        return Reference(spec)
    generated = generated_dir(spec.path) if generated is None else generated
    build = build_dir(spec.path) if build is None else build
    return load_built(impl, spec, generated_for(spec, generated, build), build, sanitize)


def load_built(impl: str, spec: Spec, tree: Path, build: Path, sanitize: bool = False) -> Target:
    """One implementation of the spec from ``tree``, a generated tree the caller knows was made
    from it (a simulation worker's copy of the files its job carried), built into ``build``."""
    if impl == "reference":
        return Reference(spec)
    if impl == "python":
        return PythonModule(load_python(spec, tree))
    if impl == "c":
        return NativeLibrary("c", build_c(spec, tree, build, sanitize), spec)
    if impl == "rust":
        return NativeLibrary("rust", build_rust(spec, tree, build), spec)
    raise ValueError(f"unknown implementation '{impl}' — use one of {', '.join(IMPLEMENTATIONS)}")

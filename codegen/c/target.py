"""Build and load the generated C: ``<prefix>.c`` compiled into a shared library in the build
cache, loaded through ctypes with the signatures of the one ABI description (:mod:`.abi`). The
Rust cdylib exports the same ABI and loads the same way (:class:`NativeLibrary`)."""

from __future__ import annotations

import ctypes
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from wallspec.spec import semantics
from wallspec.spec.model import Spec

from ..build import C_FLAGS, NUMPY_EXACT_FLAGS, SANITIZE, BuildError, c_library
from ..targets import PerceptTuple, Stepper
from . import abi

TICK_SOURCE = Path(__file__).with_name("native_tick.c")

_SCALARS: dict[str, Any] = {
    "void": None,
    "uint8_t": ctypes.c_uint8,
    "int8_t": ctypes.c_int8,
    "uint16_t": ctypes.c_uint16,
    "int16_t": ctypes.c_int16,
    "int32_t": ctypes.c_int32,
    "uint32_t": ctypes.c_uint32,
    "size_t": ctypes.c_size_t,
}


def _ctypes_of(ctype: str, structs: dict[str, type[ctypes.Structure]]) -> Any:
    """The ctypes type of a C type as the ABI spells it: ``const uint16_t *`` is POINTER(c_uint16)."""
    base = ctype.removeprefix("const ").rstrip(" *")
    scalar = structs[base] if base in structs else _SCALARS[base]
    return ctypes.POINTER(scalar) if ctype.endswith("*") else scalar


def _struct(name: str, fields: Sequence[abi.Field]) -> type[ctypes.Structure]:
    return type(name, (ctypes.Structure,), {"_fields_": [(f.name, _SCALARS[f.ctype]) for f in fields]})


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


class _TickStruct(ctypes.Structure):  # native_tick.c's nt_tick_t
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
        described = abi.describe(spec)
        self.state_type = _struct("State", described.state)
        self.percept_type = _struct("Percept", described.percept)
        structs = {described.state_type: self.state_type, described.percept_type: self.percept_type}
        self._prefix = described.prefix
        self._fns: dict[str, Any] = {}  # looked up once: attribute lookup on a CDLL is slow
        for function in described.functions:
            fn = self.fn(function.short)
            fn.restype = _ctypes_of(function.returns, structs)
            fn.argtypes = [_ctypes_of(p.ctype, structs) for p in function.params]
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
            raise BuildError(
                f"{self.name}: {self._prefix}_perceive gave k={k} but _perceive_ex k={out.k}",
                "the two must agree: report the spec, the generated code is wrong",
            )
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


def build_c(spec: Spec, generated: Path, build: Path, sanitize: bool = False) -> Path:
    """Compile generated/c into a shared library in the cache ``build``."""
    source = generated / "c" / f"{spec.name}.c"
    flags = [*C_FLAGS, "-O2", "-shared", "-fPIC", *(SANITIZE if sanitize else ())]
    return c_library(f"{spec.name}-c", [source], flags, build, inputs=[source.with_suffix(".h")])


def build_tick(build: Path) -> Path:
    """Compile native_tick.c into the cache ``build``."""
    return c_library("nativetick", [TICK_SOURCE], NUMPY_EXACT_FLAGS, build)


def load_c(spec: Spec, generated: Path, build: Path, sanitize: bool = False) -> NativeLibrary:
    return NativeLibrary("c", build_c(spec, generated, build, sanitize), spec)

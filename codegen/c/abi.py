"""The pinned C ABI, described once: the structs and functions ``<prefix>.h`` declares. The header
template renders its declarations from this description, and the ctypes loader
(:mod:`wallspec.codegen.c.target`) takes its signatures from it, so the two cannot drift.

C types are spelt as the header spells them (``const uint16_t *``, ``wf_state_t *``)."""

from __future__ import annotations

from dataclasses import dataclass

from wallspec.spec import semantics
from wallspec.spec.model import Spec

from .. import motion_view

#: The counter's C type by its storage bits.
FX_TYPES = {8: ("int8_t", "uint8_t"), 16: ("int16_t", "uint16_t"), 32: ("int32_t", "uint32_t")}


@dataclass(frozen=True)
class Field:
    """A struct member; ``doc`` is the header's comment on it."""

    ctype: str
    name: str
    doc: str

    @property
    def declaration(self) -> str:
        return f"{self.ctype} {self.name};  /* {self.doc} */"


@dataclass(frozen=True)
class Param:
    ctype: str
    name: str

    @property
    def declaration(self) -> str:
        return f"{self.ctype}{self.name}" if self.ctype.endswith("*") else f"{self.ctype} {self.name}"


@dataclass(frozen=True)
class Function:
    """``<returns> <prefix>_<short>(<params>)``."""

    short: str
    returns: str
    params: tuple[Param, ...]


@dataclass(frozen=True)
class Abi:
    prefix: str
    state: tuple[Field, ...]
    percept: tuple[Field, ...]
    functions: tuple[Function, ...]

    @property
    def state_type(self) -> str:
        return f"{self.prefix}_state_t"

    @property
    def percept_type(self) -> str:
        return f"{self.prefix}_percept_t"

    def function(self, short: str) -> Function:
        return next(f for f in self.functions if f.short == short)

    def declaration(self, short: str) -> str:
        """The function's prototype as the header writes it."""
        f = self.function(short)
        params = ", ".join(p.declaration for p in f.params)
        return f"{f.returns} {self.prefix}_{f.short}({params});"


def describe(spec: Spec) -> Abi:
    """The ABI of the spec's generated C (and of the Rust cdylib, which exports the same)."""
    p = spec.c_prefix
    state, percept = f"{p}_state_t", f"{p}_percept_t"
    n = len(spec.states)
    scan = (
        Param("const uint16_t *", "ranges_mm"),
        Param("uint16_t", "n"),
        Param("int32_t", "angle_min_mdeg"),
        Param("int32_t", "angle_increment_mdeg"),
    )
    functions = (
        Function("init", "void", (Param(f"{state} *", "s"),)),
        Function("classify", "uint8_t", tuple(Param("uint8_t", s.name) for s in spec.sensors)),
        Function("decide", "int8_t", (Param("uint8_t", "k"), Param("uint8_t", "k1"), Param("int32_t", "fx"))),
        Function("step", "int8_t", (Param(f"{state} *", "s"), Param("uint8_t", "k"))),
        Function("perceive", "uint8_t", scan),
        Function("perceive_ex", "void", (*scan, Param(f"{percept} *", "out"))),
        Function(
            "command",
            "void",
            (
                Param(f"const {state} *", "s"),
                Param("int8_t", "action"),
                Param(f"const {percept} *", "p"),
                Param("int16_t *", "v_mmps"),
                Param("int16_t *", "omega_mradps"),
            ),
        ),
        Function(
            "run",
            "int8_t",
            (
                Param(f"{state} *", "s"),
                Param("const uint8_t *", "ks"),
                Param("int8_t *", "actions"),
                Param("size_t", "n"),
            ),
        ),
    )
    fx_type = FX_TYPES[spec.counter.storage_bits][0]
    return Abi(
        p,
        (Field("uint8_t", "k1", "previous state"), Field(fx_type, "fx", "rotation counter")),
        _percept_fields(spec, n),
        functions,
    )


def _percept_fields(spec: Spec, states: int) -> tuple[Field, ...]:
    """The percept's members in semantics.percept_fields' order, with the header's comments."""
    sides = {side.sensor: side for side in motion_view.build(spec).sides}
    lookahead = f"{spec.c_prefix.upper()}_GUARD_LOOKAHEAD_MM"
    docs = {"k": f"the state of the scan, 1..{states}", "clear_mm": f"the guard's free travel ahead, 0..{lookahead}"}
    for name, side in sides.items():
        docs[f"{name}_mm"] = (
            f"nearest valid return in the {side.sectors_text} ({side.way} side), "
            f"{spec.c_prefix.upper()}_RANGE_NONE if none"
        )
        docs[f"{name}_mdeg"] = "its bearing in [-180000, 180000), 0 if none"
    return tuple(Field(ctype, name, docs[name]) for name, ctype in semantics.percept_fields(spec))

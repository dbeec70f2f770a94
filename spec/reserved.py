"""Names a spec may not use: they would collide with C, Rust or Python in generated code,
and the identifiers the generated C declares, to find two spec names that meet in one."""

from __future__ import annotations

import keyword
from collections.abc import Iterable
from typing import TypeVar

# C99 to C23 keywords, preprocessor words, GNU C extensions (gnu99), and the keywords and
# alternative operator spellings of C++ (the header is included from C++ through
# `extern "C"`, where a parameter named `this` or `new` breaks it).
C_KEYWORDS = frozenset(
    """
    auto break case char const continue default do double else enum extern float for goto if
    inline int long register restrict return short signed sizeof static struct switch typedef
    union unsigned void volatile while bool true false main include define
    alignas alignof constexpr nullptr static_assert thread_local typeof typeof_unqual defined asm
    and and_eq bitand bitor catch char8_t char16_t char32_t class compl concept consteval
    constinit const_cast co_await co_return co_yield decltype delete dynamic_cast explicit
    export friend mutable namespace new noexcept not not_eq operator or or_eq private
    protected public reinterpret_cast requires static_cast template this throw try typeid
    typename using virtual wchar_t xor xor_eq import module final override
""".split()
)
RUST_KEYWORDS = frozenset(
    """
    as async await break const continue crate dyn else enum extern false fn for if impl in let
    loop match mod move mut pub ref return self static struct super trait true type unsafe use
    where while abstract become box do final macro override priv typeof unsized virtual yield
    try gen union core std alloc i8 i16 i32 i64 u8 u16 u32 u64 usize isize
""".split()
)
PYTHON_NAMES = frozenset(keyword.kwlist) | frozenset(
    """
    int bool str list dict tuple len range object type print self cls os sys typing none true false
""".split()
)
# Names the generated code itself uses for parameters and locals.
# A followed sector's name prefixes locals beside the perception's parameters (ranges_mm, ...).
GENERATED_LOCALS = frozenset(
    """
    k k1 fx s cell index cw state action controller ranges angle_min angle_increment
""".split()
)

# meta.name names the header: one named like a standard header would be found by the
# header's own #include <stdint.h> once its directory is on the include path.
C_HEADERS = frozenset(
    """
    assert complex ctype errno fenv float inttypes iso646 limits locale math setjmp signal stdalign
    stdarg stdatomic stdbit stdbool stdckdint stddef stdint stdio stdlib stdnoreturn string tgmath
    threads time uchar wchar wctype io pgmspace interrupt sfr_defs common version
""".split()
)

RESERVED = C_KEYWORDS | RUST_KEYWORDS | PYTHON_NAMES | GENERATED_LOCALS

Origin = TypeVar("Origin")


def c_identifiers(
    prefix: str,
    module: str,
    actions: Iterable[tuple[str, Origin]],
    states: Iterable[tuple[str, Origin]],
    sensors: Iterable[tuple[str, Origin]],
    module_origin: Origin,
) -> list[tuple[str, Origin | None]]:
    """Every file-scope identifier of the generated C (header and source), each with the
    spec name it comes from (None for the generator's own). codegen/c renders these
    names; tests/test_identifiers.py checks the list against its output."""
    p, big = prefix, prefix.upper()
    fixed = [
        *(f"{big}_{n}" for n in ("SPEC_SHA256", "THRESHOLD_M", "THRESHOLD_MM", "NUM_STATES", "FX_MIN", "FX_MAX")),
        *(f"{big}_{n}" for n in ("FLASH", "READ", "READ16", "RANGE_INVALID", "RANGE_NONE")),
        *(f"{p}_{n}" for n in ("state_t", "init", "classify", "decide", "step", "state_of", "rules", "cell")),
        *(f"{p}_{n}" for n in ("run", "pairs", "move", "stop", "at_stop")),  # the batch step (host builds)
        *(f"{p}_{n}" for n in ("percept_t", "perceive", "perceive_ex", "command", "in_arc", "wrap", "motion")),
        *(f"{big}_GUARD_{n}" for n in ("WIDTH_MM", "LOOKAHEAD_MM")),  # the collision guard (safety block)
        *(f"{p}_{n}" for n in ("beam_clearance", "isqrt", "sin", "sin_q14")),
        "CODE_MIN",
        "CELL",
        "PAIR",
        "FULL_TURN_MDEG",
        "HALF_TURN_MDEG",
    ]
    out: list[tuple[str, Origin | None]] = [(name, None) for name in fixed]
    out.append((f"{module.upper()}_H", module_origin))  # the header guard
    for name, origin in actions:
        a = name.upper()
        out += [(f"{big}_ACTION_{a}", origin)]
        out += [(f"{big}_{a}_{unit}", origin) for unit in ("V_MPS", "OMEGA_RADPS", "V_MMPS", "OMEGA_MRADPS")]
    out += [(f"{big}_STATE_{name.upper()}", origin) for name, origin in states]
    for name, origin in sensors:
        ends = ("FROM_DEG", "TO_DEG", "START_MDEG", "SPAN_MDEG")
        out += [(f"{big}_SENSOR_{name.upper()}_{end}", origin) for end in ends]
    return out


def clash(name: str) -> str | None:
    """Which language reserves ``name``, or None if it is free."""
    for label, names in (
        ("a C or C++ keyword", C_KEYWORDS),
        ("a Rust keyword or type", RUST_KEYWORDS),
        ("a Python keyword or builtin", PYTHON_NAMES),
        ("a name the generated code uses", GENERATED_LOCALS),
    ):
        if name in names:
            return label
    return None

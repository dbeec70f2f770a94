"""Names a spec may not use: they would collide with C, Rust or Python in generated code."""

from __future__ import annotations

import keyword

C_KEYWORDS = frozenset(
    """
    auto break case char const continue default do double else enum extern float for goto if
    inline int long register restrict return short signed sizeof static struct switch typedef
    union unsigned void volatile while bool true false main include define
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
GENERATED_LOCALS = frozenset(["k", "k1", "fx", "s", "cell", "index", "cw", "state", "action", "controller"])

RESERVED = C_KEYWORDS | RUST_KEYWORDS | PYTHON_NAMES | GENERATED_LOCALS


def clash(name: str) -> str | None:
    """Which language reserves ``name``, or None if it is free."""
    for label, names in (
        ("a C keyword", C_KEYWORDS),
        ("a Rust keyword or type", RUST_KEYWORDS),
        ("a Python keyword or builtin", PYTHON_NAMES),
        ("a name the generated code uses", GENERATED_LOCALS),
    ):
        if name in names:
            return label
    return None

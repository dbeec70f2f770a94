"""Flood specs: the paper spec grown to just under the loader's size cap with one kind of
repeated entry, the inputs that once made loading quadratic (tests and `make bench`)."""

from __future__ import annotations

from collections.abc import Callable

from tests.support.specgen import PAPER
from wallspec.spec.yamlsafe import MAX_BYTES


def _grow(old: str, entry: Callable[[int], str], before: str | None = None, after: str | None = None) -> bytes:
    """The paper spec with ``old`` (a piece of it) replaced by ``before``, entries and
    ``after`` (``old`` and nothing by default), as many entries as stay within MAX_BYTES."""
    text = PAPER.read_text(encoding="utf-8")
    assert old in text, old
    before = old if before is None else before
    after = "" if after is None else after
    budget = MAX_BYTES - len(text.encode("utf-8")) + len(old) - len(before) - len(after)
    parts: list[str] = []
    while budget >= len(piece := entry(len(parts))):
        parts.append(piece)
        budget -= len(piece)
    return text.replace(old, before + "".join(parts) + after, 1).encode("utf-8")


def unknown_keys() -> bytes:
    """About 80,000 unknown keys in `meta`."""
    return _grow("meta:\n", lambda i: f"  x{i}: 1\n")


def invariants() -> bytes:
    """About 14,000 invariants, each valid on its own."""
    return _grow(
        "  invariants:\n", lambda i: f"    - {{name: i{i}, doc: d, when: {{front: true}}, forbid: [forward]}}\n"
    )


def when_list() -> bytes:
    """A `when` list of state 1 that fills the file."""
    cube = "{front: false, left: false, right: false}"
    line = f"  1: {{name: clear, when: {cube}}}\n"
    return _grow(line, lambda i: f"{cube}, ", "  1: {name: clear, when: [", f"{cube}]}}\n")


def examples() -> bytes:
    """About 20,000 narrated examples."""
    return _grow("examples:\n", lambda i: f"  - {{ref: r{i}, k: 2, k1: 1, action: forward}}\n")


FLOODS: dict[str, Callable[[], bytes]] = {
    "unknown_keys": unknown_keys,
    "invariants": invariants,
    "when_list": when_list,
    "examples": examples,
}

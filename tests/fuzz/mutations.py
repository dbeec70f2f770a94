"""Mutations of valid inputs, shared by the bounded fuzz tests and ``tests/fuzz/run.py``.

A spec (or world) file is parsed to plain data, then nodes are deleted, duplicated,
retyped or renamed; the result is written back as YAML, and sometimes the text is then
damaged byte by byte (random bytes, dropped or repeated lines, YAML syntax fragments).
The property under test is that the loader either accepts the file or reports each
problem as one well-formed line, and never raises anything else.
"""

from __future__ import annotations

import copy
import io
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hypothesis import strategies as st
from ruamel.yaml import YAML

from wallspec.spec import SpecError, load
from wallspec.spec.errors import Location, Problem, printable
from wallspec.spec.loader import display_path
from wallspec.spec.yamlsafe import read

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "spec" / "wall_following.yaml"
WORLDS = ROOT / "sim" / "worlds"
ERROR_LINE = re.compile(r"^(?P<file>.+?):(?P<line>\d+):(?P<col>\d+): (?P<what>.+) — (?P<fix>.+)$")
MAX_LINE = 400  # the CLI prints problems on a console this wide

Data = Any  # plain YAML data: dict, list, str, int, float, bool or None
NodePath = tuple[str | int, ...]

# Values a mutation may put in place of a node: the plain types, their edge cases, and the
# names and numbers most likely to slip past a check.
NAMES = [
    "fx", "forward", "left", "right", "stop", "front", "int", "match", "lambda", "index", "num_states",
    "int8_max", "uint8_t", "wf_state_of", "a*/b", 'x"y', "#include <x.h>", "caf\u00e9", "st\u043ep", "",
]  # fmt: skip
NUMBERS = [0, 1, -1, 2, 7, 8, 9, 16, 32, 127, 128, -128, -129, 255, 256, 2**31 - 1, 2**31, -(2**63), 10**30]
FLOATS = [0.0, -0.0, 1e-300, 1e300, 1e6, 1e7, math.nan, math.inf, -math.inf, 0.5]
SCALARS = st.one_of(
    st.none(),
    st.booleans(),
    st.sampled_from(NUMBERS),
    st.integers(),
    st.sampled_from(FLOATS),
    st.floats(),
    st.sampled_from(NAMES),
    st.text(max_size=12),
)
VALUES = st.one_of(
    SCALARS,
    st.lists(SCALARS, max_size=4),
    st.dictionaries(st.one_of(st.sampled_from(NAMES), st.integers(0, 9)), SCALARS, max_size=3),
)
# Byte strings that mean something to YAML, to the loader or to a terminal.
FRAGMENTS = [
    b"&a ", b"*a", b"!!python/object/apply:os.system ", b"!!binary ", b"!include ", b"<<: ", b"? ", b"\t",
    b"\xef\xbb\xbf", b"{", b"}", b"[", b"]", b'"', b"'", b": ", b"- ", b"#", b"|", b">", b"\x00", b"\xff",
    b"\xc3", b"\r", b"\x85", b"\xe2\x80\xa8", b"%YAML 1.1\n---\n", b"---\n", b"...\n", b"~", b".nan", b"0x", b"1e400",
    b"[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[", b"\\u202e", b'"\\ud800"', b"2020-01-01", b"yes",
]  # fmt: skip


def plain(path: Path) -> Data:
    """A valid file's content as plain data (the loader's own reader)."""
    return read(path).data


def dump(data: Data) -> bytes:
    """Plain data as YAML text; anchors never appear (every value is written out)."""
    yaml = YAML(typ="safe", pure=True)
    yaml.default_flow_style = None
    yaml.representer.ignore_aliases = lambda *_: True
    out = io.StringIO()
    yaml.dump(data, out)
    return out.getvalue().encode("utf-8")


def _paths(data: Data, here: NodePath = ()) -> list[NodePath]:
    found = [here]
    if isinstance(data, dict):
        for key, value in data.items():
            found += _paths(value, (*here, key))
    elif isinstance(data, list):
        for i, value in enumerate(data):
            found += _paths(value, (*here, i))
    return found


def _parent(data: Data, path: NodePath) -> Any:
    for part in path[:-1]:
        data = data[part]
    return data


@st.composite
def mutated_data(draw: st.DrawFn, base: Data) -> Data:
    """``base`` after one to four node mutations: delete, duplicate, retype, rename."""
    data = copy.deepcopy(base)
    for _ in range(draw(st.integers(1, 4))):
        paths = [p for p in _paths(data) if p]
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent, last = _parent(data, path), path[-1]
        op = draw(st.sampled_from(["delete", "duplicate", "retype", "rename"]))
        if op == "delete":
            del parent[last]
        elif op == "duplicate" and isinstance(parent, list):
            parent.insert(int(last), copy.deepcopy(parent[int(last)]))
        elif op == "duplicate":  # a copy of the value under another key of the same mapping
            parent[draw(st.one_of(st.sampled_from(NAMES), st.integers(0, 9)))] = copy.deepcopy(parent[last])
        elif op == "retype":
            parent[last] = draw(VALUES)
        elif isinstance(parent, dict):  # rename the key, keeping its value
            parent[draw(st.one_of(st.sampled_from(NAMES), st.integers(-1, 10), st.text(max_size=6)))] = parent.pop(last)
    return data


@st.composite
def damaged_bytes(draw: st.DrawFn, text: bytes) -> bytes:
    """``text`` after zero to three byte-level mutations."""
    for _ in range(draw(st.integers(0, 3))):
        at = draw(st.integers(0, len(text)))
        lines = text.splitlines(keepends=True)
        line = draw(st.integers(0, max(0, len(lines) - 1)))
        op = draw(st.sampled_from(["insert", "fragment", "overwrite", "cut", "repeat_line", "drop_line", "truncate"]))
        if op == "insert":
            text = text[:at] + draw(st.binary(min_size=1, max_size=8)) + text[at:]
        elif op == "fragment":
            text = text[:at] + draw(st.sampled_from(FRAGMENTS)) + text[at:]
        elif op == "overwrite":
            text = text[:at] + bytes([draw(st.integers(0, 255))]) + text[at + 1 :]
        elif op == "cut":
            text = text[:at] + text[at + draw(st.integers(1, 40)) :]
        elif op == "repeat_line" and lines:  # a repeated line is a duplicate key, usually
            text = b"".join([*lines[: line + 1], lines[line], *lines[line + 1 :]])
        elif op == "drop_line" and lines:
            text = b"".join([*lines[:line], *lines[line + 1 :]])
        elif op == "truncate":
            text = text[:at]
    return text


@st.composite
def mutated_file(draw: st.DrawFn, original: bytes, base: Data) -> bytes:
    """A valid file mutated as data, as text, or both."""
    start = dump(draw(mutated_data(base))) if draw(st.integers(0, 3)) else original
    return bytes(draw(damaged_bytes(start)))


def spec_mutations() -> st.SearchStrategy[bytes]:
    """Mutations of the paper spec."""
    return mutated_file(PAPER.read_bytes(), plain(PAPER))


def problem_is_well_formed(problem: Problem, file: str) -> str | None:
    """What is wrong with how a problem about ``file`` is reported, or None."""
    text = str(problem)
    where = problem.location
    if not isinstance(where, Location) or where.file != file or where.line < 1 or where.col < 1:
        return f"bad location {where!r}"
    if len(text.splitlines()) != 1 or text != text.strip():
        return f"not one line: {text!r}"
    if len(text) > MAX_LINE:
        return f"{len(text)} characters long: {text[:80]!r}..."
    match = ERROR_LINE.match(text)
    if match is None or match["file"] != printable(file) or not problem.fix.strip():
        return f"not 'file:line:col: what — fix': {text!r}"
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return f"cannot be printed: {text!r}"
    return None


@dataclass
class Tally:
    """What a fuzz run has seen so far."""

    accepted: int = 0
    refused: int = 0
    kinds: dict[str, int] = field(default_factory=dict)  # problem wording, numbers stripped -> count

    def refusal(self, problems: list[Problem]) -> None:
        self.refused += 1
        for p in problems[:3]:
            kind = re.sub(r"'[^']*'|\d+", "_", p.what)[:60]
            self.kinds[kind] = self.kinds.get(kind, 0) + 1


def check_spec_file(path: Path, tally: Tally | None = None, render: bool = True) -> None:
    """The property: load, check (and render, when the tables are well-formed) without any
    exception but SpecError, whose problems are all well-formed lines."""
    from wallspec.verify.checks import run_checks

    try:
        spec = load(path)
    except SpecError as e:
        assert e.problems, "SpecError without problems"
        for problem in e.problems:
            wrong = problem_is_well_formed(problem, display_path(path))
            assert wrong is None, wrong
        if tally is not None:
            tally.refusal(e.problems)
        return
    results = run_checks(spec)
    crashed = [r for r in results if r.status == "error" and not r.skipped]
    assert not crashed, f"checks crashed: {[(r.name, r.message) for r in crashed]}"
    if tally is not None:
        tally.accepted += 1
    if render and all(r.status == "proved" for r in results if r.wellformedness):
        from wallspec.codegen.generate import render_all

        assert render_all(spec)


def world_mutations() -> st.SearchStrategy[bytes]:
    """Mutations of the built-in worlds."""
    worlds = sorted(WORLDS.glob("*.yaml"))
    return st.sampled_from(worlds).flatmap(lambda w: mutated_file(w.read_bytes(), plain(w)))


def check_world_file(path: Path, tally: Tally | None = None) -> None:
    """The property for worlds: load_world returns a World or raises a one-line WorldError."""
    from wallspec.sim.world import WorldError, load_world

    try:
        load_world(path)
    except WorldError as e:
        text = str(e)
        if len(text.splitlines()) != 1 or not ERROR_LINE.match(text):
            raise AssertionError(f"malformed WorldError: {text!r}") from e
        if tally is not None:
            tally.refused += 1
        return
    if tally is not None:
        tally.accepted += 1

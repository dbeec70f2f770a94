"""The language-neutral view every emitter renders: resolved rows, the classify table,
and the spec origin of each, so templates only format."""

from __future__ import annotations

import re
from dataclasses import dataclass
from itertools import product

from spec.model import DIRECTIONS, Action, Spec
from spec.semantics import classify, resolve

from . import GENERATOR


def comment_text(text: str) -> str:
    """Free text made safe for any comment or docstring: one line, no comment closers."""
    text = re.sub(r"[\x00-\x1f\x7f\u2028\u2029]+", " ", text)
    text = re.sub(r"\s+", " ", text).strip()
    for token, safe in (("*/", "* /"), ("/*", "/ *"), ('"""', "'''"), ("\\", "/")):
        text = text.replace(token, safe)
    return text


@dataclass(frozen=True)
class Row:
    """One k of the resolved table: the (cw, ccw) action of each column k1."""

    k: int
    state: str
    cells: tuple[tuple[str, str], ...]
    origin: str  # e.g. "spec/x.yaml:52 (Table 1 row 1), :64 (cw), :72 (ccw)"


@dataclass(frozen=True)
class Combination:
    """One entry of classify's lookup: sensor flags (bit i = sensor i) -> state."""

    index: int
    flags: tuple[bool, ...]
    k: int
    state: str
    origin: str


@dataclass(frozen=True)
class View:
    spec: Spec
    generator: str
    rows: tuple[Row, ...]
    combinations: tuple[Combination, ...]
    actions: tuple[Action, ...]
    code_min: int
    invalid_origin: str
    counter_origin: str

    @property
    def n(self) -> int:
        return len(self.spec.states)

    @property
    def title(self) -> str:
        return comment_text(self.spec.title)

    @property
    def source(self) -> str:
        return comment_text(self.spec.source)


def _line(spec: Spec, line: int) -> str:
    return f"{spec.path}:{line}"


def build(spec: Spec) -> View:
    """The view of a spec that passed the well-formedness checks (no holes)."""
    ids = list(spec.state_ids)
    rows = []
    for k in ids:
        cells = tuple((resolve(spec, k, k1, "cw"), resolve(spec, k, k1, "ccw")) for k1 in ids)
        origin = f"{_line(spec, spec.table_rows[k].line)} (Table 1 row {k})"
        for way in DIRECTIONS:
            where = spec.tiebreak_rows[way].get(k)
            if where is not None:
                origin += f", :{where.line} ({way})"
        rows.append(Row(k, spec.state(k).name, cells, origin))
    combos = []
    for index, bits in enumerate(product((False, True), repeat=len(spec.sensors))):
        flags = tuple(reversed(bits))  # flags[i] is bit i of index
        k = classify(spec, flags)
        combos.append(Combination(index, flags, k, spec.state(k).name, _line(spec, spec.state(k).location.line)))
    invalid = spec.locations["invalid_input"]
    return View(
        spec=spec,
        generator=GENERATOR,
        rows=tuple(rows),
        combinations=tuple(combos),
        actions=tuple(sorted(spec.actions, key=lambda a: -a.code)),
        code_min=min(a.code for a in spec.actions),
        invalid_origin=_line(spec, invalid.line),
        counter_origin=_line(spec, spec.counter.location.line),
    )

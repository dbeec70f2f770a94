"""The language-neutral view every emitter renders: resolved rows, the classify table,
and the spec origin of each, so templates only format."""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Sequence
from dataclasses import dataclass, replace
from itertools import product

from wallspec.spec.model import DIRECTIONS, Action, Spec
from wallspec.spec.semantics import classify, resolve

from . import GENERATOR


def _visible(ch: str) -> bool:
    # Control, format (bidi overrides: gcc -Wbidi-chars and rustc reject them in comments),
    # surrogate, private-use and unassigned characters, and the line/paragraph separators.
    category = unicodedata.category(ch)
    return category[0] != "C" and category not in ("Zl", "Zp")


def comment_text(text: str) -> str:
    """Free text made safe for any comment, docstring or quoted TOML string (Cargo.toml and
    pyproject.toml quote the title): one line, no comment closers, no double quotes or
    backslashes, no trigraphs, nothing invisible."""
    text = "".join(ch if _visible(ch) else " " for ch in text)
    text = re.sub(r"\s+", " ", text).strip()
    # Backslashes first: turned into slashes, they could otherwise close a comment ("*\\").
    for token, safe in (("\\", "/"), ("*/", "* /"), ("/*", "/ *"), ('"', "'")):
        text = text.replace(token, safe)
    # C99 reads ??/ as a backslash, which at the end of a comment line splices the next one
    # (gcc -Wtrigraphs); no two question marks may touch.
    return re.sub(r"\?(?=\?)", "? ", text)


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
class CounterMove:
    """How fx moves after a step whose previous state is ``k1``: by ``move``, unless fx is at the
    bound ``stop`` ("MAX" or "MIN"; None when it does not move), where a wrapping counter becomes
    ``at_stop``, the other bound. A k1 that moves nothing has 0 -> 0 + 0, so one formula serves all."""

    k1: int
    state: str
    move: int
    stop: str | None
    at_stop: str | None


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
    counter_moves: tuple[CounterMove, ...]
    failed_proofs: tuple[str, ...] = ()  # checks that failed, when generated with --allow-failed-proofs

    @property
    def failed_warning(self) -> str:
        """The header line of code generated from a spec whose proofs failed."""
        return failed_proofs_warning(self.failed_proofs)

    @property
    def n(self) -> int:
        return len(self.spec.states)

    @property
    def title(self) -> str:
        return comment_text(self.spec.title)

    @property
    def source(self) -> str:
        return comment_text(self.spec.source)


def failed_proofs_warning(failed: Sequence[str]) -> str:
    return (f"WARNING: PROOFS FAILED ({', '.join(failed)}): generated with --allow-failed-proofs; "
            "not fit to run on a robot")


def _line(spec: Spec, line: int) -> str:
    return f"{spec.path}:{line}"


def build(spec: Spec) -> View:
    """The view of a spec that passed the well-formedness checks (no holes)."""
    spec = replace(spec, path=comment_text(spec.path))  # quoted in every header and origin comment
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
    moves = []
    for st in spec.states:
        if st.id in spec.counter.increment_when_k1:
            moves.append(CounterMove(st.id, st.name, 1, "MAX", "MIN"))
        elif st.id in spec.counter.decrement_when_k1:
            moves.append(CounterMove(st.id, st.name, -1, "MIN", "MAX"))
        else:
            moves.append(CounterMove(st.id, st.name, 0, None, None))
    return View(
        spec=spec,
        generator=GENERATOR,
        rows=tuple(rows),
        combinations=tuple(combos),
        actions=tuple(sorted(spec.actions, key=lambda a: -a.code)),
        code_min=min(a.code for a in spec.actions),
        invalid_origin=_line(spec, invalid.line),
        counter_origin=_line(spec, spec.counter.location.line),
        counter_moves=tuple(moves),
    )

"""The spec as z3 terms: state predicates, the resolved action, the counter update.

Actions are encoded by their integer codes; ``HOLE`` stands for "no entry", so a
table with holes still has a total encoding that the checks can reason about.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import z3

from wallspec.spec.model import FX, Direction, Spec

HOLE = 1000  # no code can be this: codes fit in 4 bits


class Encoding:
    """z3 views of one spec; terms take z3 expressions and return z3 expressions."""

    def __init__(self, spec: Spec) -> None:
        self.spec = spec
        self.n = len(spec.states)
        self._grids: dict[tuple[str, int, int], z3.ExprRef] = {}
        self._predicates: dict[tuple[int, ...], z3.BoolRef] = {}

    # -- sensors and states -------------------------------------------------
    def sensor_vars(self, prefix: str) -> dict[str, z3.BoolRef]:
        return {s.name: z3.Bool(f"{prefix}{s.name}") for s in self.spec.sensors}

    @staticmethod
    def cube(cube: Iterable[tuple[str, bool]], sensors: dict[str, z3.BoolRef]) -> z3.BoolRef:
        return z3.And(*[sensors[name] if value else z3.Not(sensors[name]) for name, value in cube])

    def predicate(self, k: int, sensors: dict[str, z3.BoolRef]) -> z3.BoolRef:
        key = (k, *(v.get_id() for v in sensors.values()))
        if key not in self._predicates:  # the checks ask for each state over the same sensors often
            self._predicates[key] = z3.Or(*[self.cube(c, sensors) for c in self.spec.state(k).cubes])
        return self._predicates[key]

    def in_state(self, k: z3.ArithRef, sensors: dict[str, z3.BoolRef]) -> z3.BoolRef:
        """k is a state whose predicate holds for these sensor values."""
        return z3.Or(*[z3.And(k == i, self.predicate(i, sensors)) for i in self.spec.state_ids])

    def valid(self, k: z3.ArithRef) -> z3.BoolRef:
        return z3.And(k >= 1, k <= self.n)

    # -- tables -------------------------------------------------------------
    # A table is a nested if-then-else over (k, k1): N^2 leaves, 16 384 at 7 sensors.  Built
    # through z3's Python API that costs about a second per table, so each one is written as
    # SMT-LIB text and parsed by z3 in one call (the very same term, node for node), and kept:
    # every check of a run asks for the same few tables.
    def _grid(self, name: str, k: z3.ArithRef, k1: z3.ArithRef) -> z3.ExprRef:
        key = (name, k.get_id(), k1.get_id())
        if key not in self._grids:
            leaf, default = self._leaves(name)
            self._grids[key] = _parse_grid(k, k1, leaf, default, self.spec.state_ids)
        return self._grids[key]

    def _leaves(self, name: str) -> tuple[dict[tuple[int, int], int | bool], int | bool]:
        """The cells of one named table and its value elsewhere."""
        spec = self.spec
        if name == "fx":
            return {key: c.value == FX for key, c in spec.table.items()}, False
        if name.startswith("tiebreak"):
            listed: Direction = "cw" if name == "tiebreak cw" else "ccw"
            return dict.fromkeys(spec.tiebreak[listed], True), False
        if name == "fixed":
            return {key: spec.code(c.value) for key, c in spec.table.items() if c.value != FX}, HOLE
        way: Direction = "cw" if name == "by cw" else "ccw"
        return {
            key: spec.code(c.value)
            for key, c in spec.tiebreak[way].items()
            if key in spec.table and spec.table[key].value == FX
        }, HOLE

    def is_fx(self, k: z3.ArithRef, k1: z3.ArithRef) -> z3.BoolRef:
        term: z3.BoolRef = self._grid("fx", k, k1)
        return term

    def has_tiebreak(self, way: Direction, k: z3.ArithRef, k1: z3.ArithRef) -> z3.BoolRef:
        term: z3.BoolRef = self._grid(f"tiebreak {way}", k, k1)
        return term

    def action(self, k: z3.ArithRef, k1: z3.ArithRef, cw: z3.BoolRef) -> z3.ArithRef:
        """The resolved action code of valid (k, k1), or HOLE where the tables give none."""
        table = self._grid("fixed", k, k1)  # built in this order, as the checks always have
        tie = z3.If(cw, self._grid("by cw", k, k1), self._grid("by ccw", k, k1))
        return z3.If(self.is_fx(k, k1), tie, table)

    def decide(self, k: z3.ArithRef, k1: z3.ArithRef, fx: z3.BitVecRef) -> z3.ArithRef:
        invalid = z3.IntVal(self.spec.code(self.spec.invalid_action))
        return z3.If(z3.And(self.valid(k), self.valid(k1)), self.action(k, k1, self.clockwise(fx)), invalid)

    # -- the counter --------------------------------------------------------
    def counter_var(self, name: str) -> z3.BitVecRef:
        return z3.BitVec(name, self.spec.counter.width_bits)

    def clockwise(self, fx: z3.BitVecRef) -> z3.BoolRef:
        return fx >= z3.BitVecVal(self.spec.counter.clockwise_when_at_least, fx.size())

    def delta(self, k1: z3.ArithRef) -> z3.ArithRef:
        c = self.spec.counter
        inc = z3.Or(*[k1 == s for s in sorted(c.increment_when_k1)]) if c.increment_when_k1 else z3.BoolVal(False)
        dec = z3.Or(*[k1 == s for s in sorted(c.decrement_when_k1)]) if c.decrement_when_k1 else z3.BoolVal(False)
        return z3.If(inc, z3.IntVal(1), z3.If(dec, z3.IntVal(-1), z3.IntVal(0)))

    def update(self, fx: z3.BitVecRef, k1: z3.ArithRef) -> tuple[z3.BitVecRef, z3.BoolRef]:
        """The counter after a step, as generated code computes it, and whether the
        arithmetic it performs overflows (saturation guards the add when declared)."""
        c = self.spec.counter
        w = c.width_bits
        one = z3.BitVecVal(1, w)
        d = self.delta(k1)
        up, down = d == 1, d == -1
        if c.saturate:
            up = z3.And(up, fx != z3.BitVecVal(c.max, w))
            down = z3.And(down, fx != z3.BitVecVal(c.min, w))
        overflow = z3.Or(
            z3.And(up, z3.Not(z3.BVAddNoOverflow(fx, one, True))),
            z3.And(down, z3.Not(z3.BVSubNoUnderflow(fx, one, True))),
        )
        result = z3.If(up, fx + one, z3.If(down, fx - one, fx))
        return result, overflow


def _literal(value: int | bool) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    # SMT-LIB has no negative literals and ``(- 2)`` parses as an application, not the numeral
    # the Python API makes: negative codes go in as placeholders, substituted after parsing.
    return str(value) if value >= 0 else f"|code {value}|"


def _parse_grid(
    k: z3.ArithRef, k1: z3.ArithRef, leaf: dict[tuple[int, int], int | bool], default: int | bool, ids: Sequence[int]
) -> z3.ExprRef:
    """``If(k == i, If(k1 == j, leaf[i, j], ... default), ... default)`` over the state ids, in
    the order the checks have always built it."""
    kn, k1n = k.decl().name(), k1.decl().name()
    term = _literal(default)
    for i in reversed(ids):
        row = _literal(default)
        for j in reversed(ids):
            if (i, j) in leaf:
                row = f"(ite (= {k1n} {j}) {_literal(leaf[(i, j)])} {row})"
        term = f"(ite (= {kn} {i}) {row} {term})"
    # The comparisons first, in the order the Python API used to make them: z3 numbers its
    # terms as they are made, and which of several counterexamples it finds depends on that.
    atoms = [k1 == j for j in reversed(ids)] + [k == i for i in reversed(ids)]
    sort = "Bool" if isinstance(default, bool) else "Int"
    negatives = sorted({v for v in leaf.values() if not isinstance(v, bool) and v < 0})
    decls = [f"(declare-const {kn} Int)", f"(declare-const {k1n} Int)"]
    decls += [f"(declare-const |code {v}| Int)" for v in negatives]
    text = f"{''.join(decls)}(declare-const |grid value| {sort})(assert (= |grid value| {term}))"
    parsed = z3.parse_smt2_string(text)[0].arg(1)
    grid = z3.substitute(parsed, *[(z3.Int(f"code {v}"), z3.IntVal(v)) for v in negatives]) if negatives else parsed
    del atoms  # the grid holds them now
    return grid

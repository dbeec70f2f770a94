"""The spec as z3 terms: state predicates, the resolved action, the counter update.

Actions are encoded by their integer codes; ``HOLE`` stands for "no entry", so a
table with holes still has a total encoding that the checks can reason about.
"""

from __future__ import annotations

from collections.abc import Iterable

import z3

from wallspec.spec.model import FX, Direction, Spec

HOLE = 1000  # no code can be this: codes fit in 4 bits


class Encoding:
    """z3 views of one spec; terms take z3 expressions and return z3 expressions."""

    def __init__(self, spec: Spec) -> None:
        self.spec = spec
        self.n = len(spec.states)

    # -- sensors and states -------------------------------------------------
    def sensor_vars(self, prefix: str) -> dict[str, z3.BoolRef]:
        return {s.name: z3.Bool(f"{prefix}{s.name}") for s in self.spec.sensors}

    @staticmethod
    def cube(cube: Iterable[tuple[str, bool]], sensors: dict[str, z3.BoolRef]) -> z3.BoolRef:
        return z3.And(*[sensors[name] if value else z3.Not(sensors[name]) for name, value in cube])

    def predicate(self, k: int, sensors: dict[str, z3.BoolRef]) -> z3.BoolRef:
        return z3.Or(*[self.cube(c, sensors) for c in self.spec.state(k).cubes])

    def in_state(self, k: z3.ArithRef, sensors: dict[str, z3.BoolRef]) -> z3.BoolRef:
        """k is a state whose predicate holds for these sensor values."""
        return z3.Or(*[z3.And(k == i, self.predicate(i, sensors)) for i in self.spec.state_ids])

    def valid(self, k: z3.ArithRef) -> z3.BoolRef:
        return z3.And(k >= 1, k <= self.n)

    # -- tables -------------------------------------------------------------
    def _grid(
        self, k: z3.ArithRef, k1: z3.ArithRef, leaf: dict[tuple[int, int], z3.ExprRef], default: z3.ExprRef
    ) -> z3.ExprRef:
        term = default
        for i in reversed(self.spec.state_ids):
            row = default
            for j in reversed(self.spec.state_ids):
                if (i, j) in leaf:
                    row = z3.If(k1 == j, leaf[(i, j)], row)
            term = z3.If(k == i, row, term)
        return term

    def is_fx(self, k: z3.ArithRef, k1: z3.ArithRef) -> z3.BoolRef:
        cells = {key: z3.BoolVal(c.value == FX) for key, c in self.spec.table.items()}
        return self._grid(k, k1, cells, z3.BoolVal(False))

    def has_tiebreak(self, way: Direction, k: z3.ArithRef, k1: z3.ArithRef) -> z3.BoolRef:
        cells = {key: z3.BoolVal(True) for key in self.spec.tiebreak[way]}
        return self._grid(k, k1, cells, z3.BoolVal(False))

    def _codes(self, cells: dict[tuple[int, int], str]) -> dict[tuple[int, int], z3.ExprRef]:
        return {key: z3.IntVal(self.spec.code(v)) for key, v in cells.items()}

    def action(self, k: z3.ArithRef, k1: z3.ArithRef, cw: z3.BoolRef) -> z3.ArithRef:
        """The resolved action code of valid (k, k1), or HOLE where the tables give none."""
        hole = z3.IntVal(HOLE)
        fixed = {key: c.value for key, c in self.spec.table.items() if c.value != FX}
        by_way = {
            way: {
                key: c.value
                for key, c in self.spec.tiebreak[way].items()
                if key in self.spec.table and self.spec.table[key].value == FX
            }
            for way in ("cw", "ccw")
        }
        table = self._grid(k, k1, self._codes(fixed), hole)
        tie = z3.If(
            cw, self._grid(k, k1, self._codes(by_way["cw"]), hole), self._grid(k, k1, self._codes(by_way["ccw"]), hole)
        )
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

"""The optional property ``no_opposite_turn_cycles``: no dithering pairs in the tables.

A dithering pair is two states k != k' and a direction (the sign of f_x) such that the cell
(k, k1 = k') turns one way and the cell (k', k1 = k) turns the other way.  A robot on the edge
between the two states, turning in place a little at each decision, then alternates
k -> k' -> k -> ... and turns back and forth for ever.  Opposite means the two actions' angular
velocities have opposite signs.  Both cells are read for the same direction; a cycle that moves
f_x (k or k' is a counter state) can still hold it on one side of zero.

The tables are a finite function, so the pairs are enumerated through the reference semantics.
Undeclared, the property only reports the pairs as findings; declared
(``properties: {no_opposite_turn_cycles: true}``), any pair fails it.
"""

from __future__ import annotations

from dataclasses import dataclass

from wallspec.spec.model import DIRECTIONS, Direction, Spec
from wallspec.spec.semantics import resolve

from .checks import Checker, Found, _Failed


@dataclass(frozen=True)
class DitherPair:
    direction: Direction
    k: int
    k_other: int
    action: str  # at (k, k1 = k_other)
    action_other: str  # at (k_other, k1 = k)

    def as_json(self) -> dict[str, object]:
        return {
            "direction": self.direction,
            "cells": [
                {"k": self.k, "k1": self.k_other, "action": self.action},
                {"k": self.k_other, "k1": self.k, "action": self.action_other},
            ],
        }

    def describe(self) -> str:
        return (
            f"{self.direction}: (k={self.k}, k1={self.k_other}) {self.action} <-> "
            f"(k={self.k_other}, k1={self.k}) {self.action_other}"
        )


def _turn_signs(spec: Spec) -> dict[str, int]:
    """Each action's turn: +1 left, -1 right, 0 none (the sign of its angular velocity)."""
    return {a.name: (a.omega_radps > 0.0) - (a.omega_radps < 0.0) for a in spec.actions}


def opposite_turn_pairs(spec: Spec) -> list[DitherPair]:
    """Every dithering pair of a complete spec, by direction, then k < k'."""
    pairs, turn = [], _turn_signs(spec)
    for way in DIRECTIONS:
        for k in spec.state_ids:
            for k_other in range(k + 1, len(spec.states) + 1):
                a, b = resolve(spec, k, k_other, way), resolve(spec, k_other, k, way)
                if turn[a] * turn[b] < 0:
                    pairs.append(DitherPair(way, k, k_other, a, b))
    return pairs


def no_opposite_turn_cycles(checker: Checker) -> Found:
    """The check: findings (one line per pair, with its cells' positions) when undeclared; a
    failure with every pair as the counterexample when declared."""
    spec = checker.spec
    pairs = opposite_turn_pairs(spec)

    def cells(p: DitherPair) -> list[str]:
        return checker._cells(p.k, p.k_other, (p.direction,)) + checker._cells(p.k_other, p.k, (p.direction,))

    if spec.no_opposite_turn_cycles is not None and pairs:
        raise _Failed(
            f"{len(pairs)} pairs of cells turn opposite ways between two states, e.g. {pairs[0].describe()}",
            {"pairs": [p.as_json() for p in pairs]},
            [*(where for p in pairs for where in cells(p)), str(spec.no_opposite_turn_cycles)],
        )
    return Found(
        f"{len(pairs)} pairs of cells turn opposite ways between two states, where a robot may dither; "
        "undeclared, they are findings, not a failure",
        [f"{p.describe()} at {', '.join(cells(p))}" for p in pairs],
    )

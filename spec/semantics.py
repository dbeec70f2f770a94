"""Reference semantics: the executable meaning of a spec.

Every generated target is compared against these functions. They read the model
directly and favour obviousness over speed.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from .model import FX, Direction, Spec


class IncompleteSpec(Exception):
    """A lookup hit a hole in the tables (the completeness check reports these)."""


def classify(spec: Spec, flags: Sequence[bool]) -> int:
    """The state k whose predicate holds for these sensor flags (in sensor order); 0 if none."""
    if len(flags) != len(spec.sensors):
        raise ValueError(f"expected {len(spec.sensors)} sensor flags, got {len(flags)}")
    values = {s.name: bool(f) for s, f in zip(spec.sensors, flags, strict=True)}
    return next((st.id for st in spec.states if st.holds(values)), 0)


def direction(spec: Spec, fx: int) -> Direction:
    return "cw" if fx >= spec.counter.clockwise_when_at_least else "ccw"


def valid_state(spec: Spec, k: int) -> bool:
    return 1 <= k <= len(spec.states)


def resolve(spec: Spec, k: int, k1: int, way: Direction) -> str:
    """The action name for a valid (k, k1) in a direction; raises IncompleteSpec on a hole."""
    cell = spec.table.get((k, k1))
    if cell is None:
        raise IncompleteSpec(f"Table 1 has no cell (k={k}, k1={k1})")
    if cell.value != FX:
        return cell.value
    entry = spec.tiebreak[way].get((k, k1))
    if entry is None:
        raise IncompleteSpec(f"no {way} tie-break for (k={k}, k1={k1})")
    return entry.value


def decide(spec: Spec, k: int, k1: int, fx: int) -> int:
    """The action code for state k after k1 with counter fx; invalid input gets the declared action."""
    if not (valid_state(spec, k) and valid_state(spec, k1)):
        return spec.code(spec.invalid_action)
    return spec.code(resolve(spec, k, k1, direction(spec, fx)))


def update_counter(spec: Spec, fx: int, k1: int) -> int:
    """The counter after a step whose previous state was k1: saturating or wrapping."""
    c = spec.counter
    delta = (k1 in c.increment_when_k1) - (k1 in c.decrement_when_k1)
    value = c.clamp(fx) + delta
    if c.saturate:
        return max(c.min, min(c.max, value))
    span = 1 << c.width_bits
    return (value - c.min) % span + c.min


class Controller:
    """The stateful controller: one ``step`` per sensor reading."""

    def __init__(self, spec: Spec) -> None:
        self.spec = spec
        self.k1 = spec.initial_k1
        self.fx = spec.initial_fx

    def step(self, k: int) -> int:
        spec = self.spec
        if not valid_state(spec, k):
            if spec.invalid_history == "reset":
                self.k1, self.fx = spec.initial_k1, spec.initial_fx
            return spec.code(spec.invalid_action)
        action = decide(spec, k, self.k1, self.fx)
        self.fx = update_counter(spec, self.fx, self.k1)
        self.k1 = k
        return action

    def run(self, ks: Iterable[int]) -> list[int]:
        """The batch form: one step per k, in order."""
        return [self.step(k) for k in ks]

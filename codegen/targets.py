"""The implementations of a spec behind one interface (:class:`Target`, stepped through a
:class:`Stepper`): the reference semantics here, the generated Python, C and Rust beside their
emitters (``python/target.py``, ``c/target.py``, ``rust/target.py``); :mod:`.load` picks one by name."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Protocol

from wallspec.spec import semantics
from wallspec.spec.model import Spec

IMPLEMENTATIONS = ("reference", "python", "c", "rust")

PerceptTuple = tuple[int, ...]
"""A percept in every target's terms: (k, then per followed side, cw side first: mm, mdeg)."""


class Stepper(Protocol):
    k1: int
    fx: int

    def step(self, k: int) -> int: ...
    def run(self, ks: Sequence[int]) -> list[int]: ...
    def command(self, action: int, percept: PerceptTuple) -> tuple[int, int]:
        """(v mm/s, omega mrad/s) for the action just returned by ``step``."""
        ...


class Target(Protocol):
    @property
    def name(self) -> str: ...
    @property
    def fx_bits(self) -> int | None:
        """Bits of the stored counter, or None when it holds any integer (Python)."""

    def classify(self, flags: Sequence[bool]) -> int: ...
    def decide(self, k: int, k1: int, fx: int) -> int: ...
    def controller(self) -> Stepper: ...
    def perceive(self, ranges_mm: Sequence[int], angle_min_mdeg: int, angle_increment_mdeg: int) -> PerceptTuple:
        """The integer perception (the C ABI's units)."""
        ...

    def perceive_scan(self, ranges_m: Iterable[float], angle_min: float, angle_increment: float) -> PerceptTuple:
        """The float perception (sensor_msgs/LaserScan units)."""
        ...


def _as_tuple(spec: Spec, p: semantics.Percept) -> PerceptTuple:
    return tuple(semantics.percept_values(spec, p))


def _as_percept(spec: Spec, t: PerceptTuple) -> semantics.Percept:
    return semantics.percept_of(spec, t)


class _ReferenceStepper(semantics.Controller):
    def command(self, action: int, percept: PerceptTuple) -> tuple[int, int]:
        return semantics.command(self.spec, self.fx, action, _as_percept(self.spec, percept))


@dataclass(frozen=True)
class Reference:
    """The reference semantics (spec/semantics.py) as a target: what the generated code must equal."""

    spec: Spec
    name: str = "reference"
    fx_bits: int | None = None

    def classify(self, flags: Sequence[bool]) -> int:
        return semantics.classify(self.spec, flags)

    def decide(self, k: int, k1: int, fx: int) -> int:
        return semantics.decide(self.spec, k, k1, fx)

    def controller(self) -> Stepper:
        return _ReferenceStepper(self.spec)

    def perceive(self, ranges_mm: Sequence[int], angle_min_mdeg: int, angle_increment_mdeg: int) -> PerceptTuple:
        return _as_tuple(self.spec, semantics.perceive(self.spec, ranges_mm, angle_min_mdeg, angle_increment_mdeg))

    def perceive_scan(self, ranges_m: Iterable[float], angle_min: float, angle_increment: float) -> PerceptTuple:
        return _as_tuple(self.spec, semantics.perceive_scan(self.spec, ranges_m, angle_min, angle_increment))

"""The continuous parameters a spec's ``tunable:`` block may name, in one place: where each is
written, the limits the format gives it, the lowest value the robot's size allows, and the
spacings the motion law needs between them.

Names: ``sensing.threshold_m``; ``motion.FIELD`` for the motion law's distances and gains
(``document.TUNABLE_MOTION_FIELDS``); ``SENSOR.from_deg`` / ``SENSOR.to_deg`` for a sector's edges.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import annotated_types
from pydantic.fields import FieldInfo

from . import document as doc
from .model import Safety, Spec
from .semantics import milli

THRESHOLD = "sensing.threshold_m"
EDGES = ("from_deg", "to_deg")
# A distance's lowest tunable value, in robot clearances (safety.radius_m + margin_m): the body
# never nears a wall closer than that. The centring distance is a sum over two walls.
_CLEARANCES = {THRESHOLD: 1, "motion.follow_distance_m": 1, "motion.engage_below_m": 1, "motion.centre_below_m": 2}
RESOLUTION = 0.001  # distances are whole millimetres and angles whole millidegrees in every target
MAX_STEPS = 1000  # grid points beyond this are no search a tune can finish


@dataclass(frozen=True)
class Limits:
    """The format's own range of a parameter (spec/document.py), as the schema states it."""

    low: float
    low_open: bool
    high: float
    high_open: bool

    def holds(self, value: float) -> bool:
        above = value > self.low if self.low_open else value >= self.low
        below = value < self.high if self.high_open else value <= self.high
        return above and below

    def __str__(self) -> str:
        return f"{'(' if self.low_open else '['}{self.low:g}, {self.high:g}{')' if self.high_open else ']'}"


@dataclass(frozen=True)
class Parameter:
    name: str
    path: tuple[str | int, ...]  # where the spec writes its value
    limits: Limits
    clearances: int  # its lowest tunable value in robot clearances; 0 for angles and gains
    unit: str


def _number(bound: object) -> float:
    assert isinstance(bound, int | float)  # the format's limits are numbers
    return float(bound)


def _limits(field: FieldInfo) -> Limits:
    low, low_open, high, high_open = -float(doc.MAGNITUDE), False, float(doc.MAGNITUDE), False
    for bound in field.metadata:
        if isinstance(bound, annotated_types.Gt):
            low, low_open = _number(bound.gt), True
        elif isinstance(bound, annotated_types.Ge):
            low, low_open = _number(bound.ge), False
        elif isinstance(bound, annotated_types.Lt):
            high, high_open = _number(bound.lt), True
        elif isinstance(bound, annotated_types.Le):
            high, high_open = _number(bound.le), False
    return Limits(low, low_open, high, high_open)


def describe(name: str, sensors: Sequence[str]) -> Parameter | None:
    """The parameter ``name`` names, given the spec's sensor names; None for a sensor not among them
    (the format's pattern admits no other name)."""
    if name == THRESHOLD:
        return Parameter(name, ("sensing", "threshold_m"), _limits(doc.Sensing.model_fields["threshold_m"]), 1, "m")
    section, _, field = name.partition(".")
    if section == "motion":
        limits = _limits(doc.Motion.model_fields[field])
        return Parameter(name, ("motion", field), limits, _CLEARANCES.get(name, 0), "m" if field.endswith("_m") else "")
    if section not in sensors:
        return None
    path = ("sensing", "sensors", list(sensors).index(section), field)
    return Parameter(name, path, _limits(doc.Sensor.model_fields[field]), 0, "deg")


def clearance_mm(safety: Safety) -> int:
    """The robot's clearance, radius + margin, in the whole millimetres the targets use."""
    return milli(safety.radius_m) + milli(safety.margin_m)


def clearance_text(times: int, clearance: int) -> str:
    """``times`` (1 or 2) the clearance, for a message."""
    return f"{'twice ' if times == 2 else ''}the robot's clearance {clearance / 1000:g} m (safety.radius_m + margin_m)"


def values(spec: Spec) -> dict[str, float]:
    """Every parameter of ``spec`` a tune may name, by name, with its value."""
    found = {THRESHOLD: spec.threshold_m}
    if spec.motion is not None:
        found |= {f"motion.{f}": float(getattr(spec.motion, f)) for f in doc.TUNABLE_MOTION_FIELDS}
    for s in spec.sensors:
        found |= {f"{s.name}.{edge}": float(getattr(s, edge)) for edge in EDGES}
    return found


def with_values(spec: Spec, changed: Mapping[str, float]) -> Spec:
    """``spec`` with the named parameters set (the names of ``values``)."""
    sensors = tuple(
        dataclasses.replace(
            s, from_deg=changed.get(f"{s.name}.from_deg", s.from_deg), to_deg=changed.get(f"{s.name}.to_deg", s.to_deg)
        )
        for s in spec.sensors
    )
    motion = spec.motion
    fields: dict[str, Any] = {f: changed[f"motion.{f}"] for f in doc.TUNABLE_MOTION_FIELDS if f"motion.{f}" in changed}
    if motion is not None and fields:
        motion = dataclasses.replace(motion, **fields)
    return dataclasses.replace(
        spec, sensors=sensors, threshold_m=changed.get(THRESHOLD, spec.threshold_m), motion=motion
    )


def whole_steps(low: float, high: float, step: float) -> int | None:
    """How many steps of ``step`` lead from ``low`` to ``high``; None when it is not a whole number."""
    n = (high - low) / step
    return round(n) if abs(n - round(n)) <= 1e-6 * max(1.0, n) else None


def round_step(low: float, high: float, step: float) -> float:
    """A round step (1, 2, 2.5 or 5 times a power of ten) near ``step`` that divides ``low..high``."""
    for exponent in range(6, -4, -1):
        for mantissa in (5, 2.5, 2, 1):
            guess = mantissa * 10.0**exponent
            steps = whole_steps(low, high, guess)
            if RESOLUTION <= guess <= max(step, RESOLUTION) and steps is not None and 1 <= steps <= MAX_STEPS:
                return guess
    return high - low


@dataclass(frozen=True)
class Spacing:
    """The motion law's ``upper`` lies at least ``clearances`` robot clearances above ``lower``
    (zero when None), and strictly above it when ``strict``; ``why`` is what breaks otherwise."""

    upper: str
    lower: str | None
    clearances: int
    strict: bool
    why: str

    def shortfall_mm(self, values: Mapping[str, float], clearance: int) -> int:
        """How many millimetres ``values`` fall short of the spacing (0 or less: it holds)."""
        lower = milli(values[self.lower]) if self.lower is not None else 0
        return lower + self.clearances * clearance + self.strict - milli(values[self.upper])

    def describe(self, values: Mapping[str, float], clearance: int) -> str:
        need = [self.lower] if self.lower is not None else []
        if self.clearances:
            need.append(clearance_text(self.clearances, clearance))
        rel = "above" if self.strict else "at least"
        return f"{self.upper} is {values[self.upper]:g} m, not {rel} {' + '.join(need)}: {self.why}"


SPACINGS: tuple[Spacing, ...] = (
    Spacing("motion.follow_distance_m", None, 1, False, "the followed wall would lie within the robot's clearance"),
    Spacing(
        "motion.engage_below_m",
        "motion.follow_distance_m",
        0,
        True,
        "the law would stop steering before it reaches its own target",
    ),
    Spacing(
        "motion.centre_below_m",
        "motion.follow_distance_m",
        1,
        False,
        "following at the distance in a corridor that wide keeps the other wall within the clearance",
    ),
)


def broken_spacing(values: Mapping[str, float], clearance: int) -> Spacing | None:
    """The first spacing ``values`` (which hold the motion law's) break, or None."""
    return next((s for s in SPACINGS if s.shortfall_mm(values, clearance) > 0), None)

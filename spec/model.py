"""The resolved rule base: what every check, emitter and the reference semantics read.

Every table entry keeps the file position it came from, so proofs can point at the
cells involved and generated code can name its origin.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from itertools import product
from typing import Literal

from .errors import Location

Direction = Literal["cw", "ccw"]
DIRECTIONS: tuple[Direction, Direction] = ("cw", "ccw")
FX = "fx"  # the Table 1 marker for "the counter decides"


@dataclass(frozen=True)
class Sensor:
    """A sector: the half-open arc [from_deg, to_deg) swept counter-clockwise from from_deg,
    in degrees from the heading; it wraps through 180 when from_deg > to_deg, and -180 to
    180 is the whole circle. The loader refuses an empty arc (from_deg == to_deg, 180 to -180)."""

    name: str
    from_deg: float
    to_deg: float
    index: int  # position in the sensor tuple, also its bit in classify's index

    @property
    def span_deg(self) -> float:
        """The arc's width in degrees, in [0, 360]."""
        if (self.from_deg, self.to_deg) == (-180, 180):
            return 360.0
        return (self.to_deg - self.from_deg) % 360.0

    def contains(self, angle_deg: float) -> bool:
        """Whether a direction (degrees from the heading, any turn) lies in the arc."""
        return (angle_deg - self.from_deg) % 360.0 < self.span_deg


@dataclass(frozen=True)
class State:
    id: int
    name: str
    cubes: tuple[tuple[tuple[str, bool], ...], ...]  # any-of, each a conjunction
    location: Location

    def holds(self, flags: dict[str, bool]) -> bool:
        return any(all(flags[s] == v for s, v in cube) for cube in self.cubes)


@dataclass(frozen=True)
class Action:
    name: str
    code: int
    v_mps: float
    omega_radps: float
    location: Location


@dataclass(frozen=True)
class Cell:
    """One table entry: an action name, or FX in Table 1."""

    value: str
    location: Location


@dataclass(frozen=True)
class Counter:
    width_bits: int
    saturate: bool
    increment_when_k1: frozenset[int]
    decrement_when_k1: frozenset[int]
    clockwise_when_at_least: int
    location: Location

    @property
    def min(self) -> int:
        return -(1 << (self.width_bits - 1))

    @property
    def max(self) -> int:
        return (1 << (self.width_bits - 1)) - 1

    @property
    def storage_bits(self) -> int:
        """Bits of the fixed-width integer that holds the counter in C and Rust."""
        return next(bits for bits in (8, 16, 32) if self.width_bits <= bits)

    def clamp(self, fx: int) -> int:
        """A counter set from outside its range (only possible in a wider store) is clamped
        into it before a step counts: every target does this alike."""
        return max(self.min, min(self.max, fx))


@dataclass(frozen=True)
class Invariant:
    name: str
    doc: str
    when: tuple[tuple[str, bool], ...]
    unless: tuple[tuple[str, bool], ...] | None
    forbid: frozenset[str]
    location: Location


@dataclass(frozen=True)
class Mirror:
    sensors: dict[str, str]
    actions: dict[str, str]
    location: Location


@dataclass(frozen=True)
class Example:
    ref: str
    k: int
    k1: int
    direction: Direction | None
    action: str
    contradicts: str | None
    location: Location


@dataclass(frozen=True)
class BeamPolicy:
    """How one lidar reading counts: no return is clear, a dropout is ignored, and a sector
    without a valid beam is blocked (``empty_sector_blocked``) or clear."""

    empty_sector_blocked: bool = True


@dataclass(frozen=True)
class Side:
    """The followed wall for one counter direction: its sector and its bearing when parallel.
    The wall's nearest return is sought in ``sensor`` and the ``also`` sectors; ``sensor``
    names the side (the generated percept's ``<sensor>_mm`` and ``<sensor>_mdeg``)."""

    sensor: str
    bearing_deg: float
    also: tuple[str, ...] = ()

    @property
    def sensors(self) -> tuple[str, ...]:
        """Every sector searched for the followed wall's nearest return."""
        return (self.sensor, *self.also)


@dataclass(frozen=True)
class Motion:
    """Forward as wall following (the ``motion`` block)."""

    follow_action: str
    follow_distance_m: float
    engage_below_m: float
    centre_below_m: float
    gain_distance: float  # rad/s per m
    gain_bearing: float  # rad/s per rad
    omega_max_radps: float
    sides: dict[Direction, Side]
    location: Location


@dataclass(frozen=True)
class Safety:
    """The collision guard (the ``safety`` block): the body it protects and how far it looks."""

    guard: bool = True
    radius_m: float = 0.18
    margin_m: float = 0.05
    lookahead_m: float = 0.1
    location: Location | None = None  # where the block is written; None when absent


@dataclass(frozen=True)
class Tunable:
    """A continuous parameter `wallspec tune` may change (the names are spec/parameters.py's)."""

    param: str
    min: float
    max: float
    step: float
    location: Location


@dataclass(frozen=True)
class Spec:
    """A loaded, cross-referenced spec. Tables may still have holes: checks find them."""

    path: str
    sha256: str
    name: str
    c_prefix: str
    title: str
    source: str
    threshold_m: float
    sensors: tuple[Sensor, ...]
    states: tuple[State, ...]
    actions: tuple[Action, ...]
    table: dict[tuple[int, int], Cell]  # (k, k1) -> action name or FX
    tiebreak: dict[Direction, dict[tuple[int, int], Cell]]  # only non-blank cells
    table_rows: dict[int, Location]  # Table 1 row k -> where it is written
    tiebreak_rows: dict[Direction, dict[int, Location]]
    counter: Counter
    initial_k1: int
    initial_fx: int
    invalid_action: str
    invalid_history: Literal["keep", "reset"]
    invariants: tuple[Invariant, ...]
    mirror: Mirror | None
    examples: tuple[Example, ...]
    locations: dict[str, Location] = field(default_factory=dict)  # section -> position
    beams: BeamPolicy = BeamPolicy()
    motion: Motion | None = None
    no_opposite_turn_cycles: Location | None = None  # where the property is declared, if it is
    sectors_cover_circle: Location | None = None  # likewise
    tunable: tuple[Tunable, ...] = ()
    safety: Safety = Safety()

    @property
    def state_ids(self) -> range:
        return range(1, len(self.states) + 1)

    def action(self, name: str) -> Action:
        return next(a for a in self.actions if a.name == name)

    def code(self, name: str) -> int:
        return self.action(name).code

    def state(self, k: int) -> State:
        return self.states[k - 1]

    @cached_property
    def state_by_flags(self) -> dict[tuple[bool, ...], int]:
        """The first state whose predicate holds, for every combination of sensor flags (in
        sensor order); 0 when none. Built once: at most 2^7 combinations, each a scan of the
        states, where a check or a simulation classifies thousands of scans."""
        names = [s.name for s in self.sensors]
        table = {}
        for flags in product((False, True), repeat=len(names)):
            values = dict(zip(names, flags, strict=True))
            table[flags] = next((st.id for st in self.states if st.holds(values)), 0)
        return table

"""The spec file's shape, as pydantic models.

These models are the one definition of the format: the loader validates with them
and ``spec/schema.json`` is generated from them (``python -m wallspec.spec.schema``).
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, StringConstraints

Identifier = Annotated[
    str,
    StringConstraints(pattern=r"^[a-z][a-z0-9_]*$", max_length=48),
    Field(description="lower-case letters, digits and '_', starting with a letter"),
]
StateId = Annotated[int, Field(ge=1, le=255, description="a state number k")]
# List sizes are capped at what a valid spec can use, so a flood of entries is refused at
# once: 7 sensors give at most 2^7 states, and 16 actions.
MAX_SENSORS = 7
MAX_STATES = 2**MAX_SENSORS
MAX_ACTIONS = 16
MAX_INVARIANTS = 1000
MAX_EXAMPLES = 1000
Cube = Annotated[dict[Identifier, bool], Field(max_length=MAX_SENSORS)]
StateList = Annotated[list[StateId], Field(max_length=MAX_STATES)]


# Physical quantities are rendered as f32 literals and as integer milli-unit macros; past
# this magnitude the f32 literal is out of range (a Rust compile error) or the macro
# overflows 32 bits. No robot needs more than a million m, m/s or rad/s.
MAGNITUDE = 1_000_000


def _finite(value: float) -> float:
    if not math.isfinite(value):
        raise ValueError("must be a finite number")
    if abs(value) > MAGNITUDE:
        raise ValueError(f"must lie within ±{MAGNITUDE}")
    return value


Finite = Annotated[float, AfterValidator(_finite)]
Positive = Annotated[float, AfterValidator(_finite), Field(gt=0)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)


class Meta(_Strict):
    name: Identifier = Field(description="name of the generated module, crate and files")
    c_prefix: Identifier = Field(description="prefix of every C symbol, e.g. 'wf'")
    title: str = Field(max_length=200)
    source: str = Field(max_length=2000, description="citation of the rule base")


class Sensor(_Strict):
    name: Identifier
    from_deg: Finite = Field(ge=-180, le=180, description="sector start, degrees CCW from the heading")
    to_deg: Finite = Field(
        ge=-180,
        le=180,
        description=(
            "sector end: the sector is the half-open arc [from_deg, to_deg) swept counter-clockwise, "
            "wrapping through 180 when from_deg > to_deg; -180 to 180 is the whole circle, and an empty arc "
            "(from_deg == to_deg, or 180 to -180) is refused"
        ),
    )


class BeamPolicy(_Strict):
    """How one lidar reading counts (the C range codes in brackets)."""

    no_return: Literal["clear"] = Field(
        default="clear", description="inf or beyond the range code [0xFFFF]: nothing within range"
    )
    invalid: Literal["ignore"] = Field(default="ignore", description="0, negative or NaN [0]: a dropout, ignored")
    empty_sector: Literal["blocked", "clear"] = Field(
        default="blocked", description="a sector with no valid beam: blind counts as blocked, or as clear"
    )


# Range codes are 16-bit millimetres, 0xFFFF meaning no return: the farthest range is 65.534 m.
MAX_RANGE_M = 65.534


class Sensing(_Strict):
    threshold_m: Positive = Field(le=MAX_RANGE_M, description="an obstacle closer than this is 'present'")
    sensors: list[Sensor] = Field(min_length=1, max_length=MAX_SENSORS)
    beams: BeamPolicy = Field(default_factory=BeamPolicy, description="the invalid-beam policy")


# Range codes are 16-bit millimetres: distances of the motion layer stay below 65 m.
Distance = Annotated[float, AfterValidator(_finite), Field(gt=0, lt=65)]


class Side(_Strict):
    sensor: Identifier = Field(description="the sector whose nearest return is the followed wall")
    also: Annotated[list[Identifier], Field(max_length=MAX_SENSORS - 1)] = Field(
        default_factory=list,
        description="more sectors searched for that nearest return (their union with 'sensor'); "
        "'sensor' still names the side in the generated API",
    )
    bearing_deg: Finite = Field(ge=-180, le=180, description="bearing of that return when parallel, CCW")


class Sides(_Strict):
    cw: Side = Field(description="the counter says clockwise")
    ccw: Side = Field(description="the counter says counter-clockwise")


class Motion(_Strict):
    """Forward as wall following: omega = gain_distance*(d - target) + gain_bearing*psi, capped."""

    follow_action: Identifier = Field(description="the action whose command wall following steers")
    follow_distance_m: Distance = Field(description="distance kept from the followed wall")
    engage_below_m: Distance = Field(description="steer only when the wall's nearest return is closer")
    centre_below_m: Distance = Field(description="both walls nearer in sum than this: keep to the middle")
    gain_distance: Annotated[float, AfterValidator(_finite), Field(ge=0, le=100)] = Field(
        description="rad/s per m of distance error"
    )
    gain_bearing: Annotated[float, AfterValidator(_finite), Field(ge=0, le=100)] = Field(
        description="rad/s per rad of bearing error"
    )
    omega_max_radps: Annotated[float, AfterValidator(_finite), Field(gt=0, le=30)] = Field(
        description="the steering command is capped at +-this"
    )
    sides: Sides = Field(description="which wall is followed, by the counter's direction")


# The simulator's body is a 0.18 m disc (sim/robot.py); the guard's defaults match it.
DEFAULT_RADIUS_M = 0.18
DEFAULT_MARGIN_M = 0.05
DEFAULT_LOOKAHEAD_M = 0.1
# Up to 2 m each, so the guard's squared millimetres stay well inside 32 bits.
GuardLength = Annotated[float, AfterValidator(_finite), Field(ge=0, le=2)]


class Safety(_Strict):
    """The collision guard in the generated command (docs/guard.md)."""

    guard: bool = Field(default=True, description="false: no guard, the rule base and motion law alone")
    radius_m: GuardLength = Field(default=DEFAULT_RADIUS_M, gt=0, description="radius of the robot's round body")
    margin_m: GuardLength = Field(
        default=DEFAULT_MARGIN_M, description="clearance kept between the body and any valid return"
    )
    lookahead_m: GuardLength = Field(
        default=DEFAULT_LOOKAHEAD_M,
        gt=0,
        description="forward speed is scaled by the free travel ahead over this distance, zero at contact",
    )


class State(_Strict):
    name: Identifier
    when: Cube | Annotated[list[Cube], Field(max_length=MAX_STATES)] = Field(
        description="sensor values that define the state; a list means any of them"
    )


# The generated motion table holds commands as int16 milli-units (mm/s, mrad/s).
MAX_COMMAND = 32.767


class Action(_Strict):
    code: int = Field(ge=-8, le=7, description="code as in the paper's plots")
    v_mps: Finite = Field(ge=-MAX_COMMAND, le=MAX_COMMAND, description="linear velocity command, m/s")
    omega_radps: Finite = Field(
        ge=-MAX_COMMAND, le=MAX_COMMAND, description="angular velocity command, rad/s, CCW positive"
    )


class Table(_Strict):
    columns: StateList = Field(description="the previous state k1 of each column")
    rows: dict[StateId, Annotated[list[Identifier], Field(max_length=MAX_STATES)]] = Field(
        max_length=MAX_STATES, description="current state k -> action per column, or 'fx' where the counter decides"
    )


class TiebreakTable(_Strict):
    columns: StateList
    rows: dict[StateId, Annotated[list[Identifier | None], Field(max_length=MAX_STATES)]] = Field(
        max_length=MAX_STATES, description="current state k -> action per column; null where Table 1 decides"
    )


class Tiebreak(_Strict):
    cw: TiebreakTable = Field(description="Table 2: the counter says clockwise")
    ccw: TiebreakTable = Field(description="Table 3: the counter says counter-clockwise")


class Counter(_Strict):
    width_bits: int = Field(ge=1, le=32, description="bits of the signed counter (C and Rust store 8, 16 or 32)")
    saturate: bool = Field(description="clamp at the bounds instead of wrapping")
    increment_when_k1: StateList
    decrement_when_k1: StateList
    clockwise_when_at_least: int = Field(description="counter >= this means clockwise")


class Initial(_Strict):
    k1: StateId
    fx: int


class InvalidInput(_Strict):
    action: Identifier = Field(description="action returned for k or k1 outside the states")
    history: Literal["keep", "reset"] = Field(
        description="keep: an invalid k leaves k1 and the counter alone; reset: back to initial"
    )


class Invariant(_Strict):
    name: Identifier
    doc: str = Field(max_length=300)
    when: Cube = Field(description="sensor values under which the invariant applies")
    unless: Cube | None = Field(default=None, description="exception to 'when'")
    forbid: list[Identifier] = Field(min_length=1, max_length=MAX_ACTIONS, description="actions never chosen")


class Mirror(_Strict):
    sensors: dict[Identifier, Identifier] = Field(max_length=MAX_SENSORS)
    actions: dict[Identifier, Identifier] = Field(max_length=MAX_ACTIONS)


class Properties(_Strict):
    invariants: list[Invariant] = Field(default_factory=list, max_length=MAX_INVARIANTS)
    mirror: Mirror | None = None
    no_opposite_turn_cycles: bool = Field(
        default=False,
        description="no two states k, k' whose cells (k, k') and (k', k) turn opposite ways for one f_x sign",
    )
    sectors_cover_circle: bool = Field(
        default=False,
        description="every beam direction lies in some sensor sector: the sectors leave no gap around the robot",
    )


class Example(_Strict):
    ref: str = Field(max_length=200, description="where the paper narrates it")
    k: int
    k1: int
    direction: Literal["cw", "ccw"] | None = None
    action: Identifier
    contradicts: str | None = Field(default=None, max_length=1000, description="why the tables disagree; tables win")


# -- tunable parameters (read by `wallspec tune`) ------------------------------------------
# The motion law's fields a tune may move (motion.FIELD); spec/parameters.py says what each is.
TUNABLE_MOTION_FIELDS = ("follow_distance_m", "engage_below_m", "centre_below_m", "gain_distance", "gain_bearing")
TUNABLE_PARAM = (
    r"^(sensing\.threshold_m|motion\.(" + "|".join(TUNABLE_MOTION_FIELDS) + r")|[a-z][a-z0-9_]*\.(from_deg|to_deg))$"
)


class Tunable(_Strict):
    param: str = Field(
        pattern=TUNABLE_PARAM,
        description="'sensing.threshold_m', 'motion.FIELD' (" + ", ".join(TUNABLE_MOTION_FIELDS) + ") or "
        "'SENSOR.from_deg' / 'SENSOR.to_deg'",
    )
    min: Finite = Field(description="smallest value the search may try")
    max: Finite = Field(description="largest value the search may try")
    step: Positive = Field(description="the search moves the value in steps of this size")


class SpecDocument(_Strict):
    """A wall-following rule base (Jiang et al. 2020 and variants)."""

    model_config = ConfigDict(title="wallspec rule base")

    meta: Meta
    sensing: Sensing
    states: dict[StateId, State] = Field(min_length=1, max_length=MAX_STATES)
    actions: dict[Identifier, Action] = Field(min_length=1, max_length=MAX_ACTIONS)
    table: Table
    tiebreak: Tiebreak | None = Field(default=None, description="needed when Table 1 has 'fx'")
    counter: Counter
    initial: Initial
    invalid_input: InvalidInput
    motion: Motion | None = Field(default=None, description="forward as wall following; absent: straight ahead")
    safety: Safety = Field(default_factory=Safety, description="the collision guard; absent: on, with the defaults")
    properties: Properties = Field(default_factory=Properties)
    examples: list[Example] = Field(default_factory=list, max_length=MAX_EXAMPLES)
    tunable: list[Tunable] = Field(
        default_factory=list,
        max_length=64,
        description="continuous parameters `wallspec tune` may change, with their ranges",
    )

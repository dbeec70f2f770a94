"""Reference semantics: the executable meaning of a spec.

Every generated target is compared against these functions. They read the model
directly and favour obviousness over speed.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from .model import DIRECTIONS, FX, Direction, Sensor, Spec


class IncompleteSpec(Exception):
    """A lookup hit a hole in the tables (the completeness check reports these)."""


def classify(spec: Spec, flags: Sequence[bool]) -> int:
    """The state k whose predicate holds for these sensor flags (in sensor order); 0 if none."""
    if len(flags) != len(spec.sensors):
        raise ValueError(f"expected {len(spec.sensors)} sensor flags, got {len(flags)}")
    return spec.state_by_flags[tuple(bool(f) for f in flags)]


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


# -- perception and motion: integer millimetres and millidegrees, as the C ABI ------------

RANGE_INVALID = 0  # a range code: 0, negative or NaN reading (a dropout)
RANGE_NONE = 0xFFFF  # a range code: inf or beyond 65.5345 m (no return within range)
FULL_TURN_MDEG = 360_000
HALF_TURN_MDEG = 180_000
Q = 16  # the command's fixed point: gains carry 16 fractional bits
INT32_MIN, INT32_MAX = -(2**31), 2**31 - 1
INT16_MIN, INT16_MAX = -(2**15), 2**15 - 1
MDEG_PER_RAD = 180_000.0 / math.pi


def milli(value: float) -> int:
    """A quantity in milli-units, rounded half up: 0.7 m -> 700 mm, -30 deg -> -30000 mdeg."""
    return math.floor(value * 1000.0 + 0.5)


def milli16(value: float) -> int:
    """A command in milli-units, saturated to int16 (the C ABI's v_mmps and omega_mradps)."""
    return max(INT16_MIN, min(INT16_MAX, milli(value)))


def range_code(r: float) -> int:
    """A float range in metres as the C API's uint16 millimetre code: NaN, 0 and negative ->
    RANGE_INVALID; inf and 65.5345 m or more -> RANGE_NONE; else mm rounded half up, at least 1.
    Worked in double, as every target does (a numpy float32 would otherwise stay float32)."""
    r = float(r)
    if math.isnan(r) or r <= 0.0:
        return RANGE_INVALID
    mm = r * 1000.0
    if not mm < RANGE_NONE - 0.5:
        return RANGE_NONE
    return max(1, math.floor(mm + 0.5))


def angle_code(rad: float) -> int:
    """A float angle in radians as int32 millidegrees, rounded half up (NaN -> 0, saturated),
    worked in double as range_code is."""
    rad = float(rad)
    if math.isnan(rad):
        return 0
    mdeg = rad * MDEG_PER_RAD + 0.5
    if not mdeg < INT32_MAX:
        return INT32_MAX
    if not mdeg >= INT32_MIN:
        return INT32_MIN
    return math.floor(mdeg)


def wrap_mdeg(a: int) -> int:
    """An angle in millidegrees into [-180000, 180000)."""
    return (a + HALF_TURN_MDEG) % FULL_TURN_MDEG - HALF_TURN_MDEG


def arc(from_deg: float, to_deg: float) -> tuple[int, int]:
    """A sector as the half-open arc [start, start + span) in millidegrees, counter-clockwise
    from the heading: start in [-180000, 180000), span in (0, 360000]; from >= to wraps."""
    start, end = milli(from_deg), milli(to_deg)
    span = end - start
    return wrap_mdeg(start), span if span > 0 else span + FULL_TURN_MDEG


def sensor_arc(sensor: Sensor) -> tuple[int, int]:
    return arc(sensor.from_deg, sensor.to_deg)


def in_arc(a: int, start: int, span: int) -> bool:
    """Whether angle a (in [-180000, 180000)) lies in the half-open arc [start, start + span)."""
    rel = a - start
    if rel < 0:
        rel += FULL_TURN_MDEG
    return rel < span


@dataclass(frozen=True)
class Percept:
    """One scan seen through the sectors: k, and per followed side the nearest valid return's
    distance (mm, RANGE_NONE when there is none) and bearing (mdeg, 0 when none)."""

    k: int
    flags: tuple[bool, ...]
    side_mm: dict[str, int]
    side_mdeg: dict[str, int]
    clear_mm: int | None = None  # the guard's free travel ahead (see clearance); None without a guard


def side_sensors(spec: Spec) -> tuple[str, ...]:
    """The sectors whose nearest return perception reports: the motion's cw then ccw side."""
    return () if spec.motion is None else tuple(spec.motion.sides[way].sensor for way in DIRECTIONS)


def percept_fields(spec: Spec) -> tuple[tuple[str, str], ...]:
    """The percept's fields and C types in every target's order: k, per followed side (cw side
    first) its mm and mdeg, then the guard's clear_mm when the spec has a guard."""
    fields = [("k", "uint8_t")]
    for name in side_sensors(spec):
        fields += [(f"{name}_mm", "uint16_t"), (f"{name}_mdeg", "int32_t")]
    if spec.safety.guard:
        fields.append(("clear_mm", "uint16_t"))
    return tuple(fields)


def percept_values(spec: Spec, p: Percept) -> list[int]:
    """A percept as the values of percept_fields."""
    sides = [v for name in side_sensors(spec) for v in (p.side_mm[name], p.side_mdeg[name])]
    return [p.k, *sides, *([] if p.clear_mm is None else [p.clear_mm])]


def percept_of(spec: Spec, values: Sequence[int]) -> Percept:
    """The percept of percept_fields' values (flags are not among them)."""
    sides = side_sensors(spec)
    return Percept(
        values[0],
        (),
        {n: values[1 + 2 * i] for i, n in enumerate(sides)},
        {n: values[2 + 2 * i] for i, n in enumerate(sides)},
        values[1 + 2 * len(sides)] if spec.safety.guard else None,
    )


def perceive(spec: Spec, ranges_mm: Sequence[int], angle_min_mdeg: int, angle_increment_mdeg: int) -> Percept:
    """Beam i at angle_min + i * angle_increment; each beam counts in every sector its angle
    lies in. A sector is blocked when a valid beam is nearer than the threshold, or (by the
    declared policy) when it has no valid beam at all."""
    arcs = [sensor_arc(s) for s in spec.sensors]
    threshold = min(milli(spec.threshold_m), RANGE_NONE)  # "no return" is never near
    valid = [False] * len(arcs)
    near = [False] * len(arcs)
    index = {s.name: s.index for s in spec.sensors}
    sides = {} if spec.motion is None else {
        spec.motion.sides[way].sensor: [index[n] for n in spec.motion.sides[way].sensors] for way in DIRECTIONS
    }
    best = {name: (RANGE_NONE, 0) for name in sides}
    for i, r in enumerate(ranges_mm):
        a = wrap_mdeg(angle_min_mdeg + i * (angle_increment_mdeg % FULL_TURN_MDEG))
        if r == RANGE_INVALID:
            continue
        for j, (start, span) in enumerate(arcs):
            if in_arc(a, start, span):
                valid[j] = True
                near[j] = near[j] or r < threshold
        for name, js in sides.items():
            if r != RANGE_NONE and r < best[name][0] and any(in_arc(a, *arcs[j]) for j in js):
                best[name] = (r, a)
    blind = spec.beams.empty_sector_blocked
    flags = tuple(n or (blind and not v) for n, v in zip(near, valid, strict=True))
    g = guard(spec)
    clear = None
    if g is not None:
        step = angle_increment_mdeg % FULL_TURN_MDEG
        angles = (wrap_mdeg(angle_min_mdeg + i * step) for i in range(len(ranges_mm)))
        clear = clearance(g, zip(ranges_mm, angles, strict=False))
    return Percept(
        classify(spec, flags),
        flags,
        {n: d for n, (d, _) in best.items()},
        {n: b for n, (_, b) in best.items()},
        clear,
    )


def perceive_scan(spec: Spec, ranges_m: Iterable[float], angle_min: float, angle_increment: float) -> Percept:
    """The float API every target offers (sensor_msgs/LaserScan units): a thin conversion."""
    return perceive(spec, [range_code(r) for r in ranges_m], angle_code(angle_min), angle_code(angle_increment))


@dataclass(frozen=True)
class Gains:
    """The motion law in integers: distances in mm, angles in mdeg, gains in Q16 mrad/s."""

    follow_mm: int
    engage_mm: int
    centre_mm: int
    k_half_distance: int  # (mrad/s per mm of doubled error) << Q
    k_bearing: int  # (mrad/s per mdeg) << Q
    omega_max: int  # mrad/s
    bearing_mdeg: dict[Direction, int]


def gains(spec: Spec) -> Gains | None:
    m = spec.motion
    if m is None:
        return None
    return Gains(
        follow_mm=milli(m.follow_distance_m),
        engage_mm=milli(m.engage_below_m),
        centre_mm=milli(m.centre_below_m),
        k_half_distance=math.floor(m.gain_distance * (1 << Q) / 2 + 0.5),
        k_bearing=math.floor(m.gain_bearing * math.pi / 180.0 * (1 << Q) + 0.5),
        omega_max=milli(m.omega_max_radps),
        bearing_mdeg={way: milli(side.bearing_deg) for way, side in m.sides.items()},
    )


def command(spec: Spec, fx: int, action: int, percept: Percept) -> tuple[int, int]:
    """(v mm/s, omega mrad/s) for an action code: the motion law's command, then the guard's."""
    v, omega = steered(spec, fx, action, percept)
    g = guard(spec)
    if g is None or percept.clear_mm is None:
        return v, omega
    return guarded_v(g, v, percept.clear_mm), omega


def steered(spec: Spec, fx: int, action: int, percept: Percept) -> tuple[int, int]:
    """(v mm/s, omega mrad/s) for an action code: the action's declared motion, except that
    the follow action steers by the wall of the counter's side when it is near enough."""
    chosen = next((a for a in spec.actions if a.code == action), spec.action(spec.invalid_action))
    v, omega = milli16(chosen.v_mps), milli16(chosen.omega_radps)
    g = gains(spec)
    if spec.motion is None or g is None or chosen.name != spec.motion.follow_action:
        return v, omega
    way = direction(spec, fx)
    other: Direction = "ccw" if way == "cw" else "cw"
    d = percept.side_mm[spec.motion.sides[way].sensor]
    if d == RANGE_NONE or d >= g.engage_mm:
        return v, omega
    target2 = 2 * g.follow_mm
    od = percept.side_mm[spec.motion.sides[other].sensor]
    if od != RANGE_NONE and d + od < g.centre_mm:
        target2 = d + od  # a narrow corridor: keep to the middle
    sign = 1 if g.bearing_mdeg[way] >= 0 else -1
    psi = wrap_mdeg(percept.side_mdeg[spec.motion.sides[way].sensor] - g.bearing_mdeg[way])
    acc = sign * g.k_half_distance * (2 * d - target2) + g.k_bearing * psi
    limit = g.omega_max << Q
    if acc >= limit:
        return v, g.omega_max
    if acc <= -limit:
        return v, -g.omega_max
    return v, (acc + (1 << (Q - 1))) >> Q


# -- the collision guard (the safety block): integers only, as on the AVR ------------------

SIN_Q = 14  # sines in Q14
#: sin of 0..90 degrees in Q14, rounded half up; between whole degrees it is interpolated.
SIN_TABLE: tuple[int, ...] = tuple(math.floor(math.sin(math.radians(d)) * (1 << SIN_Q) + 0.5) for d in range(91))
QUARTER_TURN_MDEG = 90_000


@dataclass(frozen=True)
class Guard:
    """The swept area in millimetres: the points ahead of the centre (bearing within ±90°)
    closer than ``width_mm`` to the straight segment of ``lookahead_mm`` along the heading.
    ``width_mm`` is radius + margin + ``bend_mm``, the most any commanded arc strays from that
    segment over the lookahead."""

    radius_mm: int
    margin_mm: int
    bend_mm: int
    lookahead_mm: int

    @property
    def width_mm(self) -> int:
        return self.radius_mm + self.margin_mm + self.bend_mm

    @property
    def reach_mm(self) -> int:
        """No return this far or farther lies in the swept area."""
        return self.lookahead_mm + self.width_mm


def max_curvature_per_m(spec: Spec) -> float:
    """The tightest arc a forward command can take: |omega| / v over the actions that move
    forward, and the motion law's cap over the follow action's speed."""
    curves = [abs(a.omega_radps) / a.v_mps for a in spec.actions if a.v_mps > 0]
    if spec.motion is not None:
        follow = spec.action(spec.motion.follow_action)
        if follow.v_mps > 0:
            curves.append(spec.motion.omega_max_radps / follow.v_mps)
    return max(curves, default=0.0)


def guard(spec: Spec) -> Guard | None:
    s = spec.safety
    if not s.guard:
        return None
    lookahead = max(1, milli(s.lookahead_m))
    # an arc of curvature c strays at most c * L^2 / 2 from its chord's start over L, and never more than L
    bend = min(lookahead, math.ceil(max_curvature_per_m(spec) * lookahead * lookahead / 2000.0))
    return Guard(milli(s.radius_m), milli(s.margin_m), bend, lookahead)


def sin_q(mdeg: int) -> int:
    """sin of an angle in [0, 90000] mdeg in Q14: the table, interpolated linearly (floor)."""
    whole, part = divmod(mdeg, 1000)
    if whole >= 90:
        return SIN_TABLE[90]
    low = SIN_TABLE[whole]
    return low + (SIN_TABLE[whole + 1] - low) * part // 1000


def beam_clearance(g: Guard, r: int, a: int) -> int | None:
    """How far the centre may go straight on before the widened body (width_mm) reaches the
    return of range code r at bearing a (mdeg, in [-180000, 180000)); 0 when it is already
    within width_mm; None when the return is not in the swept area (or is no valid return)."""
    if r in (RANGE_INVALID, RANGE_NONE) or r >= g.reach_mm or not -QUARTER_TURN_MDEG <= a <= QUARTER_TURN_MDEG:
        return None
    if r < g.width_mm:
        return 0
    bearing = abs(a)
    y = r * sin_q(bearing) >> SIN_Q
    if y >= g.width_mm:
        return None
    x = r * sin_q(QUARTER_TURN_MDEG - bearing) >> SIN_Q
    return max(0, x - math.isqrt(g.width_mm * g.width_mm - y * y))


def clearance(g: Guard, beams: Iterable[tuple[int, int]]) -> int:
    """The free travel ahead over a scan's (range code, bearing) beams, capped at the lookahead."""
    clear = g.lookahead_mm
    for r, a in beams:
        c = beam_clearance(g, r, a)
        if c is not None and c < clear:
            clear = c
    return clear


def guarded_v(g: Guard, v: int, clear_mm: int) -> int:
    """Forward speed scaled by the free travel over the lookahead: full when the swept area is
    empty, zero at contact. Reverse and standing commands pass unchanged."""
    if v <= 0:
        return v
    return v * min(clear_mm, g.lookahead_mm) // g.lookahead_mm

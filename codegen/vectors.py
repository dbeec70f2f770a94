"""Conformance vectors, computed from the reference semantics and written once as
``vectors.json`` for every target (as Kaitai Struct writes its test specs once).

Step sequences are run-length encoded, ``[[value, repeat], ...]``, so the runs that
drive the counter to its bounds stay small on disk.
"""

from __future__ import annotations

import json
import math
import random
import struct
from collections.abc import Iterable, Sequence
from itertools import product
from typing import Any

from wallspec.spec import semantics
from wallspec.spec.model import Spec
from wallspec.spec.semantics import Controller, classify, decide, update_counter, valid_state

from . import GENERATOR

INT32_MIN, INT32_MAX = -(2**31), 2**31 - 1
SEED = 2020  # the paper's year; any fixed seed keeps the file byte-identical


def runs(values: Iterable[int]) -> list[list[int]]:
    """Run-length encode: [1, 1, 2] -> [[1, 2], [2, 1]]."""
    out: list[list[int]] = []
    for v in values:
        if out and out[-1][0] == v:
            out[-1][1] += 1
        else:
            out.append([v, 1])
    return out


def expand(encoded: Sequence[Sequence[int]]) -> list[int]:
    """Inverse of ``runs``."""
    return [v for v, n in encoded for _ in range(n)]


def _fx_probes(spec: Spec) -> list[int]:
    c = spec.counter
    edge = c.clockwise_when_at_least
    return sorted({INT32_MIN, c.min, c.min + 1, edge - 1, edge, -1, 0, 1, c.max - 1, c.max, INT32_MAX})


Runs = list[tuple[int, int]]  # [(value, repeat), ...]
# From-initial sequences that drive the counter to its bounds take about 2^(width - 1)
# steps; past this many they are left to the from-state ones, which start near a bound.
MAX_SEQUENCE_STEPS = 1 << 17


def _append(out: list[list[int]], value: int, repeat: int) -> None:
    if repeat <= 0:
        return
    if out and out[-1][0] == value:
        out[-1][1] += repeat
    else:
        out.append([value, repeat])


def _steps_to_turn(spec: Spec, fx: int, delta: int) -> int | None:
    """Steps of a constant counter move from fx until the direction (fx >= edge) changes,
    or None if it never does (a saturated counter)."""
    c = spec.counter
    edge = c.clockwise_when_at_least
    if delta > 0:
        return edge - fx if fx < edge else (None if c.saturate else c.max - fx + 1)
    return fx - edge + 1 if fx >= edge else (None if c.saturate else fx - c.min + 1)


def _moved(spec: Spec, fx: int, delta: int, steps: int) -> int:
    """The counter after ``steps`` moves by ``delta`` from an in-range fx."""
    c = spec.counter
    value = fx + delta * steps
    return c.clamp(value) if c.saturate else (value - c.min) % (1 << c.width_bits) + c.min


def run_sequence(spec: Spec, steps: Runs, k1: int, fx: int) -> tuple[list[list[int]], int, int]:
    """The run-length encoded actions and the final (k1, fx) of a run-length encoded step
    sequence, in closed form: a run of one k costs a few lookups whatever its length, so
    runs to the bounds of a 32-bit counter cost no more than those of an 8-bit one.
    Equal, step for step, to ``semantics.Controller`` (tests/test_vectors.py)."""
    c = spec.counter
    actions: list[list[int]] = []
    for k, n in steps:
        if not valid_state(spec, k):
            _append(actions, spec.code(spec.invalid_action), n)
            if spec.invalid_history == "reset" and n:
                k1, fx = spec.initial_k1, spec.initial_fx
            continue
        if n == 0:
            continue
        _append(actions, decide(spec, k, k1, fx), 1)  # the first step still sees the old k1
        fx, k1 = update_counter(spec, fx, k1), k
        left = n - 1
        delta = (k in c.increment_when_k1) - (k in c.decrement_when_k1)
        while left:
            turn = _steps_to_turn(spec, fx, delta) if delta else None
            take = left if turn is None else min(left, turn)
            _append(actions, decide(spec, k, k, fx), take)
            fx = _moved(spec, fx, delta, take) if delta else fx
            left -= take
    return actions, k1, fx


def _bits(value: int) -> int:
    """The narrowest signed store of 8, 16, 32 or 64 bits that holds value."""
    return next(b for b in (8, 16, 32, 64) if -(1 << (b - 1)) <= value < (1 << (b - 1)))


def _sequence(spec: Spec, name: str, steps: Runs, start: tuple[int, int] | None = None) -> dict[str, Any]:
    k1, fx = start if start is not None else (spec.initial_k1, spec.initial_fx)
    encoded = [[v, n] for v, n in steps if n]
    actions, k1_end, fx_end = run_sequence(spec, steps, k1, fx)
    out: dict[str, Any] = {"name": name, "steps": runs(expand(encoded)), "actions": actions}
    out["final"] = {"k1": k1_end, "fx": fx_end}
    if start is not None:
        # A target whose stored counter is narrower than start_bits cannot be set to it.
        out["start"] = {"k1": k1, "fx": fx}
        out["start_bits"] = _bits(fx)
    return out


def _each(values: Iterable[int]) -> Runs:
    return [(v, 1) for v in values]


def _sequences(spec: Spec) -> list[dict[str, Any]]:
    n = len(spec.states)
    c = spec.counter
    inc = min(c.increment_when_k1, default=1)
    dec = min(c.decrement_when_k1, default=1)
    span = c.max - c.min
    ids = list(spec.state_ids)
    rng = random.Random(SEED)
    # Each k twice, then k1 followed by k for every pair: every (k, k1) transition occurs.
    every_pair = [k for k in ids for _ in range(2)]
    every_pair += [s for k1 in ids for k in ids for s in (k1, k)]
    seqs: list[tuple[str, Runs]] = [("every_state_twice_then_each_pair", _each(every_pair))]
    to_bounds: list[tuple[str, Runs]] = [
        ("saturate_up_then_every_state", [(inc, c.max - spec.initial_fx + 3), *_each(ids)]),
        ("saturate_down_then_every_state", [(dec, spec.initial_fx - c.min + 3), *_each(ids)]),
        ("full_swing", [(inc, span // 2 + 2), (dec, span + 3), (inc, 4), *_each(ids)]),
    ]
    seqs += [(name, steps) for name, steps in to_bounds if sum(r for _, r in steps) <= MAX_SEQUENCE_STEPS]
    seqs += [
        ("counter_sign_flips", _each([inc, dec] * 8 + [dec, dec, inc, inc, inc] * 4 + ids * 2)),
        ("invalid_inputs", _each([0, inc, 0, n + 1, dec, 255, 1, n, 200, n + 1, 0, 0, 2, *ids])),
    ]
    seqs += [(f"random_{i:02d}", _each(rng.randint(1, n) for _ in range(96))) for i in range(16)]
    seqs += [
        (f"random_with_invalid_{i:02d}", _each(rng.choice([0, n + 1, 255, *ids]) for _ in range(64)))
        for i in range(4)
    ]
    return [_sequence(spec, name, steps) for name, steps in seqs]


def _from_state(spec: Spec) -> list[dict[str, Any]]:
    """Sequences from a state set from outside: near the counter's bounds (for any width),
    a counter outside its range (clamped into it before the step counts, in every target)
    and a k1 that is no state."""
    c = spec.counter
    n = len(spec.states)
    inc = min(c.increment_when_k1, default=1)
    dec = min(c.decrement_when_k1, default=1)
    ids = _each(spec.state_ids)
    mixed = [(inc, 2), (dec, 3), *ids, (inc, 1)]
    near: list[tuple[str, Runs, tuple[int, int]]] = [
        ("near_max_up_then_every_state", [(inc, 6), *ids], (inc, max(c.min, c.max - 2))),
        ("near_min_down_then_every_state", [(dec, 6), *ids], (dec, min(c.max, c.min + 2))),
        ("k1_not_a_state", [*ids, *ids], (0, spec.initial_fx)),
        ("k1_past_the_states", [*ids, *ids], (n + 1 if n < 255 else 0, spec.initial_fx)),
    ]
    outside = sorted(fx for fx in {c.max + 1, c.min - 1, 1000, -1000, INT32_MAX, INT32_MIN} if not c.min <= fx <= c.max)
    near += [(f"fx_set_outside_range_{fx}_after_{k1}", mixed, (k1, fx)) for fx in outside for k1 in (inc, dec)]
    return [_sequence(spec, name, steps, start) for name, steps, start in near]


def vectors(spec: Spec) -> dict[str, Any]:
    n = len(spec.states)
    ids = list(spec.state_ids)
    invalid = [0, n + 1, 255]
    decide_cases = [(k, k1, fx) for k in ids for k1 in ids for fx in _fx_probes(spec)]
    decide_cases += [(k, k1, fx) for k in invalid for k1 in [1, *invalid] for fx in (0, -1)]
    decide_cases += [(k, k1, 0) for k in ids for k1 in invalid]
    edge = spec.counter.clockwise_when_at_least
    return {
        "_do_not_edit": "generated from the spec; change the spec and run `wallspec generate`",
        "generator": GENERATOR,
        "spec": spec.path,
        "sha256": spec.sha256,
        "sensors": [s.name for s in spec.sensors],
        "num_states": n,
        "invalid_action": spec.code(spec.invalid_action),
        "counter": {"min": spec.counter.min, "max": spec.counter.max},
        "initial": {"k1": spec.initial_k1, "fx": spec.initial_fx},
        "classify": [
            {"flags": [int(f) for f in flags], "k": classify(spec, flags)}
            for flags in product((False, True), repeat=len(spec.sensors))
        ],
        "decide": [{"k": k, "k1": k1, "fx": fx, "action": decide(spec, k, k1, fx)} for k, k1, fx in decide_cases],
        "examples": [
            {
                "ref": ex.ref,
                "k": ex.k,
                "k1": ex.k1,
                "fx": fx,
                "action": decide(spec, ex.k, ex.k1, fx),
                "narrated": spec.code(ex.action),
                "contradicted": ex.contradicts is not None,
            }
            for ex in spec.examples
            for fx in ([edge] if ex.direction == "cw" else [edge - 1] if ex.direction == "ccw" else [edge, edge - 1])
        ],
        "sequences": _sequences(spec),
        "from_state": _from_state(spec),
        **_motion_vectors(spec),
    }


# -- perception and motion -----------------------------------------------------------------

NONE, INVALID = semantics.RANGE_NONE, semantics.RANGE_INVALID


def _percept(spec: Spec, p: semantics.Percept) -> list[int]:
    """The percept in the order of every target's tuple (semantics.percept_fields)."""
    return semantics.percept_values(spec, p)


def _guard_scans(spec: Spec) -> list[tuple[str, list[int], int, int]]:
    """The guard's boundaries: a return exactly at radius + margin and at the swept width, the
    edge beams of the swept area (the bearing where its lateral offset reaches the width, and
    ±90°), the reach, invalid readings, and random scans near the body."""
    g = semantics.guard(spec)
    if g is None:
        return []
    rng = random.Random(SEED + 2)
    w, reach = g.width_mm, g.reach_mm
    at_margin = g.radius_mm + g.margin_mm
    cases: list[tuple[str, list[int], int, int]] = []
    for a in (0, 30000, -60000, 89999, 90000, -90000, 90001, -90001, 135000):
        for r in sorted({at_margin - 1, at_margin, at_margin + 1, w - 1, w, w + 1}):
            cases.append((f"guard_{a}_{r}", [r], a, 0))
    for r in (reach - 1, reach, w + 20, w + g.lookahead_mm // 2):
        # the first bearing whose offset from the heading line reaches the width: its beam and the one before
        edge = next((m for m in range(90001) if r * semantics.sin_q(m) >> semantics.SIN_Q >= w), 90000)
        for a in (edge - 1, edge, -edge, 1 - edge):
            cases.append((f"guard_edge_{r}_{a}", [r], a, 0))
    cases.append(("guard_invalid_ahead", [INVALID, NONE, INVALID, w + 5], -1000, 1000))
    cases.append(("guard_near_behind", [1] * 90 + [NONE] * 181 + [1] * 89, 90500, 1000))
    for i in range(8):
        n = rng.randint(1, 400)
        near = [rng.choice([rng.randint(1, reach + 50), INVALID, NONE, rng.randint(w - 3, w + 3)]) for _ in range(n)]
        cases.append((f"guard_random_{i:02d}", near, rng.randint(-200000, 200000), rng.randint(-5000, 5000)))
    return cases


def _scan(rng: random.Random, n: int) -> list[int]:
    """Ranges in mm: mostly near and far returns, some invalid and some with no return."""
    return [
        rng.choice(
            [rng.randint(1, 700), rng.randint(1, 3000), rng.randint(700, 65534), INVALID, NONE, rng.randint(690, 710)]
        )
        for _ in range(n)
    ]


def _perceive_cases(spec: Spec) -> list[tuple[str, list[int], int, int]]:
    rng = random.Random(SEED)
    threshold = min(semantics.milli(spec.threshold_m), NONE)
    arcs = [semantics.sensor_arc(s) for s in spec.sensors]
    cases: list[tuple[str, list[int], int, int]] = [
        ("n0", [], 0, 1000),
        ("n0_odd_angles", [], -(2**31), 2**31 - 1),
        ("all_invalid", [INVALID] * 360, 0, 1000),
        ("all_no_return", [NONE] * 360, 0, 1000),
        ("all_near", [100] * 360, 0, 1000),
        ("all_at_threshold", [threshold] * 360, 0, 1000),
        ("all_below_threshold", [max(1, threshold - 1)] * 360, 0, 1000),
    ]
    cases += [
        (f"n1_{a}_{r}", [r], a, 1000) for a in (0, 90000, -90000, 179999, -180000) for r in (1, threshold, NONE, 0)
    ]
    for j, (start, span) in enumerate(arcs):
        name = spec.sensors[j].name
        # A sector with no valid beam: its beams invalid, every other beam far.
        blind = [INVALID if semantics.in_arc(semantics.wrap_mdeg(i * 1000), start, span) else 5000 for i in range(360)]
        cases.append((f"{name}_no_valid_beam", blind, 0, 1000))
        # Beams exactly on the sector's edges: the start belongs to it, the end does not.
        end = semantics.wrap_mdeg(start + span)
        for r in (threshold - 1, threshold, threshold + 1):
            cases.append((f"{name}_start_edge_{r}", [r], start, 0))
            cases.append((f"{name}_end_edge_{r}", [r], end, 0))
            cases.append((f"{name}_edges_{r}", [r, r, r], start - 1, 1))
    cases += [(f"random_360_{i:02d}", _scan(rng, 360), 0, 1000) for i in range(6)]
    cases += [
        (
            f"random_shape_{i:02d}",
            _scan(rng, rng.randint(1, 400)),
            rng.randint(-400000, 400000),
            rng.randint(-400000, 400000),
        )
        for i in range(8)
    ]
    cases += [(f"random_laser_{i:02d}", _scan(rng, 541), -135000, 500) for i in range(2)]
    return cases + _guard_scans(spec)


def _command_cases(spec: Spec) -> list[dict[str, Any]]:
    rng = random.Random(SEED + 1)
    g = semantics.gains(spec)
    sides = semantics.side_sensors(spec)
    codes = sorted(a.code for a in spec.actions)
    # From the initial state: cw after no step, ccw after two steps past a decrementing k1.
    dec = min(spec.counter.decrement_when_k1, default=spec.initial_k1)
    inc = min(spec.counter.increment_when_k1, default=spec.initial_k1)
    prefixes = [[], [dec, dec], [inc] * 3, [dec] * 300]
    distances = [1, 100, 500, 640, 699, 700, 701, 760, 1000, NONE]
    bearings = [0, 90000, -90000, 179999, -180000, 45000, -135000]
    if g is not None:
        distances += [g.engage_mm - 1, g.engage_mm, g.follow_mm, g.centre_mm // 2, g.centre_mm - g.follow_mm]
        offsets = (-1, 0, 1, -5000, 5000, -12000, 12000, -90000, 90000)
        bearings += [b + d for b in g.bearing_mdeg.values() for d in offsets]
    percepts: list[list[int]] = []
    for d in distances:
        for b in bearings:
            percepts.append([1, *[d, b, *[NONE, 0] * (len(sides) - 1)][: 2 * len(sides)]])  # one wall only
        percepts.append([1, *[d, bearings[-1]] * len(sides)])  # both walls as near: a corridor
    g_guard = semantics.guard(spec)
    clears = [] if g_guard is None else [0, 1, g_guard.lookahead_mm // 2, g_guard.lookahead_mm - 1]
    clears += [] if g_guard is None else [g_guard.lookahead_mm, g_guard.lookahead_mm + 1, NONE]
    if g_guard is not None:  # the guard takes the full lookahead in the motion law's grid
        percepts = [[*p, g_guard.lookahead_mm] for p in percepts]
        percepts += [[1, *[g.follow_mm if g else 700, 90000] * len(sides), c] for c in clears]
    n_grid = len(percepts)
    for _ in range(100):
        percepts.append(
            [
                rng.randint(1, len(spec.states)),
                *[
                    rng.choice([rng.randint(1, 2000), NONE]) if i % 2 == 0 else rng.randint(-180000, 179999)
                    for i in range(2 * len(sides))
                ],
                *([] if g_guard is None else [rng.choice([*clears, rng.randint(0, g_guard.lookahead_mm)])]),
            ]
        )
    cases: list[dict[str, Any]] = []
    for n, steps in enumerate(prefixes):
        ctl = Controller(spec)
        for k in steps:
            ctl.step(k)
        for i, percept in enumerate(percepts):
            grid = i < n_grid
            if (grid and n >= 2) or (not grid and (i + n) % len(prefixes)):
                continue  # the grid in both directions, the random percepts once each
            follow = [spec.code(spec.motion.follow_action)] if spec.motion else codes[:1]
            for action in follow if grid else [*codes, -128, max(codes) + 1]:
                p = semantics.percept_of(spec, percept)
                v, omega = semantics.command(spec, ctl.fx, action, p)
                cases.append(
                    {"steps": runs(steps), "fx": ctl.fx, "action": action, "percept": percept, "v": v, "omega": omega}
                )
    return cases


def _f32(x: float) -> float:
    return float(struct.unpack("f", struct.pack("f", x))[0]) if math.isfinite(x) and abs(x) < 3e38 else x


def _json_float(x: float) -> float | str:
    return x if math.isfinite(x) else str(x)


def _conversions() -> dict[str, list[dict[str, Any]]]:
    """The float API's conversion, on values every float width holds exactly (f32)."""
    ranges = [
        0.0,
        -0.0,
        -1.0,
        math.nan,
        math.inf,
        -math.inf,
        1e-7,
        0.0004,
        0.0005,
        0.0015,
        0.6995,
        0.7,
        0.7005,
        1.0,
        10.0,
        65.5,
        65.534,
        65.5345,
        65.535,
        1e9,
        3.4e38,
    ]
    angles = [
        0.0,
        math.nan,
        math.inf,
        -math.inf,
        math.pi,
        -math.pi,
        math.pi / 180,
        2 * math.pi / 360,
        -2.356194,
        0.0043633,
        1e-9,
        1e10,
        -1e10,
        37.0,
        -37.0,
    ]
    return {
        "range_codes": [{"m": _json_float(_f32(r)), "mm": semantics.range_code(_f32(r))} for r in ranges],
        "angle_codes": [{"rad": _json_float(_f32(a)), "mdeg": semantics.angle_code(_f32(a))} for a in angles],
    }


def _motion_vectors(spec: Spec) -> dict[str, Any]:
    perceive = [
        {
            "name": name,
            "ranges_mm": ranges,
            "angle_min_mdeg": amin,
            "angle_increment_mdeg": ainc,
            "percept": _percept(spec, semantics.perceive(spec, ranges, amin, ainc)),
        }
        for name, ranges, amin, ainc in _perceive_cases(spec)
    ]
    return {
        "perceive": perceive,
        "command": _command_cases(spec),
        "sides": list(semantics.side_sensors(spec)),
        "percept_fields": [list(f) for f in semantics.percept_fields(spec)],
        **_conversions(),
    }


def render(spec: Spec) -> str:
    """vectors.json text: compact rows, sorted keys, so it is byte-identical everywhere."""
    data = vectors(spec)
    lines = ["{"]
    keys = sorted(data)
    for i, key in enumerate(keys):
        value = data[key]
        comma = "," if i < len(keys) - 1 else ""
        if isinstance(value, list) and value and isinstance(value[0], dict):
            lines.append(f"  {json.dumps(key)}: [")
            lines += [
                f"    {json.dumps(item, sort_keys=True)}{',' if j < len(value) - 1 else ''}"
                for j, item in enumerate(value)
            ]
            lines.append(f"  ]{comma}")
        else:
            lines.append(f"  {json.dumps(key)}: {json.dumps(value, sort_keys=True)}{comma}")
    lines.append("}")
    return "\n".join(lines) + "\n"

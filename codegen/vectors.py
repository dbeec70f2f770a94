"""Conformance vectors, computed from the reference semantics and written once as
``vectors.json`` for every target (as Kaitai Struct writes its test specs once).

Step sequences are run-length encoded, ``[[value, repeat], ...]``, so the runs that
drive the counter to its bounds stay small on disk.
"""

from __future__ import annotations

import json
import random
from collections.abc import Iterable, Sequence
from itertools import product
from typing import Any

from wallspec.spec.model import Spec
from wallspec.spec.semantics import classify, decide, update_counter, valid_state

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

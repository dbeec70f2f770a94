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
from wallspec.spec.semantics import Controller, classify, decide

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


def _sequence(spec: Spec, name: str, ks: list[int]) -> dict[str, Any]:
    ctl = Controller(spec)
    actions = [ctl.step(k) for k in ks]
    return {"name": name, "steps": runs(ks), "actions": runs(actions), "final": {"k1": ctl.k1, "fx": ctl.fx}}


def _sequences(spec: Spec) -> list[dict[str, Any]]:
    n = len(spec.states)
    c = spec.counter
    inc = min(c.increment_when_k1, default=1)
    dec = min(c.decrement_when_k1, default=1)
    span = c.max - c.min
    rng = random.Random(SEED)
    # Each k twice, then k1 followed by k for every pair: every (k, k1) transition occurs.
    every_pair = [k for k in spec.state_ids for _ in range(2)]
    every_pair += [s for k1 in spec.state_ids for k in spec.state_ids for s in (k1, k)]
    seqs = [
        ("every_state_twice_then_each_pair", every_pair),
        ("saturate_up_then_every_state", [inc] * (c.max - spec.initial_fx + 3) + list(spec.state_ids)),
        ("saturate_down_then_every_state", [dec] * (spec.initial_fx - c.min + 3) + list(spec.state_ids)),
        ("full_swing", [inc] * (span // 2 + 2) + [dec] * (span + 3) + [inc] * 4 + list(spec.state_ids)),
        ("counter_sign_flips", [inc, dec] * 8 + [dec, dec, inc, inc, inc] * 4 + list(spec.state_ids) * 2),
        ("invalid_inputs", [0, inc, 0, n + 1, dec, 255, 1, n, 200, n + 1, 0, 0, 2, *spec.state_ids]),
    ]
    seqs += [(f"random_{i:02d}", [rng.randint(1, n) for _ in range(96)]) for i in range(16)]
    seqs += [
        (f"random_with_invalid_{i:02d}", [rng.choice([0, n + 1, 255, *spec.state_ids]) for _ in range(64)])
        for i in range(4)
    ]
    return [_sequence(spec, name, ks) for name, ks in seqs]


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

"""On random rule tables, the z3 checker's verdicts match brute-force enumeration."""

from __future__ import annotations

from itertools import product
from pathlib import Path
from typing import Any

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tests.support.specgen import PAPER_INVARIANTS, PAPER_SENSORS, document, write
from wallspec.spec import Spec, load
from wallspec.spec.model import DIRECTIONS
from wallspec.spec.semantics import IncompleteSpec, classify, decide, resolve, update_counter
from wallspec.verify.checks import run_checks

PAPER_STATES = {
    1: {"name": "clear", "when": {"front": False, "left": False, "right": False}},
    2: {"name": "left_wall", "when": {"front": False, "left": True, "right": False}},
    3: {"name": "front_wall", "when": {"front": True, "left": False, "right": False}},
    4: {"name": "right_wall", "when": {"front": False, "left": False, "right": True}},
    5: {"name": "left_front", "when": {"front": True, "left": True, "right": False}},
    6: {"name": "right_front", "when": {"front": True, "left": False, "right": True}},
    7: {"name": "corridor", "when": {"front": False, "left": True, "right": True}},
    8: {"name": "dead_end", "when": {"front": True, "left": True, "right": True}},
}
MIRROR = {
    "sensors": {"front": "front", "left": "right", "right": "left"},
    "actions": {"forward": "forward", "left": "right", "right": "left", "stop": "stop"},
}
MOVES = ["forward", "left", "right"]
IDS = range(1, 9)
WAYS = DIRECTIONS


@st.composite
def random_docs(draw: st.DrawFn) -> dict[str, Any]:
    table = {k: [draw(st.sampled_from([*MOVES, "fx"])) for _ in IDS] for k in IDS}
    tie: dict[str, dict[int, list[str | None]]] = {w: {} for w in WAYS}
    for w in WAYS:
        for k in IDS:
            row = []
            for k1 in IDS:
                wanted = table[k][k1 - 1] == "fx"
                present = draw(st.booleans()) if draw(st.integers(0, 9)) == 0 else wanted
                row.append(draw(st.sampled_from(MOVES)) if present else None)
            tie[w][k] = row
    states = dict(PAPER_STATES)
    if draw(st.integers(0, 4)) == 0:  # sometimes break the encoding
        states[8] = {
            "name": "dead_end",
            "when": draw(st.sampled_from([{"front": True}, {"front": True, "left": True}])),
        }
    return document(
        sensors=PAPER_SENSORS,
        states=states,
        table=table,
        cw=tie["cw"],
        ccw=tie["ccw"],
        columns=list(IDS),
        width=8,
        saturate=draw(st.booleans()),
        inc=draw(st.lists(st.sampled_from([1, 2, 3]), max_size=2, unique=True)),
        dec=draw(st.lists(st.sampled_from([4, 5, 6]), max_size=2, unique=True)),
        mirror=MIRROR,
        invariants=PAPER_INVARIANTS,
    )


def brute_force(spec: Spec) -> dict[str, bool]:
    """Each check's verdict (True = holds) by enumerating every input."""
    flags = list(product((False, True), repeat=3))
    names = [s.name for s in spec.sensors]
    matches = {f: [st.id for st in spec.states if st.holds(dict(zip(names, f, strict=True)))] for f in flags}
    verdict = {
        "encoding": all(len(m) == 1 for m in matches.values()),
        "completeness": all(
            k1 in IDS and (spec.table[(k, k1)].value != "fx" or (k, k1) in spec.tiebreak[w])
            for k in IDS
            for k1 in IDS
            for w in WAYS
        ),
        "disjointness": not any(
            spec.table[(k, k1)].value != "fx" and (k, k1) in spec.tiebreak[w] for k in IDS for k1 in IDS for w in WAYS
        ),
    }
    c = spec.counter
    # Wrapping arithmetic overflows when some counter value and k1 step out of the width.
    verdict["counter_safety"] = c.saturate or all(
        c.min <= fx + (k1 in c.increment_when_k1) - (k1 in c.decrement_when_k1) <= c.max
        for fx in range(c.min, c.max + 1)
        for k1 in IDS
    )
    if not all(verdict.values()) and not (verdict["encoding"] and verdict["completeness"] and verdict["disjointness"]):
        return verdict
    fxs = range(c.min, c.max + 1)
    verdict["update_order"] = all(
        decide(spec, k, k1, fx) == decide(spec, k, k1, update_counter(spec, fx, k1))
        for k in IDS
        for k1 in IDS
        for fx in fxs
    )
    ok = True
    for inv in spec.invariants:
        for f in flags:
            env = dict(zip(names, f, strict=True))
            applies = all(env[s] == v for s, v in inv.when) and not (
                inv.unless is not None and all(env[s] == v for s, v in inv.unless)
            )
            if applies:
                k = classify(spec, f)
                ok &= all(resolve(spec, k, k1, w) not in inv.forbid for k1 in IDS for w in WAYS)
    verdict["invariants"] = ok
    assert spec.mirror is not None
    mirror_state = {classify(spec, f): classify(spec, (f[0], f[2], f[1])) for f in flags}
    verdict["mirror"] = all(
        resolve(spec, mirror_state[k], mirror_state[k1], WAYS[1 - WAYS.index(w)])
        == spec.mirror.actions[resolve(spec, k, k1, w)]
        for k in IDS
        for k1 in IDS
        for w in WAYS
    ) and all(
        ((k in c.increment_when_k1) - (k in c.decrement_when_k1))
        == -((mirror_state[k] in c.increment_when_k1) - (mirror_state[k] in c.decrement_when_k1))
        for k in IDS
    )
    return verdict


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(doc=random_docs())
def test_checker_matches_brute_force(tmp_path: Path, doc: dict[str, Any]) -> None:
    spec = load(write(doc, tmp_path / "random.yaml"))
    expected = brute_force(spec)
    got = {r.name: r.status for r in run_checks(spec) if not r.skipped}
    for name, holds in expected.items():
        assert got[name] == ("proved" if holds else "failed"), (name, got)
    try:
        for k in IDS:
            for k1 in IDS:
                for w in WAYS:
                    resolve(spec, k, k1, w)
    except IncompleteSpec:
        assert got["completeness"] == "failed"

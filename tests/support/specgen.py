"""Specs built in code: random rule tables for property tests and synthetic N-sensor specs
for the 16-state test and the benchmarks."""

from __future__ import annotations

from itertools import product
from pathlib import Path
from typing import Any

from ruamel.yaml import YAML

from wallspec.spec import load
from wallspec.spec.semantics import classify, resolve

PAPER = Path(__file__).resolve().parents[2] / "spec" / "wall_following.yaml"
ACTIONS = {
    "forward": {"code": 0, "v_mps": 0.2, "omega_radps": 0.0},
    "right": {"code": -1, "v_mps": 0.0, "omega_radps": -0.3},
    "left": {"code": -2, "v_mps": 0.0, "omega_radps": 0.3},
    "stop": {"code": 1, "v_mps": 0.0, "omega_radps": 0.0},
}
PAPER_SENSORS = [
    {"name": "front", "from_deg": -30, "to_deg": 30},
    {"name": "left", "from_deg": 30, "to_deg": 120},
    {"name": "right", "from_deg": -120, "to_deg": -30},
]
PAPER_INVARIANTS = [
    {"name": "no_forward_into_front_obstacle", "doc": "d", "when": {"front": True}, "forbid": ["forward"]},
    {
        "name": "no_left_turn_into_left_obstacle",
        "doc": "d",
        "when": {"left": True},
        "unless": {"front": True, "left": True, "right": True},
        "forbid": ["left"],
    },
    {
        "name": "no_right_turn_into_right_obstacle",
        "doc": "d",
        "when": {"right": True},
        "unless": {"front": True, "left": True, "right": True},
        "forbid": ["right"],
    },
]


def document(
    *,
    sensors: list[dict[str, Any]],
    states: dict[int, dict[str, Any]],
    table: dict[int, list[str]],
    cw: dict[int, list[str | None]],
    ccw: dict[int, list[str | None]],
    columns: list[int],
    width: int = 16,
    saturate: bool = True,
    inc: list[int] | None = None,
    dec: list[int] | None = None,
    mirror: dict[str, Any] | None = None,
    invariants: list[dict[str, Any]] | None = None,
) -> dict[str, Any]:
    n = len(states)
    return {
        "meta": {"name": "wallfollow", "c_prefix": "wf", "title": "generated for tests", "source": "tests"},
        "sensing": {"threshold_m": 0.7, "sensors": sensors},
        "states": states,
        "actions": ACTIONS,
        "table": {"columns": list(range(1, n + 1)), "rows": table},
        "tiebreak": {"cw": {"columns": columns, "rows": cw}, "ccw": {"columns": columns, "rows": ccw}},
        "counter": {
            "width_bits": width,
            "saturate": saturate,
            "increment_when_k1": inc if inc is not None else [2],
            "decrement_when_k1": dec if dec is not None else [4],
            "clockwise_when_at_least": 0,
        },
        "initial": {"k1": 1, "fx": 0},
        "invalid_input": {"action": "stop", "history": "keep"},
        "properties": {"invariants": invariants or [], **({"mirror": mirror} if mirror is not None else {})},
    }


def write(doc: dict[str, Any], path: Path) -> Path:
    yaml = YAML(typ="safe", pure=True)
    yaml.default_flow_style = None  # lists of scalars inline, like the hand-written specs
    yaml.representer.ignore_aliases = lambda *_: True  # specs may not use anchors
    with path.open("w", encoding="utf-8") as f:
        yaml.dump(doc, f)
    return path


def synthetic(n_sensors: int) -> dict[str, Any]:
    """A valid spec with N sensors and 2^N states: the paper's rules on (front, left, right),
    the extra sensors ignored. Every check applies and proves."""
    paper = load(PAPER)
    sensors = [
        *PAPER_SENSORS,
        *[{"name": f"aux{i}", "from_deg": 120 + 10 * i, "to_deg": 125 + 10 * i} for i in range(n_sensors - 3)],
    ]
    names = [s["name"] for s in sensors]
    combos = list(product((False, True), repeat=n_sensors))
    states = {
        i + 1: {"name": f"s{i + 1}", "when": dict(zip(names, flags, strict=True))} for i, flags in enumerate(combos)
    }
    project = {i + 1: classify(paper, flags[:3]) for i, flags in enumerate(combos)}  # state -> paper state
    ids = list(states)
    table = {
        k: [
            "fx"
            if paper.table[(project[k], project[k1])].value == "fx"
            else paper.table[(project[k], project[k1])].value
            for k1 in ids
        ]
        for k in ids
    }
    tie: dict[str, dict[int, list[str | None]]] = {
        way: {
            k: [resolve(paper, project[k], project[k1], way) if table[k][k1 - 1] == "fx" else None for k1 in ids]
            for k in ids
        }
        for way in ("cw", "ccw")
    }
    mirror_sensor = {"front": "front", "left": "right", "right": "left", **{n: n for n in names[3:]}}
    return document(
        sensors=sensors,
        states=states,
        table=table,
        cw=tie["cw"],
        ccw=tie["ccw"],
        columns=ids,
        inc=[k for k in ids if project[k] == 2],
        dec=[k for k in ids if project[k] == 4],
        mirror={
            "sensors": mirror_sensor,
            "actions": {"forward": "forward", "left": "right", "right": "left", "stop": "stop"},
        },
        invariants=PAPER_INVARIANTS,
    )


def general(n_sensors: int, width: int = 16, saturate: bool = True) -> dict[str, Any]:
    """A valid spec with N sensors (1..7) splitting the circle into equal sectors, 2^N
    states and a counter of any width: every third cell is decided by the counter."""
    step = 360 / n_sensors
    sensors = [
        {"name": f"s{i}", "from_deg": -180 + i * step, "to_deg": -180 + (i + 1) * step} for i in range(n_sensors)
    ]
    names = [s["name"] for s in sensors]
    combos = list(product((False, True), repeat=n_sensors))
    states = {i + 1: {"name": f"st{i + 1}", "when": dict(zip(names, c, strict=True))} for i, c in enumerate(combos)}
    ids = list(states)
    moves = ["forward", "right", "left"]
    table = {k: ["fx" if (k + k1) % 3 == 0 else moves[(7 * k + k1) % 3] for k1 in ids] for k in ids}
    cw: dict[int, list[str | None]] = {k: ["right" if c == "fx" else None for c in row] for k, row in table.items()}
    ccw: dict[int, list[str | None]] = {k: ["left" if c == "fx" else None for c in row] for k, row in table.items()}
    return document(
        sensors=sensors,
        states=states,
        table=table,
        cw=cw,
        ccw=ccw,
        columns=ids,
        width=width,
        saturate=saturate,
        inc=[1],
        dec=[2],
    )


def one_state(width: int = 16) -> dict[str, Any]:
    """One sensor and one state that holds whatever it reads: a 1 x 1 table."""
    return document(
        sensors=[{"name": "s0", "from_deg": -45, "to_deg": 45}],
        states={1: {"name": "only", "when": [{"s0": True}, {"s0": False}]}},
        table={1: ["fx"]},
        cw={1: ["right"]},
        ccw={1: ["left"]},
        columns=[1],
        width=width,
        inc=[1],
        dec=[],
    )

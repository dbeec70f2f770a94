"""Semantic diff of two specs: what a rule edit changes in behaviour, proofs and parameters."""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

from wallspec.spec.model import DIRECTIONS, FX, Direction, Motion, Spec
from wallspec.spec.semantics import IncompleteSpec, resolve

from .checks import run_checks

NONE = "(none)"
# The motion block's plain values; its sides are listed field by field below.
MOTION_VALUES = tuple(f.name for f in fields(Motion) if f.name not in ("sides", "location"))


@dataclass(frozen=True)
class CellChange:
    k: int
    k1: int
    direction: Direction
    old: str
    new: str
    field: str  # the block that decides NEW's action: "table", "tiebreak.cw" or "tiebreak.ccw"

    def as_json(self) -> dict[str, Any]:
        return {
            "k": self.k, "k1": self.k1, "direction": self.direction, "old": self.old, "new": self.new,
            "field": self.field,
        }  # fmt: skip


@dataclass(frozen=True)
class Change:
    name: str
    old: Any
    new: Any

    def as_json(self) -> dict[str, Any]:
        return {"name": self.name, "old": self.old, "new": self.new}


@dataclass(frozen=True)
class SpecDiff:
    changes: list[CellChange]
    properties: list[Change]
    parameters: list[Change]

    @property
    def empty(self) -> bool:
        return not (self.changes or self.properties or self.parameters)

    def as_json(self) -> dict[str, Any]:
        return {
            "changes": [c.as_json() for c in self.changes],
            "properties": [p.as_json() for p in self.properties],
            "parameters": [p.as_json() for p in self.parameters],
        }


def _action(spec: Spec, k: int, k1: int, way: Direction) -> str:
    if k not in spec.state_ids or k1 not in spec.state_ids:
        return NONE
    try:
        return resolve(spec, k, k1, way)
    except IncompleteSpec:
        return NONE


def _deciding_block(spec: Spec, k: int, k1: int, way: Direction) -> str:
    """Where the spec writes the action of (k, k1, way): Table 1, or the tie-break it defers to."""
    cell = spec.table.get((k, k1))
    return f"tiebreak.{way}" if cell is not None and cell.value == FX else "table"


def parameters(spec: Spec) -> dict[str, Any]:
    """Every behaviour-relevant value outside the tables, by its dotted path in the spec file
    (a list or mapping entry by its name or number). tests/test_diff.py holds this to the
    document model: each of its fields is here, in the tables, or named as not behaviour."""
    c = spec.counter
    values: dict[str, Any] = {
        "sensing.threshold_m": spec.threshold_m,
        "sensing.beams.empty_sector": "blocked" if spec.beams.empty_sector_blocked else "clear",
        "counter.width_bits": c.width_bits,
        "counter.saturate": c.saturate,
        "counter.increment_when_k1": sorted(c.increment_when_k1),
        "counter.decrement_when_k1": sorted(c.decrement_when_k1),
        "counter.clockwise_when_at_least": c.clockwise_when_at_least,
        "initial.k1": spec.initial_k1,
        "initial.fx": spec.initial_fx,
        "invalid_input.action": spec.invalid_action,
        "invalid_input.history": spec.invalid_history,
        "states.count": len(spec.states),
        "safety.guard": spec.safety.guard,
        "safety.radius_m": spec.safety.radius_m,
        "safety.margin_m": spec.safety.margin_m,
        "safety.lookahead_m": spec.safety.lookahead_m,
    }
    for s in spec.sensors:
        values[f"sensing.sensors.{s.name}.from_deg"] = s.from_deg
        values[f"sensing.sensors.{s.name}.to_deg"] = s.to_deg
    for st in spec.states:
        values[f"states.{st.id}.when"] = [dict(cube) for cube in st.cubes]
    for a in spec.actions:
        values[f"actions.{a.name}.code"] = a.code
        values[f"actions.{a.name}.v_mps"] = a.v_mps
        values[f"actions.{a.name}.omega_radps"] = a.omega_radps
    if spec.motion is not None:
        m = spec.motion
        for name in MOTION_VALUES:
            values[f"motion.{name}"] = getattr(m, name)
        for way, side in m.sides.items():
            values[f"motion.sides.{way}.sensor"] = side.sensor
            values[f"motion.sides.{way}.also"] = list(side.also)
            values[f"motion.sides.{way}.bearing_deg"] = side.bearing_deg
    return values


def changed_cells(old: Spec, new: Spec) -> list[CellChange]:
    """Every (k, k1, direction) whose resolved action differs, with the block that decides it
    in NEW (in OLD for a state NEW no longer has)."""
    ids = sorted(set(old.state_ids) | set(new.state_ids))
    return [
        CellChange(k, k1, way, a, b, _deciding_block(new if k in new.state_ids else old, k, k1, way))
        for k in ids
        for k1 in ids
        for way in DIRECTIONS
        if (a := _action(old, k, k1, way)) != (b := _action(new, k, k1, way))
    ]


def diff(old: Spec, new: Spec) -> SpecDiff:
    cells = changed_cells(old, new)
    before = {r.name: r.status for r in run_checks(old)}
    after = {r.name: r.status for r in run_checks(new)}
    props = [
        Change(name, before.get(name, "not declared"), after.get(name, "not declared"))
        for name in sorted(set(before) | set(after))
        if before.get(name) != after.get(name)
    ]
    p_old, p_new = parameters(old), parameters(new)
    params = [
        Change(name, p_old.get(name), p_new.get(name))
        for name in sorted(set(p_old) | set(p_new))
        if p_old.get(name) != p_new.get(name)
    ]
    return SpecDiff(cells, props, params)


def render(d: SpecDiff, old: Spec, new: Spec) -> list[str]:
    """Compact, grouped by Table 1 row: fits a pull-request comment."""
    if d.empty:
        return [f"no behavioural change between {old.path} and {new.path}"]
    lines = [f"wallspec diff {old.path} -> {new.path}"]
    if d.changes:
        lines.append(f"rules: {len(d.changes)} (k, k1, direction) entries changed")
        for k in sorted({c.k for c in d.changes}):
            name = new.state(k).name if k in new.state_ids else old.state(k).name
            row = [c for c in d.changes if c.k == k]
            parts = []
            for k1 in sorted({c.k1 for c in row}):
                pair = {c.direction: c for c in row if c.k1 == k1}
                if len(pair) == 2 and pair["cw"].old == pair["ccw"].old and pair["cw"].new == pair["ccw"].new:
                    parts.append(f"k1={k1}: {pair['cw'].old} -> {pair['cw'].new}")
                else:
                    parts += [f"k1={k1} {w}: {pair[w].old} -> {pair[w].new}" for w in DIRECTIONS if w in pair]
            lines.append(f"  k={k} {name}: " + "; ".join(parts))
    if d.properties:
        lines.append("properties:")
        lines += [f"  {p.name}: {p.old} -> {p.new}" for p in d.properties]
    if d.parameters:
        lines.append("parameters:")
        lines += [f"  {p.name}: {p.old} -> {p.new}" for p in d.parameters]
    return lines

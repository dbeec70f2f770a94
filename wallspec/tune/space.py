"""The search space of `wallspec tune`: which table entries and parameters may change, to what.

An *entry* is a Table 1 cell that is an action, ``(k, k1, None)``, or one tie-break entry of
an ``fx`` cell, ``(k, k1, "cw"|"ccw")``. The layout of the tables (which cells are ``fx``)
is kept, so disjointness, completeness and update order stay proved by construction.

Constraints are encoded so that failing candidates are not generated at all:

* each invariant forbids actions in the states where it applies (for every k1 and f_x), so
  every entry of row k only draws from the actions no invariant forbids in state k;
* a declared mirror ties each entry to its mirror image ``(mk, mk1, other direction)``,
  which then takes the mirrored action: the space is searched over one entry per pair.

Parameters marked in the spec's ``tunable:`` block move on a grid of their ``step``;
with a mirror, ``left.from_deg`` and ``right.to_deg`` (and so on) move together.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
from dataclasses import dataclass

from wallspec.spec.model import DIRECTIONS, FX, Cell, Direction, Sensor, Spec
from wallspec.spec.semantics import classify

Entry = tuple[int, int, Direction | None]


def entry_codes(entry: Entry) -> tuple[int, ...]:
    """The (k, k1, direction) codes an entry decides, as they appear in a run's trace."""
    k, k1, way = entry
    ways = DIRECTIONS if way is None else (way,)
    return tuple(trace_code(k, k1, w) for w in ways)


def trace_code(k: int, k1: int, way: Direction) -> int:
    return (k << 9) | (k1 << 1) | (way == "ccw")


@dataclass(frozen=True)
class Orbit:
    """Entries that change together: one, or an entry and its mirror image."""

    entries: tuple[Entry, ...]
    allowed: tuple[str, ...]  # actions of the first entry; the others take the mirrored one


@dataclass(frozen=True)
class Axis:
    """One tunable parameter (with its mirror partner, negated) on its grid."""

    param: str
    values: tuple[float, ...]
    partner: str | None


@dataclass(frozen=True)
class Candidate:
    """A point of the space: an action per orbit and a value index per axis."""

    actions: tuple[str, ...]
    values: tuple[int, ...]

    def key(self) -> str:
        return ",".join(self.actions) + "|" + ",".join(map(str, self.values))

    @classmethod
    def from_key(cls, key: str) -> Candidate:
        actions, _, values = key.partition("|")
        return cls(tuple(actions.split(",")) if actions else (), tuple(int(v) for v in values.split(",") if v))


def base_entries(spec: Spec) -> dict[Entry, str]:
    """Every editable entry of the spec with its current action."""
    found: dict[Entry, str] = {}
    for (k, k1), cell in sorted(spec.table.items()):
        if cell.value != FX:
            found[(k, k1, None)] = cell.value
        else:
            for way in DIRECTIONS:
                found[(k, k1, way)] = spec.tiebreak[way][(k, k1)].value
    return found


def _flag_sets(spec: Spec) -> list[tuple[bool, ...]]:
    return list(itertools.product((False, True), repeat=len(spec.sensors)))


def allowed_by_invariants(spec: Spec) -> dict[int, tuple[str, ...]]:
    """State k -> the actions no invariant forbids in it (never the invalid-input action)."""
    names = [s.name for s in spec.sensors]
    forbidden: dict[int, set[str]] = {k: {spec.invalid_action} for k in spec.state_ids}
    for flags in _flag_sets(spec):
        k = classify(spec, flags)
        values = dict(zip(names, flags, strict=True))
        for inv in spec.invariants:
            applies = all(values[s] == v for s, v in inv.when)
            if inv.unless is not None and all(values[s] == v for s, v in inv.unless):
                applies = False
            if applies and k:
                forbidden[k] |= inv.forbid
    return {k: tuple(a.name for a in spec.actions if a.name not in forbidden[k]) for k in spec.state_ids}


def mirror_states(spec: Spec) -> dict[int, int] | None:
    """State k -> its mirror image, or None when there is no mirror or it is not a function of k."""
    mir = spec.mirror
    if mir is None:
        return None
    names = [s.name for s in spec.sensors]
    image: dict[int, int] = {}
    for flags in _flag_sets(spec):
        values = dict(zip(names, flags, strict=True))
        k = classify(spec, flags)
        mk = classify(spec, [values[mir.sensors[n]] for n in names])
        if image.setdefault(k, mk) != mk:
            return None
    return image


class Space:
    """The candidates reachable from ``spec``; ``encode=False`` drops every constraint (for tests)."""

    def __init__(self, spec: Spec, *, encode: bool = True) -> None:
        self.spec = spec
        self.base = base_entries(spec)
        self.encode = encode
        allowed = allowed_by_invariants(spec)
        every = tuple(a.name for a in spec.actions if a.name != spec.invalid_action)
        image = mirror_states(spec) if encode else None
        mir_actions = spec.mirror.actions if spec.mirror is not None else {}
        self.action_mirror = mir_actions
        orbits: list[Orbit] = []
        seen: set[Entry] = set()
        for entry in self.base:
            if entry in seen:
                continue
            k, k1, way = entry
            own = allowed[k] if encode else every
            partner: Entry | None = None
            if image is not None:
                other: Direction | None = None if way is None else ("ccw" if way == "cw" else "cw")
                candidate = (image[k], image[k1], other)
                partner = candidate if candidate in self.base else None
            if partner is None or partner == entry:
                choices = tuple(a for a in own if partner is None or mir_actions[a] == a)
                orbits.append(Orbit((entry,), choices))
                seen.add(entry)
            else:
                mk = partner[0]
                choices = tuple(a for a in own if mir_actions[a] in allowed[mk])
                orbits.append(Orbit((entry, partner), choices))
                seen.update((entry, partner))
        self.orbits = tuple(orbits)
        self.axes = self._axes(spec, mirror=encode and spec.mirror is not None)

    @staticmethod
    def _axes(spec: Spec, *, mirror: bool) -> tuple[Axis, ...]:
        declared = {t.param: t for t in spec.tunable}
        axes: list[Axis] = []
        tied: set[str] = set()
        for t in spec.tunable:
            if t.param in tied:
                continue
            current = _param_value(spec, t.param)
            grid = {round(t.min + i * t.step, 9) for i in range(int((t.max - t.min) / t.step + 1e-9) + 1)}
            grid.add(round(current, 9))
            partner = _mirror_param(spec, t.param) if mirror else None
            if partner not in declared:
                partner = None
            if partner is not None:
                tied.add(partner)
            axes.append(Axis(t.param, tuple(sorted(grid)), partner))
        return tuple(axes)

    def origin(self) -> Candidate:
        """The spec itself."""
        actions = tuple(self.base[o.entries[0]] for o in self.orbits)
        values = tuple(a.values.index(round(_param_value(self.spec, a.param), 9)) for a in self.axes)
        return Candidate(actions, values)

    def assignment(self, c: Candidate) -> dict[Entry, str]:
        """Every entry's action in candidate ``c``."""
        found: dict[Entry, str] = {}
        for orbit, action in zip(self.orbits, c.actions, strict=True):
            found[orbit.entries[0]] = action
            for other in orbit.entries[1:]:
                found[other] = self.action_mirror[action]
        return found

    def parameters(self, c: Candidate) -> dict[str, float]:
        found: dict[str, float] = {}
        for axis, i in zip(self.axes, c.values, strict=True):
            found[axis.param] = axis.values[i]
            if axis.partner is not None:
                found[axis.partner] = -axis.values[i]
        return found

    def changed_codes(self, a: Candidate, b: Candidate) -> set[int] | None:
        """Trace codes whose action differs between a and b; None when a parameter differs
        (then every run may differ)."""
        if a.values != b.values:
            return None
        ea, eb = self.assignment(a), self.assignment(b)
        return {code for e in ea if ea[e] != eb[e] for code in entry_codes(e)}

    def materialize(self, c: Candidate) -> Spec:
        """The candidate as a Spec (cells keep the locations of the cells they replace)."""
        spec = self.spec
        table = dict(spec.table)
        tiebreak = {way: dict(cells) for way, cells in spec.tiebreak.items()}
        for (k, k1, way), action in self.assignment(c).items():
            if way is None:
                table[(k, k1)] = Cell(action, spec.table[(k, k1)].location)
            else:
                tiebreak[way][(k, k1)] = Cell(action, spec.tiebreak[way][(k, k1)].location)
        params = self.parameters(c)
        sensors = tuple(
            Sensor(
                s.name,
                params.get(f"{s.name}.from_deg", s.from_deg),
                params.get(f"{s.name}.to_deg", s.to_deg),
                s.index,
            )
            for s in spec.sensors
        )
        threshold = params.get("threshold_m", spec.threshold_m)
        return dataclasses.replace(
            spec,
            table=table,
            tiebreak=tiebreak,
            sensors=sensors,
            threshold_m=threshold,
            sha256=hashlib.sha256(f"{spec.sha256}|{c.key()}".encode()).hexdigest(),
        )


def _param_value(spec: Spec, param: str) -> float:
    if param == "threshold_m":
        return spec.threshold_m
    name, _, field = param.partition(".")
    sensor = next(s for s in spec.sensors if s.name == name)
    return float(getattr(sensor, field))


def _mirror_param(spec: Spec, param: str) -> str | None:
    """``left.from_deg`` <-> ``right.to_deg`` (negated) under the spec's mirror."""
    if spec.mirror is None or param == "threshold_m":
        return None
    name, _, field = param.partition(".")
    other = "to_deg" if field == "from_deg" else "from_deg"
    return f"{spec.mirror.sensors[name]}.{other}"

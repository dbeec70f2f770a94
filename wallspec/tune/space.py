"""The search space of `wallspec tune`: which table entries and parameters may change, to what.

An *entry* is a Table 1 cell that is an action, ``(k, k1, None)``, or one tie-break entry of
an ``fx`` cell, ``(k, k1, "cw"|"ccw")``. The layout of the tables (which cells are ``fx``)
is kept, so disjointness, completeness and update order stay proved by construction.

Constraints are encoded so that failing candidates are not generated at all:

* each invariant forbids actions in the states where it applies (for every k1 and f_x), so
  every entry of row k only draws from the actions no invariant forbids in state k;
* a declared mirror ties each entry to its mirror image ``(mk, mk1, other direction)``,
  which then takes the mirrored action: the space is searched over one entry per pair.

Parameters marked in the spec's ``tunable:`` block move on a grid of their ``step``. Sector
edges that are one edge move together: an edge two sectors share (``front.to_deg`` and
``left.from_deg`` at 25 degrees) and, with a mirror, its mirror image, negated (``front.from_deg``
and ``right.to_deg``), so a moved edge opens no gap and no overlap. A move of the motion law's
distances takes along the distance a spacing ties it to (spec/parameters.py: the engage and
centring distances stay above the follow distance) as far as that one's grid allows; a
candidate whose spacing no grid can restore is rejected by the ``motion_distances`` proof
before it is simulated.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
from dataclasses import dataclass

from wallspec.spec import parameters as params_
from wallspec.spec.model import DIRECTIONS, FX, Cell, Direction, Spec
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
    """One tunable parameter on its grid, and the parameters tied to it: each takes the axis's
    value times its sign (-1 for a mirror image, 1 for the same edge of the next sector)."""

    param: str
    values: tuple[float, ...]
    ties: tuple[tuple[str, int], ...] = ()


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
        self.current = params_.values(spec)
        self.axes = self._axes(spec, self.current, tie=encode)
        self._axis_of = {a.param: i for i, a in enumerate(self.axes)}

    @staticmethod
    def _axes(spec: Spec, current: dict[str, float], *, tie: bool) -> tuple[Axis, ...]:
        axes: list[Axis] = []
        covered: set[str] = set()
        for t in spec.tunable:
            if t.param in covered:
                continue
            ties = _ties(spec, t.param, current) if tie else {}
            covered |= {t.param, *ties}
            grid = {round(t.min + i * t.step, 9) for i in range(int((t.max - t.min) / t.step + 1e-9) + 1)}
            grid.add(round(current[t.param], 9))
            axes.append(Axis(t.param, tuple(sorted(grid)), tuple(sorted(ties.items()))))
        return tuple(axes)

    def origin(self) -> Candidate:
        """The spec itself."""
        actions = tuple(self.base[o.entries[0]] for o in self.orbits)
        values = tuple(a.values.index(round(self.current[a.param], 9)) for a in self.axes)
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
            found |= {param: sign * axis.values[i] for param, sign in axis.ties}
        return found

    def step(self, c: Candidate, axis: int, delta: int) -> Candidate:
        """``c`` with one axis moved ``delta`` grid steps (within its grid). When encoding, a
        motion-law spacing the move breaks is restored by moving the other distance of the
        spacing as few steps as its grid allows; one that cannot be restored stays broken, and
        the ``motion_distances`` proof rejects the candidate."""
        values = list(c.values)
        values[axis] = min(len(self.axes[axis].values) - 1, max(0, values[axis] + delta))
        if not self.encode:
            return Candidate(c.actions, tuple(values))
        moved = self.axes[axis].param
        clearance = params_.clearance_mm(self.spec.safety)
        for _ in params_.SPACINGS:  # each round restores one spacing, moving the distance it ties
            now = self.current | self.parameters(Candidate(c.actions, tuple(values)))
            broken = params_.broken_spacing(now, clearance)
            if broken is None:
                break
            # the moved distance stays; the other one of the spacing follows it
            other, way = (broken.lower, -1) if broken.upper == moved else (broken.upper, 1)
            if other is None or other not in self._axis_of:
                break
            i = self._axis_of[other]
            while broken.shortfall_mm(now, clearance) > 0 and 0 <= values[i] + way < len(self.axes[i].values):
                values[i] += way
                now = self.current | self.parameters(Candidate(c.actions, tuple(values)))
            if broken.shortfall_mm(now, clearance) > 0:
                break  # its grid ends first: the proof rejects the candidate
            moved = other
        return Candidate(c.actions, tuple(values))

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
        return dataclasses.replace(
            params_.with_values(spec, self.parameters(c)),
            table=table,
            tiebreak=tiebreak,
            sha256=hashlib.sha256(f"{spec.sha256}|{c.key()}".encode()).hexdigest(),
        )


def _ties(spec: Spec, param: str, current: dict[str, float]) -> dict[str, int]:
    """The sector edges that are one edge with ``param`` (none for other parameters), each with
    the sign it takes: the same edge of the neighbouring sector, and with a mirror the mirror
    image, negated; an edge is tied only where the spec's values already agree."""
    if param.partition(".")[2] not in params_.EDGES:
        return {}
    signs = {param: 1}
    todo = [param]
    while todo:
        edge = todo.pop()
        name, _, field = edge.partition(".")
        other_field = "to_deg" if field == "from_deg" else "from_deg"
        linked = [(f"{s.name}.{other_field}", 1) for s in spec.sensors if s.name != name]
        if spec.mirror is not None:
            linked.append((f"{spec.mirror.sensors[name]}.{other_field}", -1))
        for other, sign in linked:
            if other not in signs and current[other] == sign * current[edge]:
                signs[other] = sign * signs[edge]
                todo.append(other)
    del signs[param]
    return signs

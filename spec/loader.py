"""Load a spec: safe YAML -> shape validation (pydantic) -> cross-references -> Spec."""

from __future__ import annotations

import hashlib
import os
import re
import typing
import unicodedata
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from . import document as doc
from . import parameters
from .errors import Location, Problem, SpecError
from .model import (
    DIRECTIONS,
    FX,
    Action,
    BeamPolicy,
    Cell,
    Counter,
    Direction,
    Example,
    Invariant,
    Mirror,
    Motion,
    Safety,
    Sensor,
    Side,
    Spec,
    State,
    Tunable,
)
from .reserved import C_HEADERS, c_identifiers, clash
from .semantics import milli
from .validation import placed_errors
from .yamlsafe import MAX_PROBLEMS, Path_, Positions, read

_TYPE_WORDS = {
    "int_type": "a whole number",
    "int_from_float": "a whole number",
    "float_type": "a number",
    "bool_type": "true or false",
    "string_type": "text in quotes or a plain word",
    "dict_type": "a mapping (key: value)",
    "list_type": "a list [a, b, ...]",
    "model_type": "a mapping (key: value)",
    "model_attributes_type": "a mapping (key: value)",
    "none_required": "nothing (~)",
}


# Upper-cased action names become bare C macros (`#define FORWARD ...` while the rule table
# is written) and module constants in Python and Rust, beside the generated ones below; an
# action that lands on one of these breaks the build or, in Python, silently rebinds it.
_GENERATED_CONSTANTS = frozenset(
    "SPEC_SHA256 MOTION THRESHOLD_M SENSORS NUM_STATES STATE_NAMES FX_MIN FX_MAX STATE_OF RULES CODE_MIN CELL"
    " FX_MOVE FX_STOP".split()
)
_C_LIBRARY_MACROS = re.compile(
    r"^(U?INT(8|16|32|64|MAX|PTR|_LEAST(8|16|32|64)|_FAST(8|16|32|64))_(MIN|MAX|C)"
    r"|(PTRDIFF|SIG_ATOMIC|SIZE|WCHAR|WINT)_(MIN|MAX)|NULL|PROGMEM|PGM_P|PGM_VOID_P|PSTR)$"
)
# Control characters end a line in some target (\x85 and U+2028 too), so a file name with
# one would split the "from <spec>" comments of generated files and MANIFEST; surrogates
# (from a file name that is not UTF-8) cannot be written out at all.
_UNSAFE_IN_FILE_NAME = ("Cc", "Cs", "Zl", "Zp")


def _number(value: int) -> str:
    """An integer for a message: a 4000-digit one would swamp the line."""
    text = str(value)
    return text if len(text) <= 24 else f"{text[:12]}... ({len(text)} digits)"


def _first_odd_character(name: Any) -> str:
    """Why a name fails the identifier pattern, when the quoted name does not show it: a
    look-alike such as Cyrillic U+0430 reads as a valid 'a' unless it is pointed out."""
    if not isinstance(name, str):
        return ""
    for i, ch in enumerate(name):
        if not (ch.isascii() and (ch.islower() or ch.isdigit() or ch == "_")):
            if ch.isascii() or unicodedata.category(ch)[0] == "C":
                return ""  # visible already: plain ASCII, or shown as an escape
            return f" (character {i + 1} is U+{ord(ch):04X} {unicodedata.name(ch, 'unnamed')})"
    return ""


def _unsafe_file_name(file: str) -> str | None:
    """What makes a spec's file name unfit for generated comments, or None."""
    for ch in file:
        if unicodedata.category(ch) in _UNSAFE_IN_FILE_NAME:
            return f"U+{ord(ch):04X}"
    return None


def display_path(path: Path) -> str:
    """The path as shown in messages and generated headers: relative to cwd when inside it."""
    rel = os.path.relpath(path.resolve(), Path.cwd())
    return Path(rel).as_posix() if not rel.startswith("..") else path.resolve().as_posix()


def _describe(value: Any) -> str:
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return f"'{str(value).lower()}'"
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    text = repr(value) if not isinstance(value, str) else f"the text '{value}'"
    return text if len(text) <= 48 else text[:45] + "..."


def _model_at(path: Path_) -> type[BaseModel] | None:
    """The pydantic model that validates the mapping at ``path`` (to list allowed keys)."""
    current: Any = doc.SpecDocument
    for part in path:
        if isinstance(current, type) and issubclass(current, BaseModel):
            if not isinstance(part, str) or part not in current.model_fields:
                return None
            current = current.model_fields[part].annotation
        else:
            args = [a for a in typing.get_args(current) if a is not type(None)]
            if not args:
                return None
            current = args[-1]
        while typing.get_origin(current) is typing.Union or type(current).__name__ == "UnionType":
            options = [a for a in typing.get_args(current) if a is not type(None)]
            current = options[0]
    return current if isinstance(current, type) and issubclass(current, BaseModel) else None


def _range_of(path: Path_) -> str | None:
    """The number field's range as its constraints say, e.g. ``(0, 2]``, ±MAGNITUDE where
    unbounded; None when ``path`` is no model's field."""
    model = _model_at(path[:-1])
    info = model.model_fields.get(str(path[-1])) if model is not None and path else None
    if info is None:
        return None
    lows: list[tuple[float, bool]] = [(-doc.MAGNITUDE, False)]  # (bound, open)
    highs: list[tuple[float, bool]] = [(doc.MAGNITUDE, False)]
    for c in info.metadata:
        for attr, bounds, is_open in (("ge", lows, False), ("gt", lows, True), ("le", highs, False),
                                      ("lt", highs, True)):
            if getattr(c, attr, None) is not None:
                bounds.append((float(getattr(c, attr)), is_open))
    lo, lo_open = max(lows)
    hi, hi_open = min(highs, key=lambda b: (b[0], not b[1]))
    return f"{'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}"


def _problem(data: Any, path: Path_, where: Location, err: Any) -> Problem:
    is_key = "[key]" in err["loc"]
    kind = err["type"]
    value = err.get("input")
    ctx = err.get("ctx") or {}
    name = str(path[-1]) if path else "the document"
    if kind == "missing":
        what, fix = f"missing key '{name}'", "add it (see spec/wall_following.yaml for an example)"
    elif kind == "extra_forbidden":
        model = _model_at(path[:-1])
        allowed = ", ".join(model.model_fields) if model else ""
        what = f"unknown key '{name}'"
        fix = f"remove it or fix its spelling (allowed here: {allowed})" if allowed else "remove it"
    elif kind == "invalid_key" or (is_key and kind == "string_type"):
        what, fix = f"key {_describe(value)} must be a name here", "write a name: lower-case letters, digits and '_'"
    elif kind in _TYPE_WORDS:
        what = f"'{name}' must be {_TYPE_WORDS[kind]}, not {_describe(value)}"
        fix = f"write {_TYPE_WORDS[kind]}"
    elif kind == "string_pattern_mismatch" and path[:1] == ("tunable",):
        what = f"{_describe(value)} is not a tunable parameter"
        motion = ", ".join(doc.TUNABLE_MOTION_FIELDS)
        fix = f"use {parameters.THRESHOLD}, motion.FIELD ({motion}), SENSOR.from_deg or SENSOR.to_deg"
    elif kind == "string_pattern_mismatch":
        what, fix = (
            f"{_describe(value)} is not a valid name{_first_odd_character(value)}",
            (
                "use lower-case ASCII letters, digits and '_', starting with a letter "
                "(names become C, Rust and Python identifiers)"
            ),
        )
    elif kind in ("greater_than_equal", "less_than_equal", "greater_than", "less_than"):
        bound = next(iter(ctx.values()), "?")
        rel = {"greater_than_equal": ">=", "less_than_equal": "<=", "greater_than": ">", "less_than": "<"}[kind]
        span = _range_of(path)
        what = f"'{name}' is {_describe(value)}, out of range"
        fix = f"use a value {rel} {bound}" if span is None else f"use a value in {span}"
    elif kind == "literal_error":
        what, fix = f"'{name}' is {_describe(value)}", f"use one of {ctx.get('expected', '?')}"
    elif kind in ("too_short", "too_long"):
        what = f"'{name}' has {ctx.get('actual_length', '?')} entries"
        limit = f"at least {ctx.get('min_length')}" if kind == "too_short" else f"at most {ctx.get('max_length')}"
        fix = f"use {limit} entries"
    elif kind == "value_error":
        what = f"'{name}' is {_describe(value)}: {err['msg'].removeprefix('Value error, ')}"
        fix = f"use a finite number in {_range_of(path) or f'±{doc.MAGNITUDE}'}"
    elif kind == "string_too_long":
        what, fix = f"'{name}' is too long", f"keep it under {ctx.get('max_length')} characters"
    else:
        what, fix = f"'{name}': {err['msg']}", "see spec/schema.json for the expected shape"
    return Problem(where, what, fix)


def _shape(data: Any, positions: Positions) -> doc.SpecDocument:
    if not isinstance(data, dict):
        raise SpecError(
            [
                Problem(
                    positions.of(()),
                    f"the document is {_describe(data)}, not a mapping",
                    "start from a copy of spec/wall_following.yaml",
                )
            ]
        )
    try:
        return doc.SpecDocument.model_validate(data)
    except ValidationError as e:
        found = placed_errors(e, data, positions)
        # Union types report one error per branch; keep the most specific per place:
        # drop an error whose path leads to another kept one (longest paths first).
        found.sort(key=lambda pwe: (-len(pwe[0]), pwe[2]["type"] in _TYPE_WORDS))  # a wrong type last
        covered: set[Path_] = set()
        kept: list[tuple[Path_, Location, Any]] = []
        for path, where, err in found:
            if path in covered:
                continue
            covered.update(path[:i] for i in range(len(path) + 1))
            kept.append((path, where, err))
        kept.sort(key=lambda pwe: (pwe[1].line, pwe[1].col))  # file order, as SpecError reports
        problems = [_problem(data, path, where, err) for path, where, err in kept[:MAX_PROBLEMS]]
        raise SpecError(problems, len(kept) - len(problems)) from None


class _Resolver:
    """Cross-reference checks, one method per section; collects every problem before giving up."""

    def __init__(self, d: doc.SpecDocument, pos: Positions) -> None:
        self.d = d
        self.pos = pos
        self.problems: list[Problem] = []
        self.omitted = 0  # problems past MAX_PROBLEMS, counted only
        self.n = len(d.states)
        self.valid = set(range(1, self.n + 1))
        self.sensor_names = {s.name for s in d.sensing.sensors}
        self.action_names = set(d.actions)

    # -- reporting helpers ----------------------------------------------------
    def bad(self, path: Path_, what: str, fix: str, key: bool = False) -> None:
        if len(self.problems) >= MAX_PROBLEMS:
            self.omitted += 1
            return
        where = self.pos.key_of(path) if key else self.pos.of(path)
        self.problems.append(Problem(where, what, fix))

    def name_free(self, path: Path_, name: str, what: str) -> None:
        reason = clash(name)
        if reason:
            self.bad(path, f"{what} '{name}' is {reason}", "choose another name")

    def action_name_free(self, path: Path_, name: str) -> None:
        """An action is also the bare macro and constant NAME in the generated code."""
        upper = name.upper()
        prefix = self.d.meta.c_prefix.upper() + "_"
        if upper in _GENERATED_CONSTANTS:
            self.bad(
                path,
                f"action name '{name}' becomes {upper}, which the generated code defines too",
                "rename it",
                key=True,
            )
        elif _C_LIBRARY_MACROS.match(upper):
            self.bad(path, f"action name '{name}' becomes {upper}, a C library macro", "rename it", key=True)
        elif upper.startswith(prefix):
            self.bad(
                path,
                f"action name '{name}' starts with the C prefix '{prefix.lower()}'",
                "rename it: its macro could redefine one of the header's",
                key=True,
            )

    def sensor_name_free(self, path: Path_, name: str) -> None:
        """A sensor is also a parameter of the generated C classify, beside its types and tables."""
        if name.endswith("_t"):
            self.bad(path, f"sensor name '{name}' ends in '_t', like the C types", "rename it (C reserves *_t names)")
        elif name.startswith(self.d.meta.c_prefix + "_"):
            self.bad(
                path,
                f"sensor name '{name}' starts with the C prefix '{self.d.meta.c_prefix}_'",
                "rename it: as a parameter it would hide a generated table or function",
            )

    def cube(self, path: Path_, cube: dict[str, bool]) -> tuple[tuple[str, bool], ...]:
        for s in cube:
            if s not in self.sensor_names:
                self.bad(
                    (*path, s), f"unknown sensor '{s}'", f"use one of {', '.join(sorted(self.sensor_names))}", key=True
                )
        return tuple((s, v) for s, v in cube.items() if s in self.sensor_names)

    def action_ref(self, path: Path_, value: str, allow_fx: bool = False) -> None:
        if value not in self.action_names and not (allow_fx and value == FX):
            choices = ", ".join(self.d.actions) + (" or fx" if allow_fx else "")
            self.bad(path, f"unknown action '{value}'", f"use one of {choices}")

    def state_ref(self, path: Path_, value: int, what: str = "state", key: bool = False) -> bool:
        if value not in self.valid:
            self.bad(path, f"{what} {_number(value)} does not exist", f"use a state number 1..{self.n}", key=key)
            return False
        return True

    # -- sections -------------------------------------------------------------
    def sensors(self) -> tuple[Sensor, ...]:
        seen: set[str] = set()
        for i, s in enumerate(self.d.sensing.sensors):
            path: Path_ = ("sensing", "sensors", i)
            if s.name in seen:
                self.bad((*path, "name"), f"duplicate sensor '{s.name}'", "give each sensor its own name")
            seen.add(s.name)
            self.name_free((*path, "name"), s.name, "sensor name")
            self.sensor_name_free((*path, "name"), s.name)
        sensors = tuple(Sensor(s.name, s.from_deg, s.to_deg, i) for i, s in enumerate(self.d.sensing.sensors))
        threshold = self.d.sensing.threshold_m
        if milli(threshold) < 1:  # ranges are whole millimetres: nothing could ever be nearer
            self.bad(
                ("sensing", "threshold_m"),
                f"'threshold_m' is {threshold:g}, below the 1 mm resolution of the range codes: no reading "
                "could ever be near",
                "give a threshold of at least 0.001 m",
            )
        for sensor in sensors:
            if sensor.span_deg == 0:
                self.bad(
                    ("sensing", "sensors", sensor.index, "to_deg"),
                    f"the sector from {sensor.from_deg:g} to {sensor.to_deg:g} degrees is empty (one direction)",
                    "a sector runs counter-clockwise from from_deg to to_deg; -180 to 180 is the whole circle",
                )
        self.name_free(("meta", "name"), self.d.meta.name, "meta.name")
        if self.d.meta.name in C_HEADERS:
            self.bad(
                ("meta", "name"),
                f"meta.name '{self.d.meta.name}' names a C or avr-libc header, which the generated header includes",
                "choose another name",
            )
        self.name_free(("meta", "c_prefix"), self.d.meta.c_prefix, "meta.c_prefix")
        return sensors

    def states(self) -> tuple[State, ...]:
        ids = sorted(self.d.states)
        if ids != list(range(1, self.n + 1)):
            self.bad(("states",), f"state numbers are {ids}", f"number the states 1..{self.n} without gaps")
        combos = 2 ** len(self.d.sensing.sensors)
        if self.n > combos:
            self.bad(
                ("states",),
                f"{self.n} states but the sensors give only {combos} combinations",
                "remove states or add sensors",
            )
        states: list[State] = []
        names: set[str] = set()
        for k in ids:
            st = self.d.states[k]
            if st.name in names:
                self.bad(("states", k, "name"), f"duplicate state name '{st.name}'", "give each state its own name")
            names.add(st.name)
            self.name_free(("states", k, "name"), st.name, "state name")
            cubes: tuple[tuple[tuple[str, bool], ...], ...]
            if isinstance(st.when, dict):
                cubes = (self.cube(("states", k, "when"), st.when),)
            else:
                if not st.when:
                    self.bad(("states", k, "when"), "empty list of conditions", "give at least one condition")
                cubes = tuple(self.cube(("states", k, "when", i), c) for i, c in enumerate(st.when))
            states.append(State(k, st.name, cubes, self.pos.key_of(("states", k))))
        return tuple(states)

    def actions(self) -> tuple[Action, ...]:
        actions: list[Action] = []
        codes: dict[int, str] = {}
        for name, a in self.d.actions.items():
            path: Path_ = ("actions", name)
            if name == FX:
                self.bad(
                    path, "'fx' cannot name an action", "it marks counter-decided cells; rename the action", key=True
                )
            self.name_free(path, name, "action name")
            self.action_name_free(path, name)
            if a.code in codes:
                self.bad(
                    (*path, "code"),
                    f"action code {a.code} is used by '{codes[a.code]}' too",
                    "give every action its own code",
                )
            codes[a.code] = name
            actions.append(Action(name, a.code, a.v_mps, a.omega_radps, self.pos.key_of(path)))
        return tuple(actions)

    def table(self) -> dict[tuple[int, int], Cell]:
        t = self.d.table
        cells: dict[tuple[int, int], Cell] = {}
        expected = list(range(1, self.n + 1))
        if t.columns != expected:
            self.bad(("table", "columns"), f"columns are {t.columns}", f"list every state once, in order: {expected}")
        for k, row in sorted(t.rows.items()):
            if not self.state_ref(("table", "rows", k), k, "row for state", key=True):
                continue
            if len(row) != len(t.columns):
                self.bad(
                    ("table", "rows", k),
                    f"row {k} has {len(row)} cells for {len(t.columns)} columns",
                    "give one cell per column",
                )
            for i, (k1, value) in enumerate(zip(t.columns, row, strict=False)):
                self.action_ref(("table", "rows", k, i), value, allow_fx=True)
                cells[(k, k1)] = Cell(value, self.pos.of(("table", "rows", k, i)))
        for k in sorted(self.valid - set(t.rows)):
            self.bad(("table", "rows"), f"Table 1 has no row for state {k}", f"add a row '{k}: [...]'")
        return cells

    def tiebreak(self) -> tuple[dict[Direction, dict[tuple[int, int], Cell]], dict[Direction, dict[int, Location]]]:
        cells: dict[Direction, dict[tuple[int, int], Cell]] = {"cw": {}, "ccw": {}}
        rows: dict[Direction, dict[int, Location]] = {"cw": {}, "ccw": {}}
        if self.d.tiebreak is None:
            return cells, rows
        for way in DIRECTIONS:
            tb: doc.TiebreakTable = getattr(self.d.tiebreak, way)
            base: Path_ = ("tiebreak", way)
            if len(set(tb.columns)) != len(tb.columns):
                self.bad((*base, "columns"), "a column is listed twice", "list each state once")
            for i, k1 in enumerate(tb.columns):
                self.state_ref((*base, "columns", i), k1, "column state")
            for k, row in sorted(tb.rows.items()):
                if not self.state_ref((*base, "rows", k), k, "row for state", key=True):
                    continue
                rows[way][k] = self.pos.key_of((*base, "rows", k))
                if len(row) != len(tb.columns):
                    self.bad(
                        (*base, "rows", k),
                        f"row {k} has {len(row)} cells for {len(tb.columns)} columns",
                        "give one cell per column, ~ for a blank",
                    )
                for i, (k1, value) in enumerate(zip(tb.columns, row, strict=False)):
                    if value is None or k1 not in self.valid:
                        continue
                    self.action_ref((*base, "rows", k, i), value)
                    cells[way][(k, k1)] = Cell(value, self.pos.of((*base, "rows", k, i)))
        return cells, rows

    def counter(self) -> Counter:
        c = self.d.counter
        counter = Counter(
            c.width_bits,
            c.saturate,
            frozenset(c.increment_when_k1),
            frozenset(c.decrement_when_k1),
            c.clockwise_when_at_least,
            self.pos.key_of(("counter",)),
        )
        for field_name in ("increment_when_k1", "decrement_when_k1"):
            for i, k1 in enumerate(getattr(c, field_name)):
                self.state_ref(("counter", field_name, i), k1)
        both = counter.increment_when_k1 & counter.decrement_when_k1
        if both:
            self.bad(
                ("counter", "decrement_when_k1"),
                f"state(s) {sorted(both)} both increment and decrement",
                "list each state in one of the two",
            )
        # At the minimum, fx >= it always holds: Table 3 could never apply, and the generated
        # C compares a narrow counter with a constant it cannot be below (-Wtype-limits).
        bounded: tuple[tuple[Path_, int, int], ...] = (
            (("counter", "clockwise_when_at_least"), c.clockwise_when_at_least, counter.min + 1),
            (("initial", "fx"), self.d.initial.fx, counter.min),
        )
        for path, value, low in bounded:
            if not counter.min <= value <= counter.max:
                self.bad(
                    path,
                    f"{_number(value)} does not fit a {c.width_bits}-bit counter",
                    f"use a value in {low}..{counter.max}",
                )
            elif value < low:
                self.bad(
                    path, f"{value} is the counter minimum: fx is always at least that", f"use {low}..{counter.max}"
                )
        self.state_ref(("initial", "k1"), self.d.initial.k1)
        self.action_ref(("invalid_input", "action"), self.d.invalid_input.action)
        return counter

    def invariants(self) -> tuple[Invariant, ...]:
        invariants: list[Invariant] = []
        names: set[str] = set()
        for i, inv in enumerate(self.d.properties.invariants):
            path: Path_ = ("properties", "invariants", i)
            if inv.name in names:
                self.bad((*path, "name"), f"duplicate invariant '{inv.name}'", "give each invariant its own name")
            names.add(inv.name)
            for j, forbidden in enumerate(inv.forbid):
                self.action_ref((*path, "forbid", j), forbidden)
            unless = self.cube((*path, "unless"), inv.unless) if inv.unless is not None else None
            invariants.append(
                Invariant(
                    inv.name,
                    inv.doc,
                    self.cube((*path, "when"), inv.when),
                    unless,
                    frozenset(inv.forbid),
                    self.pos.of(path),
                )
            )
        return tuple(invariants)

    def mirror(self) -> Mirror | None:
        m = self.d.properties.mirror
        if m is None:
            return None
        maps = {"sensors": (m.sensors, self.sensor_names), "actions": (m.actions, self.action_names)}
        for label, (mapping, universe) in maps.items():
            if set(mapping) != universe or set(mapping.values()) != universe:
                self.bad(
                    ("properties", "mirror", label),
                    f"the mirror map of {label} is not one-to-one over all {label}",
                    f"map each of {', '.join(sorted(universe))} to exactly one, each used once",
                )
        return Mirror(dict(m.sensors), dict(m.actions), self.pos.of(("properties", "mirror")))

    def motion(self) -> Motion | None:
        m = self.d.motion
        if m is None:
            return None
        self.action_ref(("motion", "follow_action"), m.follow_action)
        sides: dict[Direction, doc.Side] = {"cw": m.sides.cw, "ccw": m.sides.ccw}
        for way, side in sides.items():
            if side.sensor not in self.sensor_names:
                self.bad(
                    ("motion", "sides", way, "sensor"),
                    f"unknown sensor '{side.sensor}'",
                    f"use one of {', '.join(sorted(self.sensor_names))}",
                )
            for i, name in enumerate(side.also):
                if name not in self.sensor_names:
                    self.bad(
                        ("motion", "sides", way, "also", i),
                        f"unknown sensor '{name}'",
                        f"use one of {', '.join(sorted(self.sensor_names))}",
                    )
                elif name == side.sensor or name in side.also[:i]:
                    self.bad(("motion", "sides", way, "also", i), f"sensor '{name}' is listed twice", "list it once")
        if m.sides.cw.sensor == m.sides.ccw.sensor:
            self.bad(("motion", "sides", "ccw", "sensor"), "both directions follow the same sector", "name two sectors")
        return Motion(
            follow_action=m.follow_action,
            follow_distance_m=m.follow_distance_m,
            engage_below_m=m.engage_below_m,
            centre_below_m=m.centre_below_m,
            gain_distance=m.gain_distance,
            gain_bearing=m.gain_bearing,
            omega_max_radps=m.omega_max_radps,
            sides={way: Side(side.sensor, side.bearing_deg, tuple(side.also)) for way, side in sides.items()},
            location=self.pos.key_of(("motion",)),
        )

    def safety(self) -> Safety:
        g = self.d.safety
        location = self.pos.key_of(("safety",)) if "safety" in self.d.model_fields_set else None
        return Safety(g.guard, g.radius_m, g.margin_m, g.lookahead_m, location)

    def identifiers(self) -> None:
        """No two spec names may become one identifier of the generated C, nor one that the
        generator declares itself (header guard included)."""
        d = self.d
        first: dict[str, tuple[Path_, str] | None] = {}
        found = c_identifiers(
            d.meta.c_prefix,
            d.meta.name,
            [(name, (("actions", name), f"action name '{name}'")) for name in d.actions],
            [(st.name, (("states", k, "name"), f"state name '{st.name}'")) for k, st in d.states.items()],
            [
                (s.name, (("sensing", "sensors", i, "name"), f"sensor name '{s.name}'"))
                for i, s in enumerate(d.sensing.sensors)
            ],
            (("meta", "name"), f"meta.name '{d.meta.name}' (the header guard)"),
        )
        for ident, origin in found:
            if ident not in first:
                first[ident] = origin
                continue
            earlier = first[ident]
            if origin is None or earlier == origin:
                continue
            path, what = origin
            key = path[0] == "actions"
            if earlier is None:
                self.bad(path, f"{what} becomes {ident}, which the generated C defines too", "rename it", key=key)
                continue
            line = (self.pos.key_of(earlier[0]) if earlier[0][0] == "actions" else self.pos.of(earlier[0])).line
            self.bad(
                path,
                f"{what} and {earlier[1]} (line {line}) both become {ident} in the generated C",
                "rename one of them",
                key=key,
            )

    def examples(self) -> tuple[Example, ...]:
        examples: list[Example] = []
        for i, ex in enumerate(self.d.examples):
            path: Path_ = ("examples", i)
            ok = self.state_ref((*path, "k"), ex.k, "k =") & self.state_ref((*path, "k1"), ex.k1, "k1 =")
            self.action_ref((*path, "action"), ex.action)
            if ok:
                examples.append(
                    Example(ex.ref, ex.k, ex.k1, ex.direction, ex.action, ex.contradicts, self.pos.of(path))
                )
        return tuple(examples)

    def tunable(self, safety: Safety) -> tuple[Tunable, ...]:
        """Each entry names a parameter the spec has, within the format's limits and above the
        robot's clearance for a distance, on a grid of whole steps that holds the spec's value."""
        found: list[Tunable] = []
        sensors = [s.name for s in self.d.sensing.sensors]
        clearance = parameters.clearance_mm(safety)
        for i, t in enumerate(self.d.tunable):
            path: Path_ = ("tunable", i)
            param = parameters.describe(t.param, sensors)
            if param is None:
                sensor = t.param.partition(".")[0]
                self.bad((*path, "param"), f"unknown sensor '{sensor}'", f"use one of {', '.join(sorted(sensors))}")
            elif param.path[0] == "motion" and self.d.motion is None:
                self.bad(
                    (*path, "param"), f"'{t.param}' is tunable but the spec has no motion block", "add one or drop it"
                )
            elif any(u.param == t.param for u in found):
                self.bad((*path, "param"), f"'{t.param}' is listed twice", "list each parameter once")
            elif self._bounds_bad(path, t, param, clearance, self._written(param.path)):
                pass
            else:
                found.append(Tunable(t.param, t.min, t.max, t.step, self.pos.of(path)))
        return tuple(found)

    def _written(self, path: Path_) -> float:
        """The value the document writes at ``path`` (a parameter's place)."""
        node: Any = self.d
        for part in path:
            node = node[part] if isinstance(part, int) else getattr(node, part)
        return float(node)

    def _bounds_bad(
        self, path: Path_, t: doc.Tunable, param: parameters.Parameter, clearance: int, value: float
    ) -> bool:
        """Reports the first thing wrong with an entry's range; False when there is none."""
        unit = f" {param.unit}" if param.unit else ""
        for end in ("min", "max"):
            bound = getattr(t, end)
            if not param.limits.holds(bound):
                self.bad(
                    (*path, end),
                    f"'{end}' {bound:g} of {t.param} lies outside the format's limits {param.limits}",
                    f"use a value in {param.limits}",
                )
                return True
        if not t.min < t.max:
            self.bad((*path, "max"), f"range {t.min:g}..{t.max:g} is empty", "give a 'max' above 'min'")
            return True
        lowest = param.clearances * clearance
        if param.clearances and milli(t.min) < lowest:
            self.bad(
                (*path, "min"),
                f"'min' {t.min:g}{unit} of {t.param} is below {parameters.clearance_text(param.clearances, clearance)}:"
                " the search would try a distance at which the body nears a wall",
                f"raise 'min' to at least {lowest / 1000:g}",
            )
            return True
        steps = parameters.whole_steps(t.min, t.max, t.step)
        if t.step < parameters.RESOLUTION or steps is None or not 1 <= steps <= parameters.MAX_STEPS:
            self.bad(
                (*path, "step"),
                f"'step' {t.step:g} does not divide the range {t.min:g}..{t.max:g} into 1 to "
                f"{parameters.MAX_STEPS} whole steps of at least {parameters.RESOLUTION:g}",
                f"use a step that does, such as {parameters.round_step(t.min, t.max, t.step):g}",
            )
            return True
        if not t.min <= value <= t.max:
            end = "min" if value < t.min else "max"
            line = self.pos.of(param.path).line
            self.bad(
                (*path, end),
                f"{t.param} is {value:g}{unit} (line {line}), outside its tunable range {t.min:g}..{t.max:g}",
                "widen the range to hold it, or change the value",
            )
            return True
        return False

    def resolve(self, file: str, raw: bytes) -> Spec:
        d = self.d
        sensors, states, actions = self.sensors(), self.states(), self.actions()
        table = self.table()
        tiebreak, tiebreak_rows = self.tiebreak()
        counter = self.counter()
        invariants, mirror, examples = self.invariants(), self.mirror(), self.examples()
        motion = self.motion()
        self.identifiers()
        safety = self.safety()
        tunable = self.tunable(safety)
        if self.problems:
            raise SpecError(self.problems, self.omitted)
        return Spec(
            path=file,
            sha256=hashlib.sha256(raw).hexdigest(),
            name=d.meta.name,
            c_prefix=d.meta.c_prefix,
            title=d.meta.title,
            source=d.meta.source,
            threshold_m=d.sensing.threshold_m,
            sensors=sensors,
            states=states,
            actions=actions,
            table=table,
            tiebreak=tiebreak,
            table_rows={k: self.pos.key_of(("table", "rows", k)) for k in d.table.rows if k in self.valid},
            tiebreak_rows=tiebreak_rows,
            counter=counter,
            initial_k1=d.initial.k1,
            initial_fx=d.initial.fx,
            invalid_action=d.invalid_input.action,
            invalid_history=d.invalid_input.history,
            invariants=invariants,
            mirror=mirror,
            examples=examples,
            locations={section: self.pos.key_of((section,)) for section in d.model_fields_set},
            beams=BeamPolicy(empty_sector_blocked=d.sensing.beams.empty_sector == "blocked"),
            motion=motion,
            no_opposite_turn_cycles=(
                self.pos.key_of(("properties", "no_opposite_turn_cycles"))
                if d.properties.no_opposite_turn_cycles
                else None
            ),
            sectors_cover_circle=(
                self.pos.key_of(("properties", "sectors_cover_circle")) if d.properties.sectors_cover_circle else None
            ),
            tunable=tunable,
            safety=safety,
        )


def load(path: str | Path) -> Spec:
    """Load and cross-reference a spec file; raises SpecError listing every problem."""
    p = Path(path)
    file = display_path(p)
    unsafe = _unsafe_file_name(file)
    if unsafe is not None:
        raise SpecError(
            [
                Problem(
                    Location(file, 1, 1),
                    f"the file name holds {unsafe}, which would break the generated comments",
                    "rename the file",
                )
            ]
        )
    document = read(p, file)
    d = _shape(document.data, document.positions)
    return _Resolver(d, document.positions).resolve(file, document.raw)

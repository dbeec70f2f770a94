"""The z3 checks. Each returns proved or failed with a concrete counterexample and the
spec locations of the entries involved; an unexpected solver problem is an error,
never a crash.

Well-formedness checks (completeness, disjointness, encoding) make the spec invalid
when they fail: its tables would not define a function. The others are properties.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

import z3

from wallspec.spec import parameters, semantics
from wallspec.spec.errors import Location
from wallspec.spec.model import DIRECTIONS, Direction, Spec
from wallspec.spec.semantics import direction

from . import guard, sensing
from .encoding import HOLE, Encoding

# "findings": the check holds as declared but lists what it found (undeclared dithering
# pairs): not a proof of their absence, and not a failure.
Status = Literal["proved", "findings", "failed", "error"]
PASSING: frozenset[str] = frozenset({"proved", "findings"})
SOLVER_TIMEOUT_MS = 60_000


@dataclass
class CheckResult:
    name: str
    title: str
    status: Status
    wellformedness: bool
    counterexample: dict[str, Any] | None = None
    location: list[str] = field(default_factory=list)
    message: str = ""
    notes: list[str] = field(default_factory=list)
    findings: list[str] = field(default_factory=list)  # one line each, with the cells' positions
    seconds: float = 0.0
    skipped: bool = False  # not run because the tables are not well-formed

    @property
    def passed(self) -> bool:
        return self.status in PASSING

    def as_json(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "title": self.title,
            "status": self.status,
            "wellformedness": self.wellformedness,
            "counterexample": self.counterexample,
            "location": self.location,
            "message": self.message,
            "notes": self.notes,
            "findings": self.findings,
            "seconds": round(self.seconds, 4),
            "skipped": self.skipped,
        }


@dataclass(frozen=True)
class Found:
    """A check's findings: its status becomes "findings" (when any), its message the summary."""

    summary: str
    items: list[str]


class _Failed(Exception):
    def __init__(self, message: str, counterexample: dict[str, Any], location: list[str]) -> None:
        super().__init__(message)
        self.counterexample = counterexample
        self.location = location


def _solve(*constraints: z3.BoolRef) -> z3.ModelRef | None:
    """A model of the constraints (a counterexample), or None when unsatisfiable."""
    solver = z3.Solver()
    solver.set("timeout", SOLVER_TIMEOUT_MS)
    solver.add(*constraints)
    verdict = solver.check()
    if verdict == z3.unknown:
        raise RuntimeError(f"z3 gave up: {solver.reason_unknown()}")
    return solver.model() if verdict == z3.sat else None


def _int(model: z3.ModelRef, term: z3.ExprRef) -> int:
    value = model.eval(term, model_completion=True)
    if isinstance(value, z3.BitVecNumRef):
        return int(value.as_signed_long())
    return int(value.as_long())


class Checker:
    def __init__(self, spec: Spec, edited: frozenset[tuple[int, int, Direction]] = frozenset()) -> None:
        self.spec = spec
        self.edited = edited  # cells the user changed: a failure that involves one names it first
        self.enc = Encoding(spec)
        self.k, self.k1 = z3.Int("k"), z3.Int("k1")
        self.cw = z3.Bool("cw")

    # -- helpers --------------------------------------------------------------
    def _name(self, code: int) -> str:
        if code == HOLE:
            return "(none)"
        return next((a.name for a in self.spec.actions if a.code == code), str(code))

    def _way(self, model: z3.ModelRef, cw: z3.BoolRef) -> Direction:
        return "cw" if z3.is_true(model.eval(cw, model_completion=True)) else "ccw"

    def _cells(self, k: int, k1: int, ways: tuple[Direction, ...] = DIRECTIONS) -> list[str]:
        out = []
        if (k, k1) in self.spec.table:
            out.append(str(self.spec.table[(k, k1)].location))
        for way in ways:
            if (k, k1) in self.spec.tiebreak[way]:
                out.append(str(self.spec.tiebreak[way][(k, k1)].location))
        return out

    def _tiebreak_place(self, way: Direction, k: int) -> Location:
        """Where a missing tie-break entry belongs: its row, else the tie-break section."""
        return (
            self.spec.tiebreak_rows[way].get(k) or self.spec.locations.get("tiebreak") or self.spec.locations["table"]
        )

    def _cell_pair(self) -> z3.BoolRef:
        return z3.And(self.enc.valid(self.k), self.enc.valid(self.k1))

    # -- well-formedness ------------------------------------------------------
    def completeness(self) -> None:
        enc, k, k1, cw = self.enc, self.k, self.k1, self.cw
        m = _solve(self._cell_pair(), enc.action(k, k1, cw) == HOLE)
        if m is not None:
            ki, k1i, way = _int(m, k), _int(m, k1), self._way(m, cw)
            table = "Table 2 (cw)" if way == "cw" else "Table 3 (ccw)"
            raise _Failed(
                f"(k={ki}, k1={k1i}, {way}) resolves to no action: Table 1 says fx but {table} has no entry",
                {"k": ki, "k1": k1i, "direction": way},
                [*self._cells(ki, k1i), str(self._tiebreak_place(way, ki))],
            )

    def disjointness(self) -> None:
        enc, k, k1 = self.enc, self.k, self.k1
        for way in DIRECTIONS:
            m = _solve(self._cell_pair(), z3.Not(enc.is_fx(k, k1)), enc.has_tiebreak(way, k, k1))
            if m is not None:
                ki, k1i = _int(m, k), _int(m, k1)
                raise _Failed(
                    f"(k={ki}, k1={k1i}) is defined twice: Table 1 says "
                    f"'{self.spec.table[(ki, k1i)].value}' and the {way} tie-break says "
                    f"'{self.spec.tiebreak[way][(ki, k1i)].value}' (a dead rule)",
                    {"k": ki, "k1": k1i, "direction": way},
                    self._cells(ki, k1i, (way,)),
                )

    def encoding(self) -> None:
        enc = self.enc
        s = enc.sensor_vars("")

        def flags(m: z3.ModelRef, vars_: dict[str, z3.BoolRef]) -> dict[str, bool]:
            return {name: z3.is_true(m.eval(v, model_completion=True)) for name, v in vars_.items()}

        m = _solve(*[z3.Not(enc.predicate(k, s)) for k in self.spec.state_ids])
        if m is not None:
            raise _Failed(
                f"sensor values {flags(m, s)} match no state",
                {"sensors": flags(m, s)},
                [str(self.spec.locations["states"])],
            )
        predicates = [enc.predicate(k, s) for k in self.spec.state_ids]
        if len(predicates) > 1 and _solve(z3.AtLeast(*predicates, 2)) is None:
            return  # no sensor values match two states: one query instead of one per pair
        for a in self.spec.state_ids:
            for b in self.spec.state_ids:
                if a < b:  # there is an overlap: the first pair in order names it, as it always has
                    m = _solve(enc.predicate(a, s), enc.predicate(b, s))
                    if m is not None:
                        raise _Failed(
                            f"sensor values {flags(m, s)} match both state {a} and state {b}",
                            {"sensors": flags(m, s), "states": [a, b]},
                            [str(self.spec.state(a).location), str(self.spec.state(b).location)],
                        )

    # -- properties -----------------------------------------------------------
    def update_order(self) -> None:
        enc, k, k1 = self.enc, self.k, self.k1
        fx = enc.counter_var("fx")
        after, _ = enc.update(fx, k1)
        m = _solve(self._cell_pair(), enc.decide(k, k1, fx) != enc.decide(k, k1, after))
        if m is not None:
            ki, k1i, fxi = _int(m, k), _int(m, k1), _int(m, fx)
            raise _Failed(
                f"(k={ki}, k1={k1i}, fx={fxi}): deciding after the counter update gives "
                f"'{self._name(_int(m, enc.decide(k, k1, after)))}' instead of "
                f"'{self._name(_int(m, enc.decide(k, k1, fx)))}'",
                {
                    "k": ki,
                    "k1": k1i,
                    "fx": fxi,
                    "before": self._name(_int(m, enc.decide(k, k1, fx))),
                    "after": self._name(_int(m, enc.decide(k, k1, after))),
                },
                [*self._cells(ki, k1i), str(self.spec.counter.location)],
            )

    def invariants(self) -> None:
        enc, k, k1 = self.enc, self.k, self.k1
        s = enc.sensor_vars("")
        fx = enc.counter_var("fx")
        # The table and the state predicates are built and asserted once; each invariant is
        # one push/pop on the same solver, so many invariants cost linear time, not
        # invariants x table size.
        act = enc.decide(k, k1, fx)
        solver = z3.Solver()
        solver.set("timeout", SOLVER_TIMEOUT_MS)
        solver.add(enc.in_state(k, s), enc.valid(k1))
        for inv in self.spec.invariants:
            condition = [enc.cube(inv.when, s)]
            if inv.unless is not None:
                condition.append(z3.Not(enc.cube(inv.unless, s)))
            forbidden = z3.Or(*[act == self.spec.code(a) for a in sorted(inv.forbid)])
            solver.push()
            solver.add(*condition, forbidden)
            verdict = solver.check()
            if verdict == z3.unknown:
                raise RuntimeError(f"z3 gave up: {solver.reason_unknown()}")
            m = solver.model() if verdict == z3.sat else None
            solver.pop()
            if m is not None:
                ki, k1i, fxi = _int(m, k), _int(m, k1), _int(m, fx)
                sensors = {n: z3.is_true(m.eval(v, model_completion=True)) for n, v in s.items()}
                way = direction(self.spec, fxi)
                raise _Failed(
                    f"invariant '{inv.name}' broken: with sensors {sensors} (k={ki}), k1={k1i}, "
                    f"fx={fxi} ({way}) the action is '{self._name(_int(m, act))}'",
                    {
                        "invariant": inv.name,
                        "sensors": sensors,
                        "k": ki,
                        "k1": k1i,
                        "fx": fxi,
                        "direction": way,
                        "action": self._name(_int(m, act)),
                    },
                    [*self._cells(ki, k1i, (way,)), str(inv.location)],  # the cell first: what to change
                )

    def mirror(self) -> None:
        mir = self.spec.mirror
        assert mir is not None  # run_checks skips specs that declare none
        enc = self.enc
        s, t = enc.sensor_vars("a_"), enc.sensor_vars("b_")
        ms = {name: s[mir.sensors[name]] for name in s}  # mirrored readings of s
        mt = {name: t[mir.sensors[name]] for name in t}
        k, k1, mk, mk1, cw = z3.Int("k"), z3.Int("k1"), z3.Int("mk"), z3.Int("mk1"), self.cw
        images = self._state_mirror()
        if images is None:  # the pairs of states that mirrored sensor values give
            pairing = [enc.in_state(k, s), enc.in_state(mk, ms), enc.in_state(k1, t), enc.in_state(mk1, mt)]
            counter_pairing = [enc.in_state(k, s), enc.in_state(mk, ms)]
        else:  # the same pairs, read from the state map: a far smaller query at 7 sensors
            pairing = [_maps(k, mk, images), _maps(k1, mk1, images)]
            counter_pairing = [pairing[0]]
        act, mirrored = enc.action(k, k1, cw), enc.action(mk, mk1, z3.Not(cw))
        expect = z3.IntVal(HOLE)
        for a, b in mir.actions.items():
            expect = z3.If(act == self.spec.code(a), z3.IntVal(self.spec.code(b)), expect)
        ways = {"cw": cw, "ccw": z3.Not(cw)}
        edited = [z3.And(k == a, k1 == b, ways[w]) for a, b, w in sorted(self.edited)]
        m = (_solve(*pairing, mirrored != expect, z3.Or(edited)) if edited else None) or _solve(
            *pairing, mirrored != expect
        )
        if m is not None:
            ki, k1i, mki, mk1i, way = _int(m, k), _int(m, k1), _int(m, mk), _int(m, mk1), self._way(m, cw)
            other: Direction = "ccw" if way == "cw" else "cw"
            raise _Failed(
                f"(k={ki}, k1={k1i}, {way}) gives '{self._name(_int(m, act))}' but its mirror "
                f"(k={mki}, k1={mk1i}, {other}) gives '{self._name(_int(m, mirrored))}', "
                f"expected '{self._name(_int(m, expect))}'",
                {
                    "k": ki,
                    "k1": k1i,
                    "direction": way,
                    "action": self._name(_int(m, act)),
                    "mirror": {"k": mki, "k1": mk1i, "direction": other, "action": self._name(_int(m, mirrored))},
                },
                self._cells(ki, k1i, (way,)) + self._cells(mki, mk1i, (other,)),
            )
        m = _solve(*counter_pairing, enc.delta(k) != -enc.delta(mk))
        if m is not None:
            ki, mki = _int(m, k), _int(m, mk)
            raise _Failed(
                f"the counter is not mirrored: k1={ki} changes it by {_int(m, enc.delta(k))} "
                f"but its mirror k1={mki} by {_int(m, enc.delta(mk))}",
                {"k1": ki, "mirror_k1": mki},
                [str(self.spec.counter.location)],
            )
        inv = self.spec.invalid_action
        if mir.actions[inv] != inv:
            raise _Failed(
                f"the invalid-input action '{inv}' mirrors to '{mir.actions[inv]}'",
                {"action": inv, "mirror": mir.actions[inv]},
                [str(mir.location)],
            )

    def _state_mirror(self) -> dict[int, int] | None:
        """Each state's mirror image, when the mirrored sensor values of every state's values
        fall in one state; None when some do not (or match no state): then the proof pairs
        sensor values itself."""
        mir = self.spec.mirror
        assert mir is not None
        index = {sensor.name: sensor.index for sensor in self.spec.sensors}
        swap = [index[mir.sensors[sensor.name]] for sensor in self.spec.sensors]
        table = self.spec.state_by_flags
        images: dict[int, int] = {}
        for flags, k in table.items():
            mk = table[tuple(flags[i] for i in swap)]
            if k == 0 or mk == 0 or images.setdefault(k, mk) != mk:
                return None
        return images

    def counter_safety(self) -> None:
        enc, k1 = self.enc, self.k1
        fx = enc.counter_var("fx")
        _, overflow = enc.update(fx, k1)
        m = _solve(enc.valid(k1), overflow)
        if m is not None:
            fxi, k1i = _int(m, fx), _int(m, k1)
            c = self.spec.counter
            raise _Failed(
                f"fx={fxi} with k1={k1i} overflows the {c.width_bits}-bit counter "
                f"({'saturation is off' if not c.saturate else 'the guard misses it'}): "
                "it wraps and flips the direction",
                {"fx": fxi, "k1": k1i, "width_bits": c.width_bits},
                [str(c.location)],
            )

    def examples(self) -> list[str]:
        k, k1, cw = self.k, self.k1, self.cw
        term = self.enc.action(k, k1, cw)
        solver = z3.Solver()
        notes: list[str] = []
        for ex in self.spec.examples:
            ways: tuple[Direction, ...] = (ex.direction,) if ex.direction else DIRECTIONS
            clash = None
            for way in ways:
                solver.push()
                solver.add(k == ex.k, k1 == ex.k1, cw == (way == "cw"), term != self.spec.code(ex.action))
                if solver.check() == z3.sat:
                    clash = (way, self._name(_int(solver.model(), term)))
                solver.pop()
                if clash:
                    break
            where = [str(ex.location), *self._cells(ex.k, ex.k1, ways)]
            label = f"{ex.ref} (k={ex.k}, k1={ex.k1}{', ' + ex.direction if ex.direction else ''})"
            if clash and not ex.contradicts:
                raise _Failed(
                    f"{label}: the paper narrates '{ex.action}' but the tables give '{clash[1]}' ({clash[0]}); "
                    "the tables are authoritative",
                    {
                        "ref": ex.ref,
                        "k": ex.k,
                        "k1": ex.k1,
                        "direction": clash[0],
                        "narrated": ex.action,
                        "tables": clash[1],
                    },
                    where,
                )
            if ex.contradicts and not clash:
                raise _Failed(
                    f"{label} is marked contradicts but agrees with the tables; remove the mark",
                    {"ref": ex.ref, "k": ex.k, "k1": ex.k1, "narrated": ex.action},
                    where,
                )
            if clash:
                notes.append(
                    f"{label}: narrated '{ex.action}', tables give '{clash[1]}' — tables win. {ex.contradicts}"
                )
        return notes


def _coverage(checker: Checker) -> None:
    """The declared coverage: a gap is pointed at in the sensing section and at the declaration."""
    spec = checker.spec
    finding = sensing.sectors_gap(spec)
    if finding is not None:
        where = [spec.locations.get("sensing"), spec.sectors_cover_circle]
        raise _Failed(finding.message, finding.counterexample, [str(w) for w in where if w is not None])


def _maps(k: z3.ArithRef, image: z3.ArithRef, images: dict[int, int]) -> z3.BoolRef:
    """k is a state and ``image`` its mirror image."""
    return z3.Or(*[z3.And(k == a, image == b) for a, b in images.items()])


def _sensing_check(find: Callable[[Spec], sensing.Finding | None]) -> Callable[[Checker], None]:
    def run(checker: Checker) -> None:
        finding = find(checker.spec)
        if finding is not None:
            where = checker.spec.locations.get("sensing")
            raise _Failed(finding.message, finding.counterexample, [str(where)] if where else [])
        return None

    return run


Gate = Literal["wellformedness", "tune"]
WELLFORMEDNESS_AND_TUNE: frozenset[Gate] = frozenset({"wellformedness", "tune"})
TUNE: frozenset[Gate] = frozenset({"tune"})


@dataclass(frozen=True)
class CheckDef:
    """One check's whole identity; every other table of checks is derived from CHECKS.

    ``gates``: "wellformedness", a failure makes the spec invalid (exit 2, nothing is
    generated or simulated); "tune", a tune candidate failing it is never simulated."""

    name: str
    title: str
    fix: str  # what the user changes when the check fails
    gates: frozenset[Gate]
    run: Callable[[Checker], list[str] | Found | None]  # notes, findings or nothing
    reads_tables: bool = True
    applies: Callable[[Spec], bool] = lambda _spec: True

    @property
    def wellformedness(self) -> bool:
        return "wellformedness" in self.gates


CHECKS: tuple[CheckDef, ...] = (
    CheckDef(
        "encoding",
        "state predicates partition the sensor space",
        "make the state predicates cover every sensor combination exactly once",
        WELLFORMEDNESS_AND_TUNE,
        Checker.encoding,
    ),
    CheckDef(
        "completeness",
        "every (k, k1, direction) resolves to an action",
        "add the missing tie-break entry",
        WELLFORMEDNESS_AND_TUNE,
        Checker.completeness,
    ),
    CheckDef(
        "disjointness",
        "tie-breaks define exactly the fx cells; no cell twice",
        "blank (~) the tie-break entry, or make the Table 1 cell fx",
        WELLFORMEDNESS_AND_TUNE,
        Checker.disjointness,
    ),
    CheckDef(
        "update_order",
        "updating fx before or after the lookup never changes an action",
        "make every fx cell independent of the counter step that k1 triggers",
        TUNE,
        Checker.update_order,
    ),
    CheckDef(
        "invariants",
        "declared invariants hold for all inputs",
        "change the cell, or the invariant if the rule is intended",
        TUNE,
        Checker.invariants,
    ),
    CheckDef(
        "mirror",
        "swapping left/right and cw/ccw maps the rule base onto itself",
        "make the mirrored cells agree, or drop the mirror declaration",
        TUNE,
        Checker.mirror,
        applies=lambda spec: spec.mirror is not None,
    ),
    CheckDef(
        "counter_safety",
        "the fx update never overflows its declared width",
        "set counter.saturate: true or widen counter.width_bits",
        TUNE,
        Checker.counter_safety,
        reads_tables=False,
    ),
    CheckDef(
        "examples",
        "the paper's narrated examples agree with the tables, except those marked",
        "fix the cell, or mark the example `contradicts:` with the reason",
        frozenset(),  # tune's best.yaml marks the examples its edits contradict
        Checker.examples,
    ),
    CheckDef(
        "sectors_disjoint",
        "no lidar beam counts in two sectors (half-open arcs)",
        "a sector runs counter-clockwise from from_deg to to_deg: move the edges so that each sector ends where "
        "the next begins",
        TUNE,
        _sensing_check(sensing.sectors_overlap),
        reads_tables=False,
    ),
    CheckDef(
        "sectors_cover_circle",
        "every beam direction lies in a sector (when declared)",
        "widen a sector so that each ends where the next begins, or drop the declaration",
        TUNE,
        _coverage,
        reads_tables=False,
        applies=lambda spec: spec.sectors_cover_circle is not None,
    ),
    CheckDef(
        "blind_sector_blocked",
        "a sector with no valid beam reads blocked",
        "declare sensing.beams.empty_sector: blocked",
        TUNE,
        _sensing_check(sensing.blind_sector_not_blocked),
        reads_tables=False,
    ),
    CheckDef(
        "guard_stops_at_contact",
        "with the guard, no forward command while a valid return lies ahead within radius + margin",
        "no safety block can make the guard's width fall short of radius + margin (it adds the arc's bend to "
        "them): this is a generator defect — report it to wallspec with this line's numbers",
        TUNE,
        lambda checker: _guard(checker.spec),
        reads_tables=False,
        applies=lambda spec: spec.safety.guard,
    ),
    CheckDef(
        "motion_distances",
        "the follow distance keeps the clearance, the law steers at it, and following keeps the other wall clear",
        "keep motion.follow_distance_m at least radius + margin, engage_below_m above it and centre_below_m at "
        "least follow_distance_m + radius + margin",
        TUNE,
        lambda checker: _motion_distances(checker.spec),
        reads_tables=False,
        applies=lambda spec: spec.motion is not None,
    ),
    CheckDef(
        "no_opposite_turn_cycles",
        "no two cells k -> k' -> k turn opposite ways (findings; fails only when declared)",
        "make one cell of each pair go forward or turn the same way, or drop the declaration",
        TUNE,
        lambda checker: _dithering(checker),
    ),
)


def names_in(gate: Gate) -> frozenset[str]:
    """The checks of one gate, by name."""
    return frozenset(c.name for c in CHECKS if gate in c.gates)


def fix_of(name: str) -> str:
    return next(c.fix for c in CHECKS if c.name == name)


WELL_FORMEDNESS = names_in("wellformedness")  # a spec failing these is invalid
TUNE_GATE = names_in("tune")  # a tune candidate failing these is never simulated


def _guard(spec: Spec) -> list[str]:
    g = semantics.guard(spec)
    assert g is not None  # the check applies only with the guard on
    where = [str(spec.safety.location) if spec.safety.location else f"{spec.path}:1:1"]  # 1:1: no safety block
    numbers = (f"the guard's width is {g.width_mm} mm against radius + margin {g.radius_mm + g.margin_mm} mm "
               f"({g.radius_mm} + {g.margin_mm}, bend {g.bend_mm})")
    found = guard.contact_counterexample(spec)
    if found is not None:
        raise _Failed(f"a forward command survives a return within radius + margin: {numbers}", found, where)
    found = guard.passthrough_counterexample(spec)
    if found is not None:
        raise _Failed(f"the guard turns a command into motion or speeds it up: {numbers}", found, where)
    return [
        f"swept area: ahead within {g.width_mm} mm (radius {g.radius_mm} + margin {g.margin_mm} + arc bend"
        f" {g.bend_mm}) of {g.lookahead_mm} mm along the heading; stops, turns and reverse pass unchanged"
    ]


def _motion_distances(spec: Spec) -> None:
    values = parameters.values(spec)
    clearance = parameters.clearance_mm(spec.safety)
    broken = parameters.broken_spacing(values, clearance)
    if broken is None:
        return
    assert spec.motion is not None  # the check applies only with a motion block
    where = [spec.motion.location]
    if broken.clearances and spec.safety.location is not None:  # the clearance is written there
        where.append(spec.safety.location)
    raise _Failed(
        broken.describe(values, clearance),
        {
            "parameter": broken.upper,
            "value_m": values[broken.upper],
            "below": broken.lower,
            "clearance_mm": clearance,
            "short_mm": broken.shortfall_mm(values, clearance),
        },
        [str(w) for w in where],
    )


def _dithering(checker: Checker) -> Found:
    from .dithering import no_opposite_turn_cycles  # its own module, which imports this one

    return no_opposite_turn_cycles(checker)


def run_checks(
    spec: Spec, only: set[str] | None = None, edited: frozenset[tuple[int, int, Direction]] = frozenset()
) -> list[CheckResult]:
    """Run every check (or those named) on a loaded spec; ``edited`` cells come first in messages."""
    checker = Checker(spec, edited)
    results: list[CheckResult] = []
    for c in CHECKS:
        if (only is not None and c.name not in only) or not c.applies(spec):
            continue
        start = time.perf_counter()
        result = CheckResult(c.name, c.title, "proved", c.wellformedness)
        if c.reads_tables and not c.wellformedness and any(r.wellformedness and not r.passed for r in results):
            result.status, result.skipped = "error", True
            result.message = "not checked: the tables are not well-formed (see the failed checks above)"
            results.append(result)
            continue
        try:
            outcome = c.run(checker)
            result.message = "proved"
            if isinstance(outcome, Found):
                result.findings = outcome.items
                if outcome.items:
                    result.status, result.message = "findings", outcome.summary
            else:
                result.notes = outcome or []
        except _Failed as f:
            result.status, result.message = "failed", str(f)
            result.counterexample, result.location = f.counterexample, f.location
        except (z3.Z3Exception, RuntimeError, KeyError, ValueError) as e:
            result.status, result.message = "error", f"{type(e).__name__}: {e}"
        result.seconds = time.perf_counter() - start
        results.append(result)
    return results

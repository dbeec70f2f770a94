#!/usr/bin/env python3
"""Derive spec/five_sector.yaml from the paper spec (spec/wall_following.yaml).

The paper's three sectors become five: its left sector [25, 180) is split at SPLIT_DEG into
front_left [25, 70) and left [70, 180), its right sector [-180, -25) into right [-180, -70)
and front_right [-70, -25). Each of the 2^5 = 32 sensor combinations is a state, and each
maps to a paper state P(s) by left3 = front_left OR left, right3 = front_right OR right,
front3 = front. Every table cell (k, k1) is the paper cell (P(k), P(k1)), the counter counts
every state that maps to a counting paper state, and everything else is copied, so the
derived spec decides exactly as the paper spec on the union of its sectors: a starting
point for `wallspec tune` to use the finer sectors.

Usage: scripts/derive_sectors.py [--check] [PAPER_SPEC] [OUT]
--check exits 1 (and writes nothing) when OUT differs from what would be written.
"""

from __future__ import annotations

import argparse
import json
import sys
import textwrap
from collections.abc import Iterable
from dataclasses import dataclass
from itertools import product
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from wallspec.spec import Spec, load  # noqa: E402
from wallspec.spec.model import DIRECTIONS  # noqa: E402

PAPER = Path("spec/wall_following.yaml")
OUT = Path("spec/five_sector.yaml")
SPLIT_DEG = 70  # where each paper side sector is cut: the part nearer the heading is front_left / front_right
# The paper's sensor -> the five sensors whose union it is, in the order the new sensors are declared.
SPLIT = {"front": ("front",), "left": ("front_left", "left"), "right": ("right", "front_right")}
SENSOR_ORDER = ("front", "front_left", "left", "right", "front_right")
TAG = {"front_left": "fl", "left": "l", "right": "r", "front_right": "fr"}  # state-name suffixes
MIRROR = {"front": "front", "front_left": "front_right", "left": "right", "right": "left", "front_right": "front_left"}
# The variants of a blocked paper side, the representative (used for the examples) first:
# the side sector alone, then the front part alone, then both.
BLOCKED_SIDE = {
    "left": ((False, True), (True, False), (True, True)),  # (front_left, left)
    "right": ((True, False), (False, True), (True, True)),  # (right, front_right)
}


@dataclass(frozen=True)
class State5:
    id: int
    name: str
    flags: dict[str, bool]  # the five sensors
    paper: int  # P(s)


def _num(x: float) -> str:
    return str(int(x)) if float(x).is_integer() else repr(float(x))


def _sensors(paper: Spec) -> list[tuple[str, float, float]]:
    by_name = {s.name: s for s in paper.sensors}
    if set(by_name) != set(SPLIT):
        raise SystemExit(f"expected the paper's sensors {sorted(SPLIT)}, got {sorted(by_name)}")
    front, left, right = by_name["front"], by_name["left"], by_name["right"]
    if not (left.from_deg < SPLIT_DEG < left.to_deg and right.from_deg < -SPLIT_DEG < right.to_deg):
        raise SystemExit(f"the split at +-{SPLIT_DEG} deg does not fall inside the paper's side sectors")
    arcs = {
        "front": (front.from_deg, front.to_deg),
        "front_left": (left.from_deg, SPLIT_DEG),
        "left": (SPLIT_DEG, left.to_deg),
        "right": (right.from_deg, -SPLIT_DEG),
        "front_right": (-SPLIT_DEG, right.to_deg),
    }
    return [(name, *arcs[name]) for name in SENSOR_ORDER]


def _states(paper: Spec) -> list[State5]:
    """The 32 states grouped by paper state, in the paper's order."""
    states: list[State5] = []
    for st in paper.states:
        if len(st.cubes) != 1 or {s for s, _ in st.cubes[0]} != set(SPLIT):
            raise SystemExit(f"paper state {st.id} '{st.name}' is not one conjunction over all three sensors")
        when = dict(st.cubes[0])
        choices: list[Iterable[tuple[tuple[str, bool], ...]]] = []
        for sensor, parts in SPLIT.items():
            if len(parts) == 1:
                choices.append([((parts[0], when[sensor]),)])
            elif when[sensor]:
                choices.append([tuple(zip(parts, v, strict=True)) for v in BLOCKED_SIDE[sensor]])
            else:
                choices.append([tuple((p, False) for p in parts)])
        for combo in product(*choices):
            flags = {name: value for part in combo for name, value in part}
            tags = [TAG[s] for s in ("front_left", "left", "front_right", "right") if flags[s]]
            name = "_".join([st.name, *tags]) if when["left"] or when["right"] else st.name
            states.append(State5(len(states) + 1, name, {s: flags[s] for s in SENSOR_ORDER}, st.id))
    assert len(states) == 2 ** len(SENSOR_ORDER), len(states)
    assert len({tuple(s.flags.values()) for s in states}) == len(states)
    return states


def _conjunction(paper_when: Iterable[tuple[str, bool]]) -> dict[str, bool]:
    """A paper conjunction over the five sensors: a clear paper side is all its parts clear."""
    out: dict[str, bool] = {}
    for sensor, value in paper_when:
        parts = SPLIT[sensor]
        if value and len(parts) > 1:
            raise SystemExit(f"'{sensor}: true' is a disjunction of {parts}: not a conjunction; extend the generator")
        out.update((p, value) for p in parts)
    return out


def _flow(d: dict[str, bool] | dict[str, str]) -> str:
    return "{" + ", ".join(f"{k}: {str(v).lower() if isinstance(v, bool) else v}" for k, v in d.items()) + "}"


def _row(cells: list[str | None], width: int) -> str:
    return "[" + ", ".join(("~" if c is None else c).ljust(width) for c in cells).rstrip() + "]"


def render(paper: Spec, paper_path: str = str(PAPER)) -> str:
    sensors = _sensors(paper)
    states = _states(paper)
    by_paper: dict[int, list[State5]] = {}
    for s in states:
        by_paper.setdefault(s.paper, []).append(s)
    rep = {p: ss[0] for p, ss in by_paper.items()}  # the representative 5-state of each paper state
    ids = [s.id for s in states]
    width = max(len(a.name) for a in paper.actions) + 1
    L: list[str] = []
    add = L.append

    add("# yaml-language-server: $schema=schema.json")
    add("#")
    add(f"# GENERATED by scripts/derive_sectors.py from {paper_path}: do not edit by hand; rerun")
    add("# `python scripts/derive_sectors.py` (tests/test_five_sector.py fails when this file is stale).")
    add("#")
    about = (
        "The paper's rule base (Jiang et al. 2020) on five lidar sectors instead of three. Its left sector "
        f"is split at {SPLIT_DEG} deg into front_left and left, its right sector at -{SPLIT_DEG} deg into "
        "front_right and right. Every combination of the five booleans is a state s, and s maps to the "
        "paper state P(s) given by front3 = front, left3 = front_left OR left, right3 = front_right OR right. "
        "Table 1 cell (k, k1) here is the paper's Table 1 cell (P(k), P(k1)), and likewise Tables 2 and 3; "
        "each state's comment names P(s), each row's P(k), the comment above `columns` lists P(k1) per "
        "column. The counter counts every state that maps to a counting paper state. Sensing threshold, "
        "beam policy, actions, invalid input, initial values and invariants are the paper spec's, and "
        "each followed side is the union of its paper sector's parts (motion.sides.*.also), so on any "
        "scan this spec perceives, decides and steers exactly as the paper spec: a starting point from "
        "which `wallspec tune` can use the finer sectors. State names are the paper state's name, "
        "suffixed for a blocked side by the sectors that see it: fl = front_left, l = left, "
        "fr = front_right, r = right (e.g. left_wall_fl: the paper's left_wall, seen only in front_left). "
        "The paper's narrated examples are kept, each on the representative states of its paper (k, k1) "
        "(a blocked side seen in its side sector alone)."
    )
    for line in textwrap.wrap(about, 96):
        add(f"# {line}")
    add("")

    add("meta:")
    add(f"  name: {paper.name}5")
    add(f"  c_prefix: {paper.c_prefix}5")
    add(f"  title: {paper.title} (five sectors)")
    add("  source: >-")
    for line in textwrap.wrap(paper.source, 96):
        add(f"    {line}")
    add(f"    Derived from {paper_path} by scripts/derive_sectors.py.")
    add("")

    add("# Half-open arcs [from, to) in degrees counter-clockwise from the heading; from > to wraps")
    add("# through 180. The paper spec's left [25, 180) = front_left + left, right [-180, -25) = right +")
    add("# front_right; the five cover the circle and never overlap.")
    add("sensing:")
    add(f"  threshold_m: {_num(paper.threshold_m)}")
    add("  sensors:")
    for name, lo, hi in sensors:
        add(f"    - {{name: {name}, from_deg: {_num(lo)}, to_deg: {_num(hi)}}}")
    add("  beams:")
    add("    no_return: clear")
    add("    invalid: ignore")
    add(f"    empty_sector: {'blocked' if paper.beams.empty_sector_blocked else 'clear'}")
    add("")

    add("# Each state s; the comment is its paper state P(s).")
    add("states:")
    sw = max(len(s.name) for s in states)
    for s in states:
        p = paper.state(s.paper)
        add(f"  {s.id}: {{name: {s.name + ',':<{sw + 1}} when: {_flow(s.flags)}}}  # P = {p.id} {p.name}")
    add("")

    add("actions:")
    for act in paper.actions:
        add(f"  {act.name}: {{code: {act.code}, v_mps: {_num(act.v_mps)}, omega_radps: {_num(act.omega_radps)}}}")
    add("")

    add("# Table 1: rows k, columns k1; cell (k, k1) is the paper's cell (P(k), P(k1)).")
    add("table:")
    add(f"  # P(k1): {', '.join(str(s.paper) for s in states)}")
    add(f"  columns: [{', '.join(map(str, ids))}]")
    add("  rows:")
    for s in states:
        row = [paper.table[(s.paper, t.paper)].value for t in states]
        add(f"    {s.id}: {_row(list(row), width)}  # P(k) = {s.paper}")
    add("")

    add("# Tables 2 and 3: cell (k, k1) is the paper's tie-break (P(k), P(k1)); `~` where Table 1 decides.")
    add("tiebreak:")
    for way in DIRECTIONS:
        cells = paper.tiebreak[way]
        paper_cols = sorted({k1 for (_, k1) in cells})
        paper_rows = sorted({k for (k, _) in cells})
        cols = [s for s in states if s.paper in paper_cols]
        add(f"  {way}:")
        add(f"    # P(k1): {', '.join(str(s.paper) for s in cols)}")
        add(f"    columns: [{', '.join(str(s.id) for s in cols)}]")
        add("    rows:")
        for s in states:
            if s.paper in paper_rows:
                tb: list[str | None] = [
                    tc.value if (tc := cells.get((s.paper, t.paper))) is not None else None for t in cols
                ]
                add(f"      {s.id}: {_row(tb, width)}  # P(k) = {s.paper}")
    add("")

    c = paper.counter
    inc = [s.id for s in states if s.paper in c.increment_when_k1]
    dec = [s.id for s in states if s.paper in c.decrement_when_k1]
    paper_inc = ", ".join(map(str, sorted(c.increment_when_k1)))
    paper_dec = ", ".join(map(str, sorted(c.decrement_when_k1)))
    add(f"# The paper counts +1 when k1 is in [{paper_inc}] and -1 when k1 is in [{paper_dec}];")
    add("# here for every state that maps to one of those.")
    add("counter:")
    add(f"  width_bits: {c.width_bits}")
    add(f"  saturate: {str(c.saturate).lower()}")
    add(f"  increment_when_k1: [{', '.join(map(str, inc))}]")
    add(f"  decrement_when_k1: [{', '.join(map(str, dec))}]")
    add(f"  clockwise_when_at_least: {c.clockwise_when_at_least}")
    add("")

    initial = by_paper[paper.initial_k1]
    if len(initial) != 1:
        raise SystemExit(f"paper initial k1 = {paper.initial_k1} maps to {len(initial)} states; pick one")
    add("initial:")
    add(f"  k1: {initial[0].id}")
    add(f"  fx: {paper.initial_fx}")
    add("")
    add("invalid_input:")
    add(f"  action: {paper.invalid_action}")
    add(f"  history: {paper.invalid_history}")
    add("")

    m = paper.motion
    if m is not None:
        add("# The paper spec's motion law, unchanged: each side is the union of its paper sector's parts.")
        add("motion:")
        add(f"  follow_action: {m.follow_action}")
        add(f"  follow_distance_m: {_num(m.follow_distance_m)}")
        add(f"  engage_below_m: {_num(m.engage_below_m)}")
        add(f"  centre_below_m: {_num(m.centre_below_m)}")
        add(f"  gain_distance: {_num(m.gain_distance)}")
        add(f"  gain_bearing: {_num(m.gain_bearing)}")
        add(f"  omega_max_radps: {_num(m.omega_max_radps)}")
        add("  sides:  # the followed wall is sought in the union of the paper side's parts, as before")
        for way in DIRECTIONS:
            side = m.sides[way]
            parts = [p for s in side.sensors for p in SPLIT[s]]
            name = side.sensor if side.sensor in parts else parts[0]  # keeps the percept's field names
            also = [p for p in parts if p != name]
            add(f"    {way}: {{sensor: {name}, also: [{', '.join(also)}], bearing_deg: {_num(side.bearing_deg)}}}")
        add("")

    add("properties:")
    add("  invariants:")
    for inv in paper.invariants:
        add(f"    - name: {inv.name}")
        add(f"      doc: {json.dumps(inv.doc, ensure_ascii=False)}")
        add(f"      when: {_flow(_conjunction(inv.when))}")
        if inv.unless is not None:
            add(f"      unless: {_flow(_conjunction(inv.unless))}")
        add(f"      forbid: [{', '.join(sorted(inv.forbid))}]")
    if paper.mirror is not None:
        if paper.mirror.sensors != {"front": "front", "left": "right", "right": "left"}:
            raise SystemExit("the paper's mirror is not left <-> right; extend the generator")
        add("  mirror:")
        add(f"    sensors: {_flow(MIRROR)}")
        add(f"    actions: {_flow(paper.mirror.actions)}")
    if paper.no_opposite_turn_cycles is not None:
        add("  no_opposite_turn_cycles: true")
    add("")

    if paper.examples:
        add("# The paper's narrated decisions, each on the representative states of its paper (k, k1).")
        add("examples:")
        for ex in paper.examples:
            ref = f"{ex.ref} (paper k={ex.k}, k1={ex.k1})"
            fields = [f"ref: {json.dumps(ref, ensure_ascii=False)}", f"k: {rep[ex.k].id}", f"k1: {rep[ex.k1].id}"]
            if ex.direction is not None:
                fields.append(f"direction: {ex.direction}")
            fields.append(f"action: {ex.action}")
            if ex.contradicts is None:
                add(f"  - {{{', '.join(fields)}}}")
            else:
                add(f"  - {fields[0]}")
                for f in fields[1:]:
                    add(f"    {f}")
                add("    contradicts: >-")
                add(f"      In the paper: {' '.join(ex.contradicts.split())}")
    return "\n".join(L) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("paper", nargs="?", default=str(PAPER))
    ap.add_argument("out", nargs="?", default=str(OUT))
    ap.add_argument("--check", action="store_true", help="exit 1 if OUT is not what would be written")
    args = ap.parse_args(argv)
    text = render(load(args.paper), args.paper)
    out = Path(args.out)
    if args.check:
        if not out.exists() or out.read_text() != text:
            print(f"{out} is stale: rerun scripts/derive_sectors.py", file=sys.stderr)
            return 1
        return 0
    out.write_text(text)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

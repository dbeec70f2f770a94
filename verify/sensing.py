"""Checks of the sensing declaration: the sectors do not overlap and, when the spec declares
it, cover the whole circle (z3 proofs over the integer half-open arcs the generated perception
uses), and the invalid-beam policy gives
"blocked" for a sector with no valid beam (an exhaustive test of the reference perception,
which every target matches through the conformance vectors)."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from itertools import combinations, product
from typing import Any

import z3

from wallspec.spec import semantics
from wallspec.spec.model import Spec

# Scans of the exhaustive test: every beam count up to this, each beam every code below.
MAX_BEAMS = 3


@dataclass(frozen=True)
class Finding:
    message: str
    counterexample: dict[str, Any]


def _in_arc(a: z3.ArithRef, start: int, span: int) -> z3.BoolRef:
    """semantics.in_arc, as a z3 term."""
    rel = a - start
    return z3.If(rel < 0, rel + semantics.FULL_TURN_MDEG, rel) < span


def sectors_overlap(spec: Spec) -> Finding | None:
    """A beam angle that two declared sectors share, or None (proved: no beam counts twice)."""
    a = z3.Int("angle_mdeg")
    for s1, s2 in combinations(spec.sensors, 2):
        solver = z3.Solver()
        solver.add(a >= -semantics.HALF_TURN_MDEG, a < semantics.HALF_TURN_MDEG)
        solver.add(_in_arc(a, *semantics.sensor_arc(s1)), _in_arc(a, *semantics.sensor_arc(s2)))
        if solver.check() == z3.sat:
            angle = solver.model()[a].as_long()
            return Finding(
                f"sectors '{s1.name}' and '{s2.name}' overlap: a beam at {angle / 1000:g} deg counts in both",
                {"sectors": [s1.name, s2.name], "angle_mdeg": angle},
            )
    return None


def sectors_gap(spec: Spec) -> Finding | None:
    """A beam angle that no declared sector holds, or None (proved: the sectors cover the circle)."""
    a = z3.Int("angle_mdeg")
    solver = z3.Solver()
    solver.add(a >= -semantics.HALF_TURN_MDEG, a < semantics.HALF_TURN_MDEG)
    solver.add(*[z3.Not(_in_arc(a, *semantics.sensor_arc(s))) for s in spec.sensors])
    if solver.check() != z3.sat:
        return None
    angle = solver.model()[a].as_long()
    return Finding(
        f"no sector holds a beam at {angle / 1000:g} deg: the sectors leave a gap there",
        {"angle_mdeg": angle},
    )


def _scans(spec: Spec) -> Iterator[tuple[list[int], int, int]]:
    """Every scan of up to MAX_BEAMS beams, each beam invalid, near, at the threshold, far or
    without a return, on beam layouts that put beams on and next to every sector edge."""
    threshold = min(semantics.milli(spec.threshold_m), semantics.RANGE_NONE)
    codes = [semantics.RANGE_INVALID, 1, threshold - 1, threshold, semantics.RANGE_NONE]
    edges = {start + d for s in spec.sensors for start in [semantics.sensor_arc(s)[0]] for d in (-1, 0)}
    edges |= {semantics.wrap_mdeg(sum(semantics.sensor_arc(s)) + d) for s in spec.sensors for d in (-1, 0)}
    yield [], 0, 1000
    for n in range(1, MAX_BEAMS + 1):
        for angle_min in sorted(edges):
            for increment in (1, semantics.FULL_TURN_MDEG // n):
                for ranges in product(codes, repeat=n):
                    yield list(ranges), angle_min, increment


def blind_sector_not_blocked(spec: Spec) -> Finding | None:
    """A scan in which a sector has no valid beam but is not flagged blocked, or None."""
    arcs = [semantics.sensor_arc(s) for s in spec.sensors]
    for ranges, angle_min, increment in _scans(spec):
        percept = semantics.perceive(spec, ranges, angle_min, increment)
        for j, sensor in enumerate(spec.sensors):
            valid = any(
                r != semantics.RANGE_INVALID
                and semantics.in_arc(semantics.wrap_mdeg(angle_min + i * increment), *arcs[j])
                for i, r in enumerate(ranges)
            )
            if not valid and not percept.flags[j]:
                return Finding(
                    f"sector '{sensor.name}' has no valid beam but reads clear",
                    {
                        "sector": sensor.name,
                        "ranges_mm": ranges,
                        "angle_min_mdeg": angle_min,
                        "angle_increment_mdeg": increment,
                    },
                )
    return None

"""The guard's property, proved with z3 over the integers every target computes with: no
forward command while a valid return lies ahead within radius + margin of the centre.

The proof follows spec/semantics.py: a beam's clearance (``beam_clearance``), the scan's
clearance as their minimum capped at the lookahead (``clearance``), and the command's
scaling (``guarded_v``). The sine table and the integer square root enter as unconstrained
values in their ranges, so the proof does not lean on their entries."""

from __future__ import annotations

from typing import Any

import z3

from wallspec.spec import semantics
from wallspec.spec.model import Spec

INT16_MIN, INT16_MAX = semantics.INT16_MIN, semantics.INT16_MAX


def beam_clearance(g: semantics.Guard, r: z3.ArithRef) -> tuple[z3.ArithRef, z3.BoolRef]:
    """semantics.beam_clearance for a valid return ahead (bearing within ±90°) inside the
    reach: a z3 term and what defines it (sin_lateral, sin_ahead and isqrt: the sines of the
    bearing and of its complement in Q14, and the integer root the semantics takes)."""
    sin_y, sin_x, root = z3.Ints("sin_lateral sin_ahead isqrt")
    w = g.width_mm
    y = z3.Int("y")
    x = z3.Int("x")
    bounds = z3.And(
        sin_y >= 0,
        sin_y <= 1 << semantics.SIN_Q,
        sin_x >= 0,
        sin_x <= 1 << semantics.SIN_Q,
        root >= 0,
        y == (r * sin_y) / (1 << semantics.SIN_Q),
        x == (r * sin_x) / (1 << semantics.SIN_Q),
    )
    gap = x - root
    beside = y >= w
    value = z3.If(
        r < w, 0, z3.If(beside, g.lookahead_mm, z3.If(gap <= 0, 0, z3.If(gap < g.lookahead_mm, gap, g.lookahead_mm)))
    )
    clear = z3.Int("beam_clearance")
    return clear, z3.And(bounds, clear == value)


def contact_counterexample(spec: Spec) -> dict[str, Any] | None:
    """A return, command and clearance where a forward command survives contact, or None (proved)."""
    g = semantics.guard(spec)
    if g is None:
        return None
    r, a, v, other, clear = z3.Ints("range_mm bearing_mdeg v_mmps other_beams_min clear_mm")
    beam, defined = beam_clearance(g, r)
    contact = z3.And(
        r != semantics.RANGE_INVALID,
        r != semantics.RANGE_NONE,
        r >= 1,
        r < g.radius_mm + g.margin_mm,
        a >= -semantics.QUARTER_TURN_MDEG,
        a <= semantics.QUARTER_TURN_MDEG,
    )
    counted = r < g.reach_mm  # farther returns lie outside the swept area: perception skips them
    nearest = z3.If(z3.And(counted, beam < other), beam, other)
    scan = z3.And(
        other >= 0,  # the clearance of every other beam of the scan, whatever they read
        clear == z3.If(nearest < g.lookahead_mm, nearest, g.lookahead_mm),
    )
    capped = z3.If(clear < g.lookahead_mm, clear, g.lookahead_mm)
    guarded = z3.If(v <= 0, v, (v * capped) / g.lookahead_mm)
    solver = z3.Solver()
    solver.set("timeout", 60_000)
    solver.add(defined, contact, scan, v >= INT16_MIN, v <= INT16_MAX, guarded > 0)
    result = solver.check()
    if result == z3.unsat:
        return None
    if result != z3.sat:
        raise RuntimeError(f"z3 returned {result} on the guard's property")
    m = solver.model()
    return {
        "range_mm": m.eval(r).as_long(),
        "bearing_mdeg": m.eval(a).as_long(),
        "v_mmps": m.eval(v).as_long(),
        "guarded_v_mmps": m.eval(guarded).as_long(),
    }


def passthrough_counterexample(spec: Spec) -> dict[str, Any] | None:
    """A command the guard turns into motion or speeds up (it may only slow forward), or None."""
    g = semantics.guard(spec)
    if g is None:
        return None
    v, clear = z3.Ints("v_mmps clear_mm")
    capped = z3.If(clear < g.lookahead_mm, clear, g.lookahead_mm)
    guarded = z3.If(v <= 0, v, (v * capped) / g.lookahead_mm)
    solver = z3.Solver()
    solver.add(v >= INT16_MIN, v <= INT16_MAX, clear >= 0, clear <= semantics.RANGE_NONE)
    solver.add(z3.Or(z3.And(v <= 0, guarded != v), z3.And(v > 0, z3.Or(guarded < 0, guarded > v))))
    if solver.check() == z3.unsat:
        return None
    m = solver.model()
    return {"v_mmps": m.eval(v).as_long(), "clear_mm": m.eval(clear).as_long(), "guarded": m.eval(guarded).as_long()}

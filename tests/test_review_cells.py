"""Firing counts of one real run: every scan is one cell, the direction is the counter's."""

from __future__ import annotations

from collections import Counter

from wallspec.review.cells import Cell, fired, lcov
from wallspec.sim.controllers import controller, robot_from_spec
from wallspec.sim.run import simulate
from wallspec.sim.world import builtin_world
from wallspec.spec import Spec
from wallspec.spec.model import Direction
from wallspec.spec.semantics import resolve


def test_every_scan_fires_exactly_one_cell(paper: Spec) -> None:
    r = simulate(builtin_world("corners"), robot_from_spec(paper), controller("reference", paper), impl="reference",
                 seed=0, max_time_s=60)  # fmt: skip
    counts = fired(r, paper)
    assert sum(counts.values()) == r.scans
    cw = int((r.fx >= paper.counter.clockwise_when_at_least).sum())
    assert sum(n for (_, _, way), n in counts.items() if way == "cw") == cw
    codes = {a.name: a.code for a in paper.actions}
    for i in range(r.scans):  # the cell a scan counts for gives the action the controller took
        way: Direction = "cw" if r.fx[i] >= paper.counter.clockwise_when_at_least else "ccw"
        k1 = paper.initial_k1 if i == 0 else int(r.k1[i])
        assert codes[resolve(paper, int(r.k[i]), k1, way)] == r.action[i]


def test_lcov_sums_each_row(paper: Spec) -> None:
    counts: Counter[Cell] = Counter({(2, 2, "cw"): 5, (2, 5, "ccw"): 3, (1, 3, "cw"): 7})  # (1, 3) is fx
    text = lcov(paper, counts, "spec/wall_following.yaml", "t")
    da = {int(a): int(b) for a, b in (line[3:].split(",") for line in text.splitlines() if line.startswith("DA:"))}
    assert da[paper.table_rows[2].line] == 8
    assert da[paper.table_rows[1].line] == 7
    assert da[paper.tiebreak["cw"][(1, 3)].location.line] == 7
    assert f"BRDA:{paper.table_rows[2].line},0,{(5 - 1) * 2 + 1},3" in text.splitlines()

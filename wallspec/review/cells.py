"""Which Table 1 cells fired: per-cell firing counts of runs, the rule grid a review shows,
and the same coverage as LCOV against the spec's own lines.

A cell is (k, k1, direction): the state, the previous state and the way the counter pointed
(cw when f_x >= the spec's threshold) at the scan where the controller decided.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable
from typing import Any

import numpy as np

from wallspec.sim.run import RunResult
from wallspec.spec.model import DIRECTIONS, FX, Direction, Spec
from wallspec.spec.semantics import resolve

Cell = tuple[int, int, Direction]
ACTION_COLOURS = {"forward": "#4caf50", "right": "#2196f3", "left": "#ff9800", "stop": "#9e9e9e"}
OTHER_COLOURS = ("#9c27b0", "#795548", "#e91e63", "#00bcd4")


def fired(result: RunResult, spec: Spec) -> Counter[Cell]:
    """How often each cell decided in one run."""
    cw = result.fx >= spec.counter.clockwise_when_at_least
    previous = result.k1.copy()
    previous[:1] = spec.initial_k1  # the simulator logs 1 before the first scan; the controller starts here
    counts: Counter[Cell] = Counter()
    for way in DIRECTIONS:
        mask = cw if way == "cw" else ~cw
        pairs = np.stack([result.k[mask], previous[mask]], axis=1)
        if len(pairs):
            keys, n = np.unique(pairs, axis=0, return_counts=True)
            for (k, k1), c in zip(keys.tolist(), n.tolist(), strict=True):
                counts[(int(k), int(k1), way)] += int(c)
    return counts


def as_rows(counts: Counter[Cell]) -> list[list[Any]]:
    """JSON- and pickle-friendly form: [[k, k1, direction, count], ...] in cell order."""
    return [[k, k1, way, n] for (k, k1, way), n in sorted(counts.items())]


def from_rows(rows: Iterable[list[Any]]) -> Counter[Cell]:
    return Counter({(int(k), int(k1), way): int(n) for k, k1, way, n in rows})


def colours(*specs: Spec) -> dict[str, str]:
    names = [a.name for s in specs for a in s.actions]
    extra = iter(OTHER_COLOURS * 4)
    return {n: ACTION_COLOURS.get(n) or next(extra) for n in dict.fromkeys(names)}


def grid(
    old: Spec, new: Spec, old_counts: Counter[Cell], new_counts: Counter[Cell], changed: set[Cell]
) -> dict[str, Any]:
    """Table 1 resolved for cw and ccw: per cell NEW's action, OLD's, whether the edit changed
    it, and its firing count in OLD's and NEW's runs."""
    ids = list(new.state_ids)
    palette = colours(old, new)
    tables = {}
    for way in DIRECTIONS:
        rows = []
        for k in ids:
            row = []
            for k1 in ids:
                action = resolve(new, k, k1, way)
                cell = (k, k1, way)
                row.append(
                    {
                        "k": k,
                        "k1": k1,
                        "action": action,
                        "old_action": resolve(old, k, k1, way) if k in old.state_ids and k1 in old.state_ids else None,
                        "fx": new.table[(k, k1)].value == FX,
                        "changed": cell in changed,
                        "old_count": old_counts.get(cell, 0),
                        "new_count": new_counts.get(cell, 0),
                        "colour": palette[action],
                    }
                )
            rows.append({"k": k, "name": new.state(k).name, "cells": row})
        tables[way] = rows
    return {"columns": ids, "directions": tables, "colours": palette}


def lcov(spec: Spec, counts: Counter[Cell], source: str, test_name: str) -> str:
    """One LCOV record for the spec file: every Table 1 row line counts the firings of its
    cells (DA), with one branch per cell (BRDA: block 0, branch (k1 - 1) * 2 + 0 for cw and
    + 1 for ccw); every Tables 2/3 row line counts its fx cells' firings in that direction."""
    lines: Counter[int] = Counter()
    branches: list[tuple[int, int, int]] = []
    for k, where in spec.table_rows.items():
        lines[where.line] += 0
        for k1 in spec.state_ids:
            for i, way in enumerate(DIRECTIONS):
                n = counts.get((k, k1, way), 0)
                lines[where.line] += n
                branches.append((where.line, (k1 - 1) * 2 + i, n))
                if spec.table[(k, k1)].value == FX and (entry := spec.tiebreak[way].get((k, k1))):
                    lines[entry.location.line] += n
    for way in DIRECTIONS:
        for where in spec.tiebreak_rows[way].values():
            lines[where.line] += 0
    out = [f"TN:{test_name}", f"SF:{source}"]
    out += [f"BRDA:{line},0,{branch},{n}" for line, branch, n in branches]
    out += [f"BRF:{len(branches)}", f"BRH:{sum(n > 0 for *_, n in branches)}"]
    out += [f"DA:{line},{n}" for line, n in sorted(lines.items())]
    out += [f"LF:{len(lines)}", f"LH:{sum(n > 0 for n in lines.values())}", "end_of_record"]
    return "\n".join(out) + "\n"

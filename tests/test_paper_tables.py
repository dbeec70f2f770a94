"""The spec reproduces the paper's Tables 1-3 cell for cell.

The expected tables below are typed in independently from the paper's text
(Acta Automatica Sinica 2020, 46(6), Tables 1-3), not derived from the spec.
"""

from __future__ import annotations

import json

from tests.conftest import run_cli
from wallspec.spec import Spec
from wallspec.spec.model import DIRECTIONS

# Table 1, rows k = 1..8, columns k1 = 1..8 (前进 F, 右转 R, 左转 L, f_x 决定 X).
TABLE_1 = """
F L X R L R X X
F F F R F R X X
X L X R L R X X
F L F F L F X X
R R R R R R R R
L L L L L L L L
F F F F F F F F
X R X L R L X X
"""
# Tables 2 (clockwise) and 3 (counter-clockwise): columns k1 = 1, 3, 7, 8; '-' blank.
TABLE_2 = {1: "- L L L", 2: "- - F F", 3: "R R L L", 4: "- - L L", 8: "R R R R"}
TABLE_3 = {1: "- R R R", 2: "- - R R", 3: "L L R R", 4: "- - F F", 8: "L L L L"}
NAMES = {"F": "forward", "R": "right", "L": "left"}
CODES = {"forward": 0, "right": -1, "left": -2}


def paper_action(k: int, k1: int, direction: str) -> str:
    cell = TABLE_1.split()[(k - 1) * 8 + (k1 - 1)]
    if cell != "X":
        return NAMES[cell]
    table = TABLE_2 if direction == "cw" else TABLE_3
    return NAMES[table[k].split()[[1, 3, 7, 8].index(k1)]]


def test_table_json_reproduces_tables_1_to_3() -> None:
    result = run_cli("table", "--json")
    assert result.returncode == 0, result.stderr
    entries = json.loads(result.stdout)["entries"]
    assert len(entries) == 128
    seen = {(e["k"], e["k1"], e["direction"]) for e in entries}
    assert seen == {(k, k1, d) for k in range(1, 9) for k1 in range(1, 9) for d in ("cw", "ccw")}
    for e in entries:
        expected = paper_action(e["k"], e["k1"], e["direction"])
        assert (e["action"], e["code"]) == (expected, CODES[expected]), e


def test_fifteen_cells_are_counter_decided(paper: Spec) -> None:
    fx_cells = sorted(key for key, cell in paper.table.items() if cell.value == "fx")
    expected = sorted(
        (r + 1, c + 1)
        for r, row in enumerate(TABLE_1.strip().splitlines())
        for c, cell in enumerate(row.split())
        if cell == "X"
    )
    assert fx_cells == expected and len(fx_cells) == 15


def test_blank_tiebreak_cells_match_the_paper(paper: Spec) -> None:
    for direction, table in zip(DIRECTIONS, (TABLE_2, TABLE_3), strict=True):
        written = set(paper.tiebreak[direction])
        expected = {
            (k, k1)
            for k, row in table.items()
            for k1, cell in zip([1, 3, 7, 8], row.split(), strict=True)
            if cell != "-"
        }
        assert written == expected


def test_human_table_shows_all_three_grids() -> None:
    result = run_cli("table")
    assert result.returncode == 0
    for title in ("Table 1", "Resolved, cw", "Resolved, ccw"):
        assert title in result.stdout

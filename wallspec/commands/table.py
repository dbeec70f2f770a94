"""`wallspec table`: the fully resolved table, Table 1 and its cw and ccw resolutions."""

from __future__ import annotations

from collections.abc import Callable
from functools import partial

from rich.table import Table

from wallspec.console import out
from wallspec.spec.model import DIRECTIONS
from wallspec.spec.semantics import resolve

from .common import DEFAULT_SPEC_PATH, JsonOpt, SpecArg, emit, envelope, load_or_exit, wellformed_or_exit


def table(spec: SpecArg = DEFAULT_SPEC_PATH, as_json: JsonOpt = False) -> None:
    """Print the fully resolved table: Table 1 and its cw and ccw resolutions."""
    model = load_or_exit(spec)
    wellformed_or_exit([model])
    ids = list(model.state_ids)
    if as_json:
        entries = [
            {"k": k, "k1": k1, "direction": way, "action": (a := resolve(model, k, k1, way)), "code": model.code(a)}
            for k in ids
            for k1 in ids
            for way in DIRECTIONS
        ]
        emit(envelope(model, entries=entries))
        return
    grids: list[tuple[str, Callable[[int, int], str]]] = [
        ("Table 1 (fx = the counter decides)", lambda k, k1: model.table[(k, k1)].value),
        *[(f"Resolved, {way}", partial(resolve, model, way=way)) for way in DIRECTIONS],
    ]
    for title, cell in grids:
        grid = Table(title=title)
        grid.add_column("k \\ k1")
        for k1 in ids:
            grid.add_column(str(k1))
        for k in ids:
            grid.add_row(f"{k} {model.state(k).name}", *[cell(k, k1) for k1 in ids])
        out.print(grid)

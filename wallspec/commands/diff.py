"""`wallspec diff`: the behavioural difference between two specs."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from .common import JsonOpt, emit, envelope, load_or_exit, wellformed_or_exit


def diff(
    old: Annotated[Path, typer.Argument(help="the spec before the edit", metavar="OLD")],
    spec: Annotated[Path, typer.Argument(help="the spec after the edit", metavar="NEW")],
    as_json: JsonOpt = False,
) -> None:
    """Semantic diff: changed (k, k1, direction) actions, property verdicts and parameters.
    Exit 0 without behavioural change, 1 with changes, 2 on invalid input."""
    from wallspec.verify.diff import diff as semantic_diff
    from wallspec.verify.diff import render

    before, after = load_or_exit(old), load_or_exit(spec)
    wellformed_or_exit([before, after])
    result = semantic_diff(before, after)
    if as_json:
        emit(envelope(after, old_spec=before.path, old_spec_sha256=before.sha256, **result.as_json()))
    else:
        sys.stdout.write("\n".join(render(result, before, after)) + "\n")  # unwrapped, for PR comments
    raise typer.Exit(0 if result.empty else 1)

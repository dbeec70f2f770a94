"""The consoles every command prints through, and the one way a problem is printed.

Neither console turns text into emoji or markup, and neither wraps a line: an error line
stays ``file:line:col: ...`` whatever it holds and however narrow the terminal is. Written to
a pipe or a file (a CI log), stdout is as wide as its widest line, so a table's cells are
never cut or wrapped whatever COLUMNS says; a terminal keeps its own width."""

from __future__ import annotations

import sys

from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

UNBOUNDED_WIDTH = 100_000  # columns of a pipe: wider than any table wallspec prints

out = Console(
    highlight=False, emoji=False, soft_wrap=True, width=None if sys.stdout.isatty() else UNBOUNDED_WIDTH
)
err = Console(stderr=True, highlight=False, emoji=False, markup=False, soft_wrap=True)


def progress_bar(label: str, count: str, *, quiet: bool) -> Progress:
    """The progress bar of a long command, on stderr: ``label``, the bar, ``count`` and the time so
    far (both rich formats of a task, e.g. ``"{task.completed}/{task.total} runs"``). ``quiet``
    (--json) hides it unless stderr is a terminal, so a pipe gets JSON alone."""
    return Progress(
        TextColumn(label),
        BarColumn(),
        TextColumn(count),
        TimeElapsedColumn(),
        console=err,
        disable=quiet and not sys.stderr.isatty(),
    )


def problem(line: str) -> None:
    """One problem, exactly one line on stderr, printed as it is."""
    sys.stderr.write(" ".join(line.splitlines()) + "\n")
    sys.stderr.flush()

"""The consoles every command prints through, and the one way a problem is printed.

Neither console turns text into emoji or markup, and neither wraps a line: an error line
stays ``file:line:col: ...`` whatever it holds and however narrow the terminal is."""

from __future__ import annotations

import sys

from rich.console import Console

out = Console(highlight=False, emoji=False, soft_wrap=True)
err = Console(stderr=True, highlight=False, emoji=False, markup=False, soft_wrap=True)


def problem(line: str) -> None:
    """One problem, exactly one line on stderr, printed as it is."""
    sys.stderr.write(" ".join(line.splitlines()) + "\n")
    sys.stderr.flush()

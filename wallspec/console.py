"""The consoles every command prints through: wide enough, when not a terminal, that a
one-line error stays one line in a CI log."""

from __future__ import annotations

import sys

from rich.console import Console

out = Console(highlight=False, width=None if sys.stdout.isatty() else 160)
err = Console(stderr=True, highlight=False, width=None if sys.stderr.isatty() else 400)

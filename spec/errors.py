"""Spec errors: one line each, ``file:line:col: what is wrong — how to fix``."""

from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass
from typing import Self, TypeVar

# A message quotes spec text, which may hold anything; these caps keep a problem on one
# short line (the CLI never wraps a problem, so a long one would run off an editor's pane).
MAX_WHAT = 200
MAX_FIX = 180


def printable(text: str, limit: int | None = None) -> str:
    """``text`` as one printable line, cut to ``limit`` characters if given.

    Line breaks, other control and format characters (bidi overrides included) and lone
    surrogates are shown as escapes, so quoted spec text cannot split a message, reorder
    it on screen, or fail to encode on the way to the terminal.
    """
    out = "".join(
        ch if unicodedata.category(ch)[0] != "C" and unicodedata.category(ch) not in ("Zl", "Zp") else _escape(ch)
        for ch in text
    )
    return out if limit is None or len(out) <= limit else out[: limit - 3] + "..."


_NAMED_ESCAPES = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}


def _escape(ch: str) -> str:
    if ch in _NAMED_ESCAPES:
        return _NAMED_ESCAPES[ch]
    code = ord(ch)
    return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}" if code < 0x10000 else f"\\U{code:08x}"


def first_error_line(output: str) -> str:
    """The line of a tool's output (a compiler's, cargo's) worth quoting in a one-line refusal:
    the first diagnostic that says ``error:`` (``error[E0425]:`` for rustc), else the last line;
    a leading directory of its path is dropped."""
    lines = [line.strip() for line in output.splitlines() if line.strip()]
    if not lines:
        return "no output"
    line = next((line for line in lines if _ERROR.search(line)), lines[-1])
    return re.sub(r"^[^\s:]*/", "", line)


_ERROR = re.compile(r"\berror(\[\w+\])?:", re.IGNORECASE)  # not a path's "compile_error/"


@dataclass(frozen=True)
class Location:
    """A place in a spec file; line and column are 1-based."""

    file: str
    line: int
    col: int

    def __str__(self) -> str:
        return f"{printable(self.file)}:{self.line}:{self.col}"  # escaped, never cut: it names the file


@dataclass(frozen=True)
class Problem:
    """One thing wrong with a spec, with the place and the fix."""

    location: Location
    what: str
    fix: str

    def __post_init__(self) -> None:
        # Normalised once here so every consumer (CLI, JSON, tests) sees the same line.
        object.__setattr__(self, "what", printable(self.what, MAX_WHAT))
        object.__setattr__(self, "fix", printable(self.fix, MAX_FIX))

    def __str__(self) -> str:
        return f"{self.location}: {self.what} — {self.fix}"


class SpecError(Exception):
    """A spec that cannot be loaded; carries every problem found, in file order."""

    def __init__(self, problems: list[Problem], omitted: int = 0) -> None:
        unique = list(dict.fromkeys(problems))  # an alias repeats its anchor's problem
        ordered = sorted(unique, key=lambda p: (p.location.line, p.location.col))
        self.problems = ordered
        self.omitted = omitted  # further problems that were counted but not collected
        super().__init__("\n".join(str(p) for p in ordered))

    def __reduce__(self) -> tuple[object, ...]:
        # Sent back from a worker (a job that loads a spec) as its problems, not as their text.
        return (SpecError, (self.problems, self.omitted))


class Refusal(Exception):
    """Any layer's refusal of bad input or an impossible request: what is wrong, how to fix it,
    and where when there is a place (``file``, with ``line``/``col`` when known).

    The CLI renders it once, as ``[where: ]what — fix`` on stderr and as the JSON envelope's
    error; no layer packs the fix into the message text."""

    def __init__(
        self, what: str, fix: str, *, file: str | None = None, line: int | None = None, col: int | None = None
    ) -> None:
        self.what = printable(what, MAX_WHAT)
        self.fix = printable(fix, MAX_FIX)
        self.file = file
        self.line = line
        self.col = col
        super().__init__(str(self))

    @property
    def where(self) -> str:
        if self.file is None:
            return ""
        return f"{printable(self.file)}:{self.line}:{self.col}" if self.line is not None else printable(self.file)

    def __str__(self) -> str:
        return f"{self.where}: {self.what} — {self.fix}" if self.where else f"{self.what} — {self.fix}"

    def within(self, context: str = "", *, file: str | None = None) -> Self:
        """This refusal as a caller that knows more says it: ``context`` (say, which target failed
        to build) before what, and ``file`` as the place when it has none of its own."""
        what = f"{context}: {self.what}" if context else self.what
        return _refusal(type(self), what, self.fix, self.file if self.file is not None else file, self.line, self.col)

    def __reduce__(self) -> tuple[object, ...]:
        # Pickled across process and Dask workers with its fields, not a re-parsed string.
        return (_refusal, (type(self), self.what, self.fix, self.file, self.line, self.col))


R = TypeVar("R", bound=Refusal)


def _refusal(cls: type[R], what: str, fix: str, file: str | None, line: int | None, col: int | None) -> R:
    error = cls.__new__(cls)
    Refusal.__init__(error, what, fix, file=file, line=line, col=col)
    return error

"""Spec errors: one line each, ``file:line:col: what is wrong — how to fix``."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Location:
    """A place in a spec file; line and column are 1-based."""

    file: str
    line: int
    col: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}"


@dataclass(frozen=True)
class Problem:
    """One thing wrong with a spec, with the place and the fix."""

    location: Location
    what: str
    fix: str

    def __str__(self) -> str:
        return f"{self.location}: {self.what} — {self.fix}"


class SpecError(Exception):
    """A spec that cannot be loaded; carries every problem found, in file order."""

    def __init__(self, problems: list[Problem]) -> None:
        unique = list(dict.fromkeys(problems))  # an alias repeats its anchor's problem
        ordered = sorted(unique, key=lambda p: (p.location.line, p.location.col))
        self.problems = ordered
        super().__init__("\n".join(str(p) for p in ordered))

"""pydantic's validation errors placed in the YAML document they came from: the one translation
of a ``ValidationError`` into positioned errors, shared by specs and world files, which word
them each in their own terms."""

from __future__ import annotations

from typing import Any, NamedTuple

from pydantic import ValidationError

from .errors import Location
from .yamlsafe import Path_, Positions


class Placed(NamedTuple):
    """One pydantic error (``err``: its dict) at the document ``path`` it is about, reported at ``where``."""

    path: Path_
    where: Location
    err: Any


def placed_errors(error: ValidationError, data: Any, positions: Positions) -> list[Placed]:
    """Every error of ``error``, in pydantic's order. A missing key is reported at the mapping that
    lacks it, a bad key at the key, anything else at its value."""
    found = []
    for err in error.errors(include_url=False):
        path, is_key = document_path(data, tuple(err["loc"]))
        kind = err["type"]
        if kind == "missing":
            where = positions.of(path[:-1])
        elif is_key or kind in ("extra_forbidden", "invalid_key"):
            where = positions.key_of(path)
        else:
            where = positions.of(path)
        found.append(Placed(path, where, err))
    return found


def document_path(data: Any, loc: tuple[Any, ...]) -> tuple[Path_, bool]:
    """A pydantic error location as a path in the document, skipping union labels; and whether
    the error is about a key (pydantic's ``[key]``)."""
    path: list[str | int] = []
    node = data
    is_key = False
    for part in loc:
        if part == "[key]":
            is_key = True
            break
        if isinstance(node, dict):
            key: Any = part
            if key not in node and isinstance(part, str) and part.lstrip("-").isdigit():
                key = int(part)
            if key in node:
                path.append(key)
                node = node[key]
                continue
            if isinstance(part, str) and not any(c in part for c in "[]-,"):
                path.append(part)  # a missing or unknown key
                node = None
            continue
        if isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            path.append(part)
            node = node[part]
    return tuple(path), is_key

"""Safe YAML reading: plain data only, with the file position of every node.

The composer builds the node graph without constructing objects; we then turn it
into dicts, lists and scalars ourselves so that tags, anchors, aliases and
duplicate keys are rejected with a position instead of being interpreted.
"""

from __future__ import annotations

import io
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ruamel.yaml import YAML
from ruamel.yaml.error import MarkedYAMLError, YAMLError
from ruamel.yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from .errors import Location, Problem, SpecError

MAX_BYTES = 1_000_000
MAX_DEPTH = 32
_PLAIN_TAGS = {f"tag:yaml.org,2002:{t}" for t in ("str", "int", "float", "bool", "null", "map", "seq")}

Path_ = tuple[str | int, ...]


@dataclass
class Positions:
    """Where each value (and each mapping key) of a document sits in its file."""

    file: str
    values: dict[Path_, Location] = field(default_factory=dict)
    keys: dict[Path_, Location] = field(default_factory=dict)

    def of(self, path: Path_) -> Location:
        """The value at ``path``, or its nearest ancestor that exists."""
        while path not in self.values and path:
            path = path[:-1]
        return self.values.get(path, Location(self.file, 1, 1))

    def key_of(self, path: Path_) -> Location:
        """The key that introduces ``path`` in its mapping (falls back to the value)."""
        return self.keys.get(path) or self.of(path)


@dataclass
class Document:
    data: Any
    positions: Positions
    raw: bytes


def _loc(file: str, node_or_mark: Any) -> Location:
    mark = getattr(node_or_mark, "start_mark", node_or_mark)
    return Location(file, mark.line + 1, mark.column + 1)


def _decode(raw: bytes, file: str) -> str:
    if raw.startswith(b"\xef\xbb\xbf"):
        raise SpecError(
            [
                Problem(
                    Location(file, 1, 1),
                    "the file starts with a UTF-8 byte-order mark",
                    "save it as UTF-8 without a BOM",
                )
            ]
        )
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        before = raw[: e.start]
        line = before.count(b"\n") + 1
        col = e.start - (before.rfind(b"\n") + 1) + 1
        raise SpecError(
            [
                Problem(
                    Location(file, line, col), f"byte 0x{raw[e.start]:02x} is not valid UTF-8", "save the file as UTF-8"
                )
            ]
        ) from None
    for n, line_text in enumerate(text.splitlines(), start=1):
        indent = line_text[: len(line_text) - len(line_text.lstrip(" \t"))]
        if "\t" in indent:
            raise SpecError(
                [
                    Problem(
                        Location(file, n, indent.index("\t") + 1), "tab character in indentation", "indent with spaces"
                    )
                ]
            )
    return text


class _Builder:
    """Turns composed nodes into plain data, recording positions and problems."""

    def __init__(self, file: str, constructor: Any) -> None:
        self.positions = Positions(file)
        self.problems: list[Problem] = []
        self._constructor = constructor
        self._file = file

    def _problem(self, node: Node, what: str, fix: str) -> None:
        self.problems.append(Problem(_loc(self._file, node), what, fix))

    def build(self, node: Node, path: Path_, depth: int = 0) -> Any:
        self.positions.values[path] = _loc(self._file, node)
        if getattr(node, "anchor", None):
            self._problem(
                node, f"YAML anchor '&{node.anchor}' is not allowed in a spec", "write every value out in full"
            )
            return None
        if node.tag not in _PLAIN_TAGS:
            tag = str(node.tag).replace("tag:yaml.org,2002:", "!!")
            self._problem(node, f"YAML tag '{tag}' is not allowed", "a spec holds plain data only; remove the tag")
            return None
        if depth > MAX_DEPTH:
            self._problem(
                node,
                f"nesting deeper than {MAX_DEPTH} levels",
                "flatten the structure; see spec/wall_following.yaml for the shape",
            )
            return None
        if isinstance(node, ScalarNode):
            return self._scalar(node)
        if isinstance(node, SequenceNode):
            return [self.build(item, (*path, i), depth + 1) for i, item in enumerate(node.value)]
        if isinstance(node, MappingNode):
            return self._mapping(node, path, depth)
        self._problem(node, "unsupported YAML node", "use plain mappings, lists and scalars")
        return None

    def _scalar(self, node: ScalarNode) -> Any:
        try:
            return self._constructor.construct_object(node, deep=True)
        except (YAMLError, ValueError) as e:
            self._problem(node, f"cannot read scalar {node.value!r} ({e})", "quote it or write a plain number")
            return None

    def _mapping(self, node: MappingNode, path: Path_, depth: int) -> dict[Any, Any]:
        out: dict[Any, Any] = {}
        first_seen: dict[Any, Location] = {}
        for key_node, value_node in node.value:
            if not isinstance(key_node, ScalarNode) or key_node.tag not in _PLAIN_TAGS:
                self._problem(key_node, "a mapping key must be a plain scalar", "use a name or a number as the key")
                continue
            key = self._scalar(key_node)
            if not isinstance(key, str | int) or isinstance(key, bool):
                self._problem(key_node, f"key {key_node.value!r} must be a name or a whole number", "rename the key")
                continue
            here = _loc(self._file, key_node)
            if key in first_seen:
                self._problem(
                    key_node, f"duplicate key '{key}' (first at line {first_seen[key].line})", "keep one of them"
                )
                continue
            first_seen[key] = here
            self.positions.keys[(*path, key)] = here
            out[key] = self.build(value_node, (*path, key), depth + 1)
        return out


def read(path: Path, display: str | None = None) -> Document:
    """Read a YAML file as plain data with positions; raises SpecError on any problem."""
    file = display or str(path)
    try:
        size = path.stat().st_size
        if size > MAX_BYTES:
            raise SpecError(
                [
                    Problem(
                        Location(file, 1, 1),
                        f"the file is {size} bytes, over the {MAX_BYTES}-byte limit",
                        "a rule base is a few kilobytes; check you passed the right file",
                    )
                ]
            )
        raw = path.read_bytes()[: MAX_BYTES + 1]
    except OSError as e:
        raise SpecError(
            [
                Problem(
                    Location(file, 1, 1), f"cannot read the file ({e.strerror})", "check the path and its permissions"
                )
            ]
        ) from None
    text = _decode(raw, file)
    yaml = YAML(typ="safe", pure=True)
    try:
        root = yaml.compose(io.StringIO(text))
    except MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        where = _loc(file, mark) if mark is not None else Location(file, 1, 1)
        what = (e.problem or e.context or "invalid YAML").strip()
        raise SpecError([Problem(where, f"YAML syntax error: {what}", "fix the YAML syntax at this point")]) from None
    except RecursionError:
        raise SpecError([Problem(Location(file, 1, 1), "nesting too deep to read", "flatten the structure")]) from None
    except YAMLError as e:
        raise SpecError([Problem(Location(file, 1, 1), f"YAML error: {e}", "fix the YAML syntax")]) from None
    if root is None:
        raise SpecError(
            [
                Problem(
                    Location(file, 1, 1),
                    "the file holds no YAML document",
                    "start from a copy of spec/wall_following.yaml",
                )
            ]
        )
    builder = _Builder(file, yaml.constructor)
    data = builder.build(root, ())
    if builder.problems:
        raise SpecError(builder.problems)
    return Document(data, builder.positions, raw)

"""Safe YAML reading: plain data only, with the file position of every node.

The composer builds the node graph without constructing objects; we then turn it
into dicts, lists and scalars ourselves so that tags, anchors, aliases and
duplicate keys are rejected with a position instead of being interpreted.
"""

from __future__ import annotations

import io
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

from _ruamel_yaml import CParser  # ruamel.yaml.clib: libyaml
from ruamel.yaml import YAML
from ruamel.yaml.composer import MaxDepthExceededError
from ruamel.yaml.error import MarkedYAMLError, YAMLError
from ruamel.yaml.events import (
    MappingEndEvent,
    MappingStartEvent,
    ScalarEvent,
    SequenceEndEvent,
    SequenceStartEvent,
)
from ruamel.yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode
from ruamel.yaml.resolver import VersionedResolver
from ruamel.yaml.tag import Tag

from .errors import Location, Problem, SpecError

MAX_BYTES = 1_000_000
MAX_DEPTH = 32
# Problems collected before the reader stops looking: a flood of bad entries is refused
# after this many, in linear time (the CLI prints the first 20).
MAX_PROBLEMS = 100
YAML_VERSION = (1, 2)
# A YAML error this far into the text keeps libyaml's wording: re-reading that much with
# the pure parser, for its clearer message, would take over a second.
PURE_RETRY_CHARS = 200_000
_PLAIN_TAGS = {f"tag:yaml.org,2002:{t}" for t in ("str", "int", "float", "bool", "null", "map", "seq")}
_KIND_OF_TAG: dict[str, type[Node]] = {
    **{f"tag:yaml.org,2002:{t}": ScalarNode for t in ("str", "int", "float", "bool", "null")},
    "tag:yaml.org,2002:map": MappingNode,
    "tag:yaml.org,2002:seq": SequenceNode,
}
_KIND_NAME: dict[type[Node], str] = {ScalarNode: "single value", MappingNode: "mapping", SequenceNode: "list"}
_MERGE = "tag:yaml.org,2002:merge"
_STR = "tag:yaml.org,2002:str"
_INT = "tag:yaml.org,2002:int"
_BOOL = "tag:yaml.org,2002:bool"
_BOOLS = {"true": True, "false": False}
_FLATTEN = "flatten the structure"
_HOW_TO_WRITE = {
    "int": "write a whole number such as 3",
    "float": "write a number such as 0.5",
    "bool": "write true or false",
}
_SURROGATE = re.compile("[\ud800-\udfff]")
_DIRECTIVE = re.compile(r"^%YAML[ \t]+([^ \t\r\n#]*)", re.M)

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


# What YAML accepts as text (ruamel's reader refuses the rest with an unpositioned error).
_NOT_PRINTABLE = re.compile("[^\x09\x0a\x0d\x20-\x7e\x85\xa0-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")
# Line breaks as ruamel counts them for its marks, so our positions agree with its own.
_LINE_BREAK = re.compile("\r\n|[\n\r\x85\u2028\u2029]")
_INDENT = re.compile("[ \t]*")


def _position(text: str, index: int) -> tuple[int, int]:
    """1-based (line, column) of ``text[index]``, counting lines like ruamel's marks."""
    line, start = 1, 0
    for brk in _LINE_BREAK.finditer(text, 0, index):
        line, start = line + 1, brk.end()
    return line, index - start + 1


def _fail(file: str, line: int, col: int, what: str, fix: str) -> SpecError:
    return SpecError([Problem(Location(file, line, col), what, fix)])


def _decode(raw: bytes, file: str) -> str:
    raw = raw.removeprefix(b"\xef\xbb\xbf")  # YAML allows a leading byte-order mark; positions count after it
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        prefix = raw[: e.start].decode("utf-8")  # valid by definition; columns count characters
        line, col = _position(prefix, len(prefix))
        what = f"byte 0x{raw[e.start]:02x} is not valid UTF-8"
        raise _fail(file, line, col, what, "save the file as UTF-8") from None
    bad = _NOT_PRINTABLE.search(text)
    if bad is not None:
        line, col = _position(text, bad.start())
        raise _fail(
            file,
            line,
            col,
            f"control character U+{ord(bad.group()):04X} is not allowed in YAML",
            "remove it; write \\t, \\n or \\u escapes inside double quotes if you need one in text",
        )
    starts = [0, *(m.end() for m in _LINE_BREAK.finditer(text))]
    for n, start in enumerate(starts, start=1):
        match = _INDENT.match(text, start)  # always matches, if only the empty string
        indent = match.group() if match else ""
        if "\t" in indent:
            raise _fail(file, n, indent.index("\t") + 1, "tab character in indentation", "indent with spaces")
    return text


class _Builder:
    """Turns composed nodes into plain data, recording positions and problems."""

    def __init__(self, file: str, constructor: Any, text: str) -> None:
        self.positions = Positions(file)
        self.problems: list[Problem] = []
        self.omitted = 0  # problems past MAX_PROBLEMS, counted only
        self._constructor = constructor
        self._file = file
        self._text = text

    def _problem(self, node: Node, what: str, fix: str) -> None:
        if len(self.problems) < MAX_PROBLEMS:
            self.problems.append(Problem(_loc(self._file, node), what, fix))
        else:
            self.omitted += 1

    def _explicit_tag(self, node: Node) -> bool:
        """Whether the file writes the tag (``!!x``), rather than the resolver inferring it.

        A node's start mark sits on its tag when it has one, so the source tells them apart.
        """
        return self._text.startswith("!", node.start_mark.index)

    def _tag_problem(self, node: Node) -> None:
        tag = _short_tag(node.tag)
        if self._explicit_tag(node):
            self._problem(node, f"YAML tag '{tag}' is not allowed", "only plain data is read; remove the tag")
        elif node.tag == _MERGE:
            self._problem(node, "YAML merge key '<<' is not allowed", "write every key out in full")
        else:  # e.g. a bare 2020-01-01 reads as a timestamp
            self._problem(node, f"{_quote(node.value)} reads as a YAML {tag[2:]}", "put it in quotes to make it text")

    def build(self, node: Node, path: Path_, depth: int = 0) -> Any:
        self.positions.values[path] = _loc(self._file, node)
        if getattr(node, "anchor", None):
            self._problem(node, f"YAML anchor '&{node.anchor}' is not allowed", "write every value out in full")
            return None
        tag = node.ctag.trval  # what the property node.tag returns, two calls fewer per node
        if tag not in _PLAIN_TAGS:
            self._tag_problem(node)
            return None
        if depth > MAX_DEPTH:
            self._problem(node, f"nesting deeper than {MAX_DEPTH} levels", _FLATTEN)
            return None
        kind = _KIND_OF_TAG[tag]
        if not isinstance(node, kind):  # e.g. `!!str {a: 1}` or `!!map text`
            self._problem(
                node,
                f"YAML tag '{_short_tag(tag)}' does not fit a {_KIND_NAME.get(type(node), 'node')}",
                "remove the tag",
            )
            return None
        if isinstance(node, ScalarNode):
            return self._scalar(node, tag)
        if isinstance(node, SequenceNode):
            return [self.build(item, (*path, i), depth + 1) for i, item in enumerate(node.value)]
        if isinstance(node, MappingNode):
            return self._mapping(node, path, depth)
        self._problem(node, "unsupported YAML node", "use plain mappings, lists and scalars")
        return None

    def _scalar(self, node: ScalarNode, tag: str) -> Any:
        try:
            # Text and plain decimals directly: the constructor's layers cost more than the
            # parse in a file of many names.
            if tag == _STR:
                value = node.value
            elif tag == _INT and node.value.isascii() and node.value.isdigit():
                value = int(node.value)  # YAML 1.2 reads 010 as 10, like int()
            elif tag == _BOOL and node.value in _BOOLS:
                value = _BOOLS[node.value]
            else:
                value = self._constructor.construct_object(node, deep=True)
        except Exception:  # any constructor failure is the spec's fault, e.g. `!!bool maybe`
            kind = _short_tag(tag)[2:]
            self._problem(
                node, f"cannot read {_quote(node.value)} as {kind}", _HOW_TO_WRITE.get(kind, "remove the tag")
            )
            return None
        if isinstance(value, str) and _SURROGATE.search(value):
            self._problem(
                node,
                f"{_quote(value)} holds half of a UTF-16 surrogate pair",
                "write the character itself, or one \\U00XXXXXX escape for it",
            )
            return None
        return value

    def _mapping(self, node: MappingNode, path: Path_, depth: int) -> dict[Any, Any]:
        out: dict[Any, Any] = {}
        first_seen: dict[Any, Location] = {}
        for key_node, value_node in node.value:
            if getattr(key_node, "anchor", None):
                self._problem(key_node, f"YAML anchor '&{key_node.anchor}' is not allowed", "remove it")
                continue
            key_tag = key_node.ctag.trval
            if isinstance(key_node, ScalarNode) and key_tag not in _PLAIN_TAGS:
                self._tag_problem(key_node)
                continue
            if not isinstance(key_node, ScalarNode):
                self._problem(key_node, "a mapping key must be a plain scalar", "use a name or a number as the key")
                continue
            key = self._scalar(key_node, key_tag)
            if not isinstance(key, str | int) or isinstance(key, bool):
                self._problem(
                    key_node, f"key {_quote(key_node.value)} must be a name or a whole number", "rename the key"
                )
                continue
            here = _loc(self._file, key_node)
            if key in first_seen:
                self._problem(
                    key_node,
                    f"duplicate key {_quote(str(key))} (first at line {first_seen[key].line})",
                    "keep one of them",
                )
                continue
            first_seen[key] = here
            self.positions.keys[(*path, key)] = here
            out[key] = self.build(value_node, (*path, key), depth + 1)
        return out


def _short_tag(tag: Any) -> str:
    return str(tag).replace("tag:yaml.org,2002:", "!!")


def _quote(text: str, limit: int = 40) -> str:
    """Spec text quoted for a message, cut short: a message names the value, it need not repeat it."""
    return f"'{text}'" if len(text) <= limit else f"'{text[: limit - 3]}...'"


def read_capped(path: Path, file: str) -> bytes:
    """The file's bytes, refusing anything over MAX_BYTES.

    Reads at most one byte past the cap rather than trusting st_size, which is 0 for
    /dev/zero, pipes and /proc files and stale for a file that grows while we read it.
    """
    try:
        with path.open("rb") as f:
            raw = f.read(MAX_BYTES + 1)
    except OSError as e:
        raise _fail(file, 1, 1, f"cannot read the file ({e.strerror})", "check the path and its permissions") from None
    if len(raw) > MAX_BYTES:
        raise _fail(
            file,
            1,
            1,
            f"the file is over the {MAX_BYTES}-byte limit",
            "check you passed the right file",
        )
    return raw


class _Resolver12(VersionedResolver):
    """The YAML 1.2 resolver, fast: the prescan has refused any other version, so the
    per-scalar version lookup goes, and each first character's patterns are looked up once
    and each tag built once (ruamel builds a Tag per node and decodes its text each time)."""

    _candidates: ClassVar[dict[str, tuple[tuple[Tag, Callable[[str], Any]], ...]]] = {}

    @property
    def processing_version(self) -> tuple[int, int]:
        return YAML_VERSION

    def resolve(self, kind: Any, value: Any, implicit: Any) -> Any:
        if kind is ScalarNode and implicit[0]:
            first = value[:1]
            candidates = self._candidates.get(first)
            if candidates is None:
                table = self.versioned_resolver
                patterns = [*table.get(first, []), *table.get(None, [])]
                candidates = tuple((Tag(suffix=tag), regexp.match) for tag, regexp in patterns)
                self._candidates[first] = candidates
            for tag, match in candidates:
                if match(value):
                    return tag
        return super().resolve(kind, value, (False, False))


def _compose_pure(yaml: YAML, text: str, file: str) -> Any:
    # Stop composing at the builder's limit: ruamel's composer recurses per level, and a
    # few thousand '[' would otherwise take seconds to reach Python's recursion limit.
    yaml.max_depth = MAX_DEPTH + 1
    try:
        return yaml.compose(io.StringIO(text))
    except MaxDepthExceededError as e:
        where = _loc(file, e.problem_mark) if e.problem_mark is not None else Location(file, 1, 1)
        raise SpecError([Problem(where, f"nesting deeper than {MAX_DEPTH} levels", _FLATTEN)]) from None
    except MarkedYAMLError as e:
        raise SpecError([_syntax_problem(file, e)]) from None
    except RecursionError:
        raise SpecError([Problem(Location(file, 1, 1), "nesting too deep to read", _FLATTEN)]) from None
    except YAMLError as e:
        first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
        raise _fail(file, 1, 1, f"YAML error: {first}", "fix the YAML syntax") from None


def _syntax_problem(file: str, e: Any) -> Problem:
    mark = e.problem_mark or e.context_mark
    where = _loc(file, mark) if mark is not None else Location(file, 1, 1)
    what = (e.problem or e.context or "invalid YAML").strip()
    if e.problem and e.context and e.context_mark is not None and e.context_mark.line != where.line - 1:
        # The error surfaces where the parser gives up, often far below an unclosed
        # bracket or quote; the construct it was reading points back towards the cause.
        what += f" ({e.context.strip()} from line {e.context_mark.line + 1})"
    return Problem(where, f"YAML syntax error: {what}", "fix the YAML syntax at this point")


def _only_yaml_1_2(text: str, file: str) -> None:
    """Refuse a %YAML directive other than 1.2: ``%YAML 1.1`` would read ``yes`` as a boolean
    and ``010`` as 8, and ruamel's pure parser fails an assertion on ``%YAML 1.0``."""
    for match in _DIRECTIVE.finditer(text):
        if match.group(1) != "1.2":
            line, col = _position(text, match.start())
            what = f"the document declares YAML {_quote(match.group(1))}; specs are YAML 1.2"
            raise _fail(file, line, col, what, "remove the %YAML directive or write %YAML 1.2")


# Node events -> what _prescan pushes: 0 for a mapping, -1 for a list, nothing (-2) for a scalar.
_NODE_EVENTS: dict[type, int] = {ScalarEvent: -2, MappingStartEvent: 0, SequenceStartEvent: -1}
_END_EVENTS = (MappingEndEvent, SequenceEndEvent)


def _prescan(text: str, file: str) -> None:
    """One pass over the parse events before composing, raising SpecError on what must not
    reach the composer: nesting past MAX_DEPTH (libyaml's composer recurses once per level
    without a limit) and anchors (its nodes do not keep them, and an alias would be expanded)."""
    parser = CParser(text)
    # Per open collection: how many nodes it holds so far, or -1 for a list (in a mapping
    # an even count means the next node is a key). A node inside sits at len(open_) + 1.
    open_: list[int] = []
    anchors: list[Problem] = []
    try:
        while parser.check_event():
            event = parser.get_event()
            kind = _NODE_EVENTS.get(type(event))  # one dict lookup per event: there may be 10^5
            if kind is None:
                if type(event) in _END_EVENTS:
                    open_.pop()
                continue
            if len(open_) > MAX_DEPTH:
                raise SpecError([Problem(_loc(file, event), f"nesting deeper than {MAX_DEPTH} levels", _FLATTEN)])
            count = open_[-1] if open_ else -1
            if count >= 0:
                open_[-1] = count + 1
            if event.anchor is not None and len(anchors) < MAX_PROBLEMS:
                fix = "remove it" if count >= 0 and count % 2 == 0 else "write every value out in full"
                anchors.append(Problem(_loc(file, event), f"YAML anchor '&{event.anchor}' is not allowed", fix))
            if kind > -2:
                open_.append(kind)
    finally:
        parser.dispose()
    if anchors:
        raise SpecError(anchors)


def read(path: Path, display: str | None = None, example: str = "spec/wall_following.yaml") -> Document:
    """Read a YAML file as plain data with positions; raises SpecError on any problem."""
    file = display or str(path)
    return parse(read_capped(path, file), file, example)


def parse(raw: bytes, file: str, example: str = "spec/wall_following.yaml") -> Document:
    """Plain data with positions from YAML bytes (at most MAX_BYTES); ``file`` names them,
    ``example`` is the file a fix suggests starting from."""
    if len(raw) > MAX_BYTES:
        raise _fail(file, 1, 1, f"the text is over the {MAX_BYTES}-byte limit", "check you passed the right file")
    text = _decode(raw, file)
    yaml = YAML(typ="safe", pure=False)  # libyaml's parser: the pure one takes seconds per megabyte
    yaml.Resolver = _Resolver12
    _only_yaml_1_2(text, file)
    try:
        _prescan(text, file)
        root = yaml.compose(text)
    except YAMLError as e:
        mark = getattr(e, "problem_mark", None) or getattr(e, "context_mark", None)
        if mark is not None and mark.index > PURE_RETRY_CHARS:
            raise SpecError([_syntax_problem(file, e)]) from None
        # The pure parser words its errors better and accepts a little more (escapes of
        # lone surrogates, which the builder then explains); it stops at the error, so
        # this costs what it reads up to there.
        yaml = YAML(typ="safe", pure=True)
        root = _compose_pure(yaml, text, file)
    if root is None:
        raise SpecError(
            [
                Problem(
                    Location(file, 1, 1),
                    "the file holds no YAML document",
                    f"start from a copy of {example}",
                )
            ]
        )
    builder = _Builder(file, yaml.constructor, text)
    data = builder.build(root, ())
    if builder.problems:
        raise SpecError(builder.problems, builder.omitted)
    return Document(data, builder.positions, raw)

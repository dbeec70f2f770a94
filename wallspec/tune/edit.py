"""Write a candidate as a spec file: the original YAML edited in place (ruamel round trip),
so its comments and layout survive; every changed row or parameter gets a comment with the
old value and the evidence for the change."""

from __future__ import annotations

import io
from collections.abc import Mapping
from typing import Any

from ruamel.yaml import YAML
from ruamel.yaml.scalarstring import DoubleQuotedScalarString

from wallspec.spec import parameters as params_
from wallspec.spec.model import DIRECTIONS, Direction, Spec
from wallspec.spec.semantics import resolve

from .space import Entry


def _yaml() -> YAML:
    y = YAML(typ="rt")
    y.preserve_quotes = True
    y.width = 4096  # never re-wrap a line
    y.indent(mapping=2, sequence=4, offset=2)
    y.representer.add_representer(type(None), lambda r, _d: r.represent_scalar("tag:yaml.org,2002:null", "~"))
    return y


def _note(rows: Any, key: Any, text: str) -> None:
    old = rows.ca.items.get(key)
    if old is not None:  # a comment already there: append to it
        for token in old:
            if token is not None and hasattr(token, "value") and token.value.lstrip().startswith("#"):
                token.value = token.value.rstrip("\n") + f"; {text}\n"
                return
    rows.yaml_add_eol_comment(text, key)


def _where(entry: Entry) -> str:
    _, k1, way = entry
    return f"k1={k1}" + (f" {way}" if way else "")


def write_spec(
    source_text: str,
    tuned: Spec,
    edits: Mapping[Entry, tuple[str, str]],
    parameters: Mapping[str, tuple[float, float]],
    evidence: Mapping[Entry | str, str],
) -> str:
    """``source_text`` with ``edits`` ((k, k1, dir) -> (old, new)) and ``parameters``
    (name -> (old, new)) applied; narrated examples the new tables contradict are marked."""
    y = _yaml()
    data = y.load(source_text)
    notes: dict[tuple[str, ...], dict[int, list[str]]] = {}
    for entry, (old, new) in sorted(edits.items(), key=lambda e: (e[0][0], e[0][1], e[0][2] or "")):
        k, k1, way = entry
        section = data["table"] if way is None else data["tiebreak"][way]
        section["rows"][k][list(section["columns"]).index(k1)] = new
        place: tuple[str, ...] = ("table",) if way is None else ("tiebreak", way)
        notes.setdefault(place, {}).setdefault(k, []).append(f"{_where(entry)} was {old} ({evidence[entry]})")
    for place, rows in notes.items():
        section = data["table"] if place == ("table",) else data["tiebreak"][place[1]]
        for k, texts in rows.items():
            _note(section["rows"], k, "tuned: " + "; ".join(texts))
    sensors = [s.name for s in tuned.sensors]
    for param, (old_value, new_value) in parameters.items():
        text = f"tuned: was {old_value:g} ({evidence[param]})"
        written = params_.describe(param, sensors)
        assert written is not None  # the loader admitted the name
        *outer, index, key = written.path
        parent = data
        for part in outer:
            parent = parent[part]
        parent[index][key] = new_value
        if isinstance(index, int):  # a sector, written on one line: the note goes on its line
            _note(parent, index, f"{key} {text}")
        else:
            _note(parent[index], key, text)
    _mark_examples(data.get("examples") or [], tuned, evidence)
    buf = io.StringIO()
    y.dump(data, buf)
    return buf.getvalue()


def _mark_examples(examples: Any, tuned: Spec, evidence: Mapping[Entry | str, str]) -> None:
    """The tables are authoritative: a narrated example they now contradict is marked so, with
    the evidence of the step that changed its entry."""
    for ex in examples:
        ways: tuple[Direction, ...] = (ex["direction"],) if ex.get("direction") else DIRECTIONS
        got = {resolve(tuned, ex["k"], ex["k1"], w) for w in ways}
        clash = got != {ex["action"]}
        if clash and "contradicts" not in ex:
            entries: list[Entry] = [(ex["k"], ex["k1"], None), *((ex["k"], ex["k1"], w) for w in ways)]
            why = sorted({evidence[e] for e in entries if e in evidence})
            ex["contradicts"] = DoubleQuotedScalarString(
                f"wallspec tune changed this entry to {'/'.join(sorted(got))}"
                + (f" ({'; '.join(why)})" if why else "")
                + "; the tables are authoritative"
            )
        elif not clash and "contradicts" in ex:
            del ex["contradicts"]

"""`wallspec diff` sees an edit to every field that changes behaviour.

The field list comes from the document model (spec/document.py), so a field added there
without a diff entry here, or a classification as not behaviour, fails
``test_every_field_of_the_document_model_is_covered``.
"""

from __future__ import annotations

import json
import types
from collections.abc import Callable, Iterator
from dataclasses import replace
from pathlib import Path
from typing import Annotated, Any, Literal, Union, get_args, get_origin

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import BaseModel
from ruamel.yaml import YAML

from tests.conftest import PAPER, run_cli
from wallspec.spec import load
from wallspec.spec.document import SpecDocument
from wallspec.verify.diff import diff, parameters

Edit = Callable[[dict[str, Any]], None]

# Fields that decide nothing the robot does, with why. A prefix covers every field below it.
NOT_BEHAVIOUR = {
    "meta.": "names and texts of the generated code",
    "sensing.sensors.*.name": "a sector's name; renaming it changes no decision",
    "states.*.name": "a state's name; renaming it changes no decision",
    "properties.": "claims about the rules, not rules: their verdicts are the diff's `properties`",
    "examples.": "the paper's narration, checked against the tables",
    "tunable.": "the ranges `wallspec tune` searches",
    "table.columns": "fixed by the states: the loader requires every state once, in order (see states.count)",
}


def _safety(field: str, value: Any) -> Edit:
    """An edit of the safety block, which the paper spec leaves out (its defaults apply)."""

    def edit(doc: dict[str, Any]) -> None:
        doc.setdefault("safety", {})[field] = value

    return edit


def _set(path: str, value: Any) -> Edit:
    """An edit that sets one value, the path's parts separated by '/' (keys may hold dots)."""

    def edit(doc: dict[str, Any]) -> None:
        *parents, last = (int(p) if p.isdigit() else p for p in path.split("/"))
        node: Any = doc
        for part in parents:
            node = node[part]
        node[last] = value

    return edit


def _sensor(name: str, key: str, value: float) -> Edit:
    def edit(doc: dict[str, Any]) -> None:
        next(s for s in doc["sensing"]["sensors"] if s["name"] == name)[key] = value

    return edit


def _swap_states_2_and_4(doc: dict[str, Any]) -> None:
    states = doc["states"]
    states[2]["when"], states[4]["when"] = states[4]["when"], states[2]["when"]


def _swap_first_columns(way: str) -> Edit:
    def edit(doc: dict[str, Any]) -> None:
        columns = doc["tiebreak"][way]["columns"]
        columns[0], columns[1] = columns[1], columns[0]

    return edit


# field of the model -> (an edit of the paper's spec, the name `diff --json` reports it by).
# A parameter is named in "parameters"; "cells:BLOCK" is a changed cell decided by BLOCK.
EDITS: dict[str, tuple[Edit, str]] = {
    "sensing.threshold_m": (_set("sensing/threshold_m", 0.5), "sensing.threshold_m"),
    "sensing.sensors.*.from_deg": (_sensor("left", "from_deg", 30.0), "sensing.sensors.left.from_deg"),
    "sensing.sensors.*.to_deg": (_sensor("left", "to_deg", 170.0), "sensing.sensors.left.to_deg"),
    "sensing.beams.empty_sector": (_set("sensing/beams/empty_sector", "clear"), "sensing.beams.empty_sector"),
    "safety.guard": (_safety("guard", False), "safety.guard"),
    "safety.radius_m": (_safety("radius_m", 0.2), "safety.radius_m"),
    "safety.margin_m": (_safety("margin_m", 0.08), "safety.margin_m"),
    "safety.lookahead_m": (_safety("lookahead_m", 0.15), "safety.lookahead_m"),
    "states.*.when": (_swap_states_2_and_4, "states.2.when"),
    "actions.*.code": (_set("actions/stop/code", 3), "actions.stop.code"),
    "actions.*.v_mps": (_set("actions/forward/v_mps", 0.25), "actions.forward.v_mps"),
    "actions.*.omega_radps": (_set("actions/left/omega_radps", 0.4), "actions.left.omega_radps"),
    "table.rows": (_set("table/rows/1/4", "forward"), "cells:table"),
    "tiebreak.cw.columns": (_swap_first_columns("cw"), "cells:tiebreak.cw"),
    "tiebreak.cw.rows": (_set("tiebreak/cw/rows/3/0", "left"), "cells:tiebreak.cw"),
    "tiebreak.ccw.columns": (_swap_first_columns("ccw"), "cells:tiebreak.ccw"),
    "tiebreak.ccw.rows": (_set("tiebreak/ccw/rows/3/0", "right"), "cells:tiebreak.ccw"),
    "counter.width_bits": (_set("counter/width_bits", 16), "counter.width_bits"),
    "counter.saturate": (_set("counter/saturate", False), "counter.saturate"),
    "counter.increment_when_k1": (_set("counter/increment_when_k1", [2, 5]), "counter.increment_when_k1"),
    "counter.decrement_when_k1": (_set("counter/decrement_when_k1", [4, 6]), "counter.decrement_when_k1"),
    "counter.clockwise_when_at_least": (_set("counter/clockwise_when_at_least", 1), "counter.clockwise_when_at_least"),
    "initial.k1": (_set("initial/k1", 2), "initial.k1"),
    "initial.fx": (_set("initial/fx", -1), "initial.fx"),
    "invalid_input.action": (_set("invalid_input/action", "left"), "invalid_input.action"),
    "invalid_input.history": (_set("invalid_input/history", "reset"), "invalid_input.history"),
    "motion.follow_action": (_set("motion/follow_action", "stop"), "motion.follow_action"),
    "motion.follow_distance_m": (_set("motion/follow_distance_m", 0.5), "motion.follow_distance_m"),
    "motion.engage_below_m": (_set("motion/engage_below_m", 1.6), "motion.engage_below_m"),
    "motion.centre_below_m": (_set("motion/centre_below_m", 1.3), "motion.centre_below_m"),
    "motion.gain_distance": (_set("motion/gain_distance", 1.0), "motion.gain_distance"),
    "motion.gain_bearing": (_set("motion/gain_bearing", 0.5), "motion.gain_bearing"),
    "motion.omega_max_radps": (_set("motion/omega_max_radps", 0.25), "motion.omega_max_radps"),
    "motion.sides.cw.sensor": (_set("motion/sides/cw/sensor", "front"), "motion.sides.cw.sensor"),
    "motion.sides.cw.also": (_set("motion/sides/cw/also", ["front"]), "motion.sides.cw.also"),
    "motion.sides.cw.bearing_deg": (_set("motion/sides/cw/bearing_deg", 80.0), "motion.sides.cw.bearing_deg"),
    "motion.sides.ccw.sensor": (_set("motion/sides/ccw/sensor", "front"), "motion.sides.ccw.sensor"),
    "motion.sides.ccw.also": (_set("motion/sides/ccw/also", ["front"]), "motion.sides.ccw.also"),
    "motion.sides.ccw.bearing_deg": (_set("motion/sides/ccw/bearing_deg", -80.0), "motion.sides.ccw.bearing_deg"),
}


def _unwrap(annotation: Any) -> Any:
    while get_origin(annotation) is Annotated:
        annotation = get_args(annotation)[0]
    return annotation


def _leaves(annotation: Any, path: str) -> Iterator[tuple[str, Any]]:
    """Every leaf field below ``annotation``, a list or mapping entry as '*'."""
    annotation = _unwrap(annotation)
    origin, args = get_origin(annotation), [_unwrap(a) for a in get_args(annotation)]
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        for name, info in annotation.model_fields.items():
            yield from _leaves(info.annotation, f"{path}.{name}" if path else name)
    elif origin in (Union, types.UnionType) and (models := [a for a in args if _is_model(a)]):
        yield from _leaves(models[0], path)  # an optional block
    elif origin in (list, dict) and _is_model(args[-1]):
        yield from _leaves(args[-1], f"{path}.*")
    else:
        yield path, annotation


def _is_model(annotation: Any) -> bool:
    return isinstance(annotation, type) and issubclass(annotation, BaseModel)


def _editable(annotation: Any) -> bool:
    """A Literal of one value cannot differ between two valid specs."""
    return not (get_origin(annotation) is Literal and len(get_args(annotation)) == 1)


MODEL_FIELDS = dict(_leaves(SpecDocument, ""))


def test_every_field_of_the_document_model_is_covered() -> None:
    behaviour = {
        f for f, annotation in MODEL_FIELDS.items() if _editable(annotation) and not f.startswith(tuple(NOT_BEHAVIOUR))
    }
    assert behaviour == set(EDITS), "give each new behavioural field an edit in EDITS, or a reason in NOT_BEHAVIOUR"
    assert {"motion.follow_distance_m", "sensing.beams.empty_sector", "motion.sides.cw.bearing_deg"} <= behaviour


def _write_edited(edit: Edit, path: Path) -> Path:
    yaml = YAML(typ="safe", pure=True)
    doc = yaml.load(PAPER.read_text(encoding="utf-8"))
    edit(doc)
    with path.open("w", encoding="utf-8") as f:
        yaml.dump(doc, f)
    return path


def _names(report: dict[str, Any]) -> set[str]:
    return {p["name"] for p in report["parameters"]} | {f"cells:{c['field']}" for c in report["changes"]}


@pytest.fixture(scope="module")
def paper_dump(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The paper's spec through the same YAML dump as the edits, so only the edit differs."""
    return _write_edited(lambda doc: None, tmp_path_factory.mktemp("paper") / "paper.yaml")


@pytest.mark.parametrize("field", sorted(EDITS))
def test_an_edit_to_each_behavioural_field_is_reported_by_name(
    field: str, paper_dump: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr("wallspec.verify.diff.run_checks", lambda spec: [])  # proofs are not what this test is about
    edit, name = EDITS[field]
    old, new = load(paper_dump), load(_write_edited(edit, tmp_path / "edited.yaml"))
    result = diff(old, new)
    assert not result.empty
    assert name in _names(result.as_json())


def test_an_unedited_dump_has_no_behavioural_change(paper_dump: Path) -> None:
    assert diff(load(PAPER), load(paper_dump)).empty


def test_a_follow_distance_edit_is_a_change_on_the_command_line(edited_spec: Callable[..., Path]) -> None:
    edited = edited_spec(("  follow_distance_m: 0.7", "  follow_distance_m: 0.5"))
    proc = run_cli("diff", str(PAPER), str(edited), "--json")
    assert proc.returncode == 1, proc.stderr
    assert {"name": "motion.follow_distance_m", "old": 0.7, "new": 0.5} in json.loads(proc.stdout)["parameters"]
    text = run_cli("diff", str(PAPER), str(edited))
    assert text.returncode == 1 and "  motion.follow_distance_m: 0.7 -> 0.5" in text.stdout.splitlines()


MOTION_NUMBERS = ("follow_distance_m", "engage_below_m", "centre_below_m", "gain_distance", "gain_bearing")


@settings(max_examples=60, deadline=None)
@given(field=st.sampled_from(MOTION_NUMBERS), value=st.floats(min_value=0.01, max_value=60, allow_nan=False))
def test_parameters_differ_exactly_when_a_motion_value_does(field: str, value: float) -> None:
    paper = load(PAPER)
    assert paper.motion is not None
    changes: dict[str, Any] = {field: value}
    edited = replace(paper, motion=replace(paper.motion, **changes))
    before, after = parameters(paper), parameters(edited)
    changed = {k for k in before if before[k] != after[k]}
    assert changed == ({f"motion.{field}"} if value != getattr(paper.motion, field) else set())

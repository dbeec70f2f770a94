"""Generated identifiers: every spec name that is legal builds in every C dialect (c99,
gnu99, as C++, avr-gcc), and two names that would become one identifier, a name that
becomes the header guard or a keyword of any target are refused at load with positions."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from tests.conftest import PAPER, ROOT
from tests.support.compile import compile_errors, missing_compilers
from wallspec.codegen.generate import render_all
from wallspec.spec import SpecError, load
from wallspec.spec.reserved import c_identifiers

TEXT_OK = ROOT / "tests" / "bad_specs" / "text_ok"
# Legal names that meet macros or words of some C dialect: avr-libc registers (SREG, SP,
# PORTB), C++ library words, names that were macros of the generated C itself.
HOSTILE_NAMES = {
    "avr_registers": [("stop", "sreg"), ("forward", "portb"), ("front", "sp")],
    "avr_state_names": [("clear", "sreg"), ("left_wall", "ddra")],
    "cxx_library_words": [("front", "std_vector"), ("stop", "cout"), ("left", "string")],
    "former_local_macros": [("stop", "cell_value"), ("forward", "code_max")],
}


def _edited(tmp_path: Path, name: str, renames: list[tuple[str, str]]) -> Path:
    text = PAPER.read_text(encoding="utf-8")
    for old, new in renames:
        # Spec names only: the beam policy's words (no_return: clear) stay.
        text = re.sub(rf"(?<!no_return: )\b{old}\b", new, text)
    path = tmp_path / f"{name}.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def _hostile_valid(tmp_path: Path) -> list[Path]:
    return sorted(TEXT_OK.glob("*.yaml")) + [_edited(tmp_path, n, r) for n, r in HOSTILE_NAMES.items()]


def test_every_hostile_but_valid_spec_builds_in_every_dialect(tmp_path: Path) -> None:
    missing = missing_compilers()
    if missing:
        pytest.skip(f"not installed: {', '.join(missing)}")  # CI installs them all
    for spec_path in _hostile_valid(tmp_path):
        spec = load(spec_path)
        out = tmp_path / spec_path.stem
        for rel, data in render_all(spec).items():
            (out / rel).parent.mkdir(parents=True, exist_ok=True)
            (out / rel).write_bytes(data)
        assert compile_errors(out / "c" / f"{spec.name}.c", tmp_path) == {}, spec_path.name


def _problems(tmp_path: Path, renames: list[tuple[str, str]]) -> list[str]:
    with pytest.raises(SpecError) as caught:
        load(_edited(tmp_path, "spec", renames))
    return [f"{p.location.line}:{p.location.col}: {p.what}" for p in caught.value.problems]


@pytest.mark.parametrize(
    ("renames", "expected"),
    [
        # WF_STATE_CLEAR_V_MPS: the state's macro and the action's speed macro.
        ([("clear", "clear_v_mps"), ("stop", "state_clear")], "state name 'clear_v_mps' and action name"),
        # WF_ACTION_FWD_V_MPS from two actions.
        ([("forward", "action_fwd"), ("stop", "fwd_v_mps")], "both become WF_ACTION_FWD_V_MPS"),
        # The header guard WF_STATE_CLEAR_H.
        ([("wallfollow", "wf_state_clear"), ("clear", "clear_h")], "meta.name 'wf_state_clear' (the header guard)"),
    ],
    ids=["state-and-action", "two-actions", "header-guard"],
)
def test_names_that_meet_in_one_c_identifier_are_refused_with_both_positions(
    tmp_path: Path, renames: list[tuple[str, str]], expected: str
) -> None:
    found = _problems(tmp_path, renames)
    assert len(found) == 1, found
    assert expected in found[0] and re.search(r"\(line \d+\)", found[0]), found


@pytest.mark.parametrize("word", ["asm", "this", "new", "class", "typeof", "template", "namespace"])
def test_cxx_and_gnu_keywords_are_refused_as_names(tmp_path: Path, word: str) -> None:
    found = _problems(tmp_path, [("front", word)])
    assert any(f"sensor name '{word}' is a C or C++ keyword" in p for p in found), found


def test_a_header_named_like_a_standard_one_is_refused(tmp_path: Path) -> None:
    found = _problems(tmp_path, [("wallfollow", "stdint")])
    assert any("names a C or avr-libc header" in p for p in found), found


def test_the_identifier_list_covers_every_name_the_generated_c_declares() -> None:
    spec = load(PAPER)
    files = render_all(spec)
    text = (files["c/wallfollow.h"] + files["c/wallfollow.c"]).decode()
    declared = set(re.findall(r"^#define (\w+)", text, re.M))
    declared |= set(re.findall(r"^(?:static )?(?:const )?\w+ (\w+)\s*[\[(]", text, re.M))
    declared |= set(re.findall(r"^} (\w+);", text, re.M))
    listed = {
        name
        for name, _ in c_identifiers(
            spec.c_prefix,
            spec.name,
            [(a.name, 0) for a in spec.actions],
            [(s.name, 0) for s in spec.states],
            [(s.name, 0) for s in spec.sensors],
            0,
        )
    }
    assert declared and declared <= listed, sorted(declared - listed)

"""The loader rejects every invalid spec with one positioned, actionable line per problem."""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

import pytest

from tests.conftest import FIXTURES, PAPER, run_cli
from wallspec.spec import SpecError, load

ERROR_LINE = re.compile(r"^(?P<file>[^:]+):(?P<line>\d+):(?P<col>\d+): (?P<what>.+) — (?P<fix>.+)$")

# fixture -> (line, col, words the message must contain); lines count the fixture's comment header.
INVALID = {
    "syntax_error": (54, 6, "YAML syntax error"),
    "duplicate_key": (32, 3, "duplicate key '2'"),
    "unknown_key": (50, 1, "unknown key 'tabel'"),
    "wrong_type": (22, 16, "'threshold_m' must be a number"),
    "state_out_of_range": (61, 5, "state 9 does not exist"),
    "unknown_action": (59, 27, "unknown action 'forwrd'"),
    "python_tag": (12, 10, "YAML tag '!!python/object/apply:os.system' is not allowed"),
    "missing_row": (53, 5, "no row for state 6"),
    "duplicate_code": (45, 16, "action code -1 is used by 'right' too"),
    "anchor_alias": (66, 11, "anchor '&cwrows' is not allowed"),
    "short_row": (56, 8, "row 4 has 7 cells for 8 columns"),
    "reserved_name": (25, 14, "sensor name 'int' is a C or C++ keyword"),
    "bad_identifier": (46, 3, "is not a valid name"),
    "negative_threshold": (22, 16, "out of range"),
    "tab_indent": (84, 1, "tab character in indentation"),
}


def test_every_invalid_fixture_is_covered() -> None:
    assert {p.stem for p in (FIXTURES / "invalid").glob("*.yaml")} == set(INVALID)


@pytest.mark.parametrize("name", sorted(INVALID))
def test_invalid_spec_gives_positioned_error(name: str) -> None:
    line, col, words = INVALID[name]
    path = FIXTURES / "invalid" / f"{name}.yaml"
    with pytest.raises(SpecError) as caught:
        load(path)
    match = [p for p in caught.value.problems if words in p.what]
    assert match, str(caught.value)
    assert (match[0].location.line, match[0].location.col) == (line, col), str(match[0])
    assert match[0].fix


@pytest.mark.parametrize("name", sorted(INVALID))
def test_cli_exits_2_with_one_line_errors_and_no_traceback(name: str) -> None:
    result = run_cli("check", f"tests/fixtures/invalid/{name}.yaml")
    assert result.returncode == 2
    assert "Traceback" not in result.stderr + result.stdout
    lines = result.stderr.strip().splitlines()
    assert lines
    for text in lines:
        match = ERROR_LINE.match(text)
        assert match, text
        assert match["file"] == f"tests/fixtures/invalid/{name}.yaml"


def test_python_tag_executes_nothing(tmp_path: Path, edited_spec: Callable[..., Path]) -> None:
    marker = tmp_path / "pwned"
    spec = edited_spec(
        (
            "  title: Wall following combined with the historical motion state",
            f'  title: !!python/object/apply:os.system ["touch {marker}"]',
        )
    )
    with pytest.raises(SpecError):
        load(spec)
    assert not marker.exists()


def test_billion_laughs_is_rejected_quickly(tmp_path: Path) -> None:
    levels = ["a0: &a0 [x, x, x, x, x, x, x, x, x]"]
    levels += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 9)}]" for i in range(1, 10)]
    path = tmp_path / "bomb.yaml"
    path.write_text("\n".join(levels) + "\n")
    with pytest.raises(SpecError) as caught:
        load(path)
    assert "anchor" in str(caught.value)


@pytest.mark.parametrize(
    ("content", "words"),
    [
        (b"", "no YAML document"),
        (b"meta:\n  name: \xff\xfe\n", "not valid UTF-8"),
        (b"- a\n- b\n", "not a mapping"),
        (b"42\n", "not a mapping"),
    ],
)
def test_file_shape_errors(tmp_path: Path, content: bytes, words: str) -> None:
    path = tmp_path / "spec.yaml"
    path.write_bytes(content)
    with pytest.raises(SpecError) as caught:
        load(path)
    assert words in str(caught.value)


def test_oversized_file_is_refused_before_parsing(tmp_path: Path) -> None:
    path = tmp_path / "huge.yaml"
    path.write_bytes(b"# padding\n" * 200_000)
    with pytest.raises(SpecError) as caught:
        load(path)
    assert "over the" in str(caught.value) and ":1:1:" in str(caught.value)


def test_every_problem_is_reported_in_file_order(edited_spec: Callable[..., Path]) -> None:
    spec = edited_spec(
        ("  left: {code: -2,", "  left: {code: -1,"),
        (
            "    7: [forward, forward, forward, forward, forward, forward, forward, forward]",
            "    7: [forward, forward, forwrd, forward, forward, forward, forward, forward]",
        ),
    )
    with pytest.raises(SpecError) as caught:
        load(spec)
    whats = [p.what for p in caught.value.problems]
    assert any("code -1" in w for w in whats) and any("forwrd" in w for w in whats)
    lines = [p.location.line for p in caught.value.problems]
    assert lines == sorted(lines)


def test_missing_file_is_a_clear_error(tmp_path: Path) -> None:
    result = run_cli("check", str(tmp_path / "nope.yaml"))
    assert result.returncode == 2
    assert "cannot read the file" in result.stderr and "Traceback" not in result.stderr


def test_a_leading_byte_order_mark_is_read_as_yaml_allows(tmp_path: Path) -> None:
    paper = PAPER.read_bytes()
    with_bom = tmp_path / "bom.yaml"
    with_bom.write_bytes(b"\xef\xbb\xbf" + paper)
    cells = [{k: (c.value, c.location.line, c.location.col) for k, c in load(p).table.items()}
             for p in (with_bom, PAPER)]
    assert cells[0] == cells[1]  # the same rules at the same places
    typo = paper.replace(b"[forward, left, fx,", b"[forwrd, left, fx,", 1)
    plain, marked = tmp_path / "plain.yaml", tmp_path / "marked.yaml"
    plain.write_bytes(typo)
    marked.write_bytes(b"\xef\xbb\xbf" + typo)
    places = []
    for path in (plain, marked):
        with pytest.raises(SpecError) as caught:
            load(path)
        loc = caught.value.problems[0].location
        places.append((loc.line, loc.col, caught.value.problems[0].what))
    assert places[0] == places[1] and places[0][2] == "unknown action 'forwrd'"
    first_line_typo = b"\xef\xbb\xbfbogus: 1\n" + paper
    with_bom.write_bytes(first_line_typo)
    with pytest.raises(SpecError) as caught:
        load(with_bom)
    assert (caught.value.problems[0].location.line, caught.value.problems[0].location.col) == (1, 1)

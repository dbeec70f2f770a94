"""Hostile and malformed specs (tests/bad_specs/, see its README.md): every one is refused
by `wallspec check` and `wallspec generate` with exit 2 and one positioned line per
problem, without a traceback, without touching generated/ or leaving staging directories.
The valid specs under tests/bad_specs/text_ok/ carry hostile free text that must stay
inside the comments, docstrings and TOML strings it is rendered into."""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import subprocess
import tomllib
import unicodedata
from dataclasses import replace
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from tests.conftest import PAPER, ROOT, run_cli
from tests.support.cli_server import CliServer
from wallspec.codegen.build import C_FLAGS  # -std=c99 -Wall -Wextra -Werror -pedantic
from wallspec.codegen.view import comment_text
from wallspec.spec import Spec, SpecError, load
from wallspec.spec.errors import printable
from wallspec.spec.yamlsafe import MAX_BYTES

BAD = ROOT / "tests" / "bad_specs"
TEXT_OK = BAD / "text_ok"
GENERATED = ROOT / "generated"
ERROR_LINE = re.compile(r"^(?P<file>.+?):(?P<line>\d+):(?P<col>\d+): (?P<what>.+) — (?P<fix>.+)$")
SECONDS = re.compile(r"\b\d+\.\d{3}\b")
MORE = re.compile(r"^.+: \d+ more problems not shown — fix the ones above first$")
CLI_WIDTH = 400  # problem texts are capped (spec/errors.py), so a line stays short enough to read
MARKER = "bad-spec-executed"  # what the !!python/... specs would `touch` if a tag ever ran
# Written beside the generated files by other tests and tools (mypy, cargo, pip wheel); all
# git-ignored, none the generator's output.
CACHES = {".mypy_cache", "__pycache__", "target", "build"}

# file -> (line, col, words of the expected problem, number of problems reported)
EXPECTED: dict[str, tuple[int, int, str, int]] = {
    "action_speed_past_int16": (26, 29, "'v_mps' is 200, out of range", 1),
    "action_turn_past_int16": (28, 45, "'omega_radps' is 50, out of range", 1),
    "anchor_alias": (33, 8, "YAML anchor '&row' is not allowed", 1),
    "angle_out_of_range": (14, 42, "'to_deg' is 400, out of range", 1),
    "billion_laughs": (2, 5, "YAML anchor '&a0' is not allowed", 10),
    "binary_tag": (5, 10, "YAML tag '!!binary' is not allowed", 1),
    "bool_tag_not_bool": (60, 13, "cannot read 'maybe' as bool", 1),
    "clash_c_macro": (29, 3, "action name 'int8_max' becomes INT8_MAX, a C library macro", 1),
    "clash_c_prefix": (13, 14, "sensor name 'wf_state_of' starts with the C prefix 'wf_'", 1),
    "clash_c_type": (13, 14, "sensor name 'uint8_t' ends in '_t', like the C types", 1),
    "clash_generated_constant": (
        29,
        3,
        "action name 'num_states' becomes NUM_STATES, which the generated code defines too",
        1,
    ),
    "clockwise_at_minimum": (63, 28, "-128 is the counter minimum: fx is always at least that", 1),
    "comments_only": (1, 1, "the file holds no YAML document", 1),
    "complex_key": (61, 5, "a mapping key must be a plain scalar", 1),
    "deep_nesting": (2, 39, "nesting deeper than 32 levels", 1),
    "duplicate_action_code": (28, 16, "action code -1 is used by 'right' too", 1),
    "duplicate_action_name": (29, 3, "duplicate key 'left' (first at line 28)", 1),
    "duplicate_example_key": (91, 39, "duplicate key 'k' (first at line 91)", 1),
    "duplicate_flow_key": (28, 32, "duplicate key 'code' (first at line 28)", 1),
    "duplicate_nested_key": (12, 3, "duplicate key 'threshold_m' (first at line 11)", 1),
    "duplicate_state_id": (19, 3, "duplicate key '2' (first at line 18)", 1),
    "duplicate_state_id_hex": (20, 3, "duplicate key '3' (first at line 19)", 1),
    "duplicate_table_row": (40, 5, "duplicate key '7' (first at line 39)", 1),
    "duplicate_tiebreak_row": (46, 7, "duplicate key '1' (first at line 45)", 1),
    "duplicate_top_key": (67, 1, "duplicate key 'initial' (first at line 64)", 1),
    "empty": (1, 1, "the file holds no YAML document", 1),
    "escape_sequence": (5, 10, "control character U+001B is not allowed in YAML", 1),
    "extra_cell": (34, 8, "row 2 has 9 cells for 8 columns", 1),
    "extra_column": (31, 12, "columns are [1, 2, 3, 4, 5, 6, 7, 8, 9]", 9),
    "fx_as_action": (30, 3, "'fx' cannot name an action", 3),
    "huge_integer": (66, 7, "cannot read '9999999999999999999999999999999999999...' as int", 1),
    "ident_comment_close": (18, 13, "the text 'left*/wall' is not a valid name", 1),
    "ident_cyrillic": (29, 3, "is not a valid name (character 2 is U+0430 CYRILLIC SMALL LETTER A)", 3),
    "ident_cyrillic_name": (3, 9, "is not a valid name (character 2 is U+0430 CYRILLIC SMALL LETTER A)", 1),
    "ident_fullwidth": (18, 13, "(character 3 is U+FF46 FULLWIDTH LATIN SMALL LETTER F)", 1),
    "ident_include": (3, 9, "the text '#include <stdlib.h>' is not a valid name", 1),
    "ident_newline": (13, 14, "the text 'front\\n#define x 1' is not a valid name", 13),
    "ident_quote": (29, 3, "the text 'st\"op' is not a valid name", 3),
    "ident_system_call": (4, 13, "the text 'wf\"); system(\"rm -rf /' is not a valid name", 1),
    "ident_too_long": (15, 14, "'name' is too long", 1),
    "ident_uppercase": (18, 13, "the text 'LeftWall' is not a valid name", 1),
    "implicit_timestamp": (5, 10, "'2020-06-01' reads as a YAML timestamp", 1),
    "k1_out_of_range_counter": (61, 23, "state 12 does not exist", 1),
    "k_out_of_range_row": (41, 5, "row for state 9 does not exist", 1),
    "k_zero": (90, 29, "k = 0 does not exist", 1),
    "key_with_newline": (2, 1, "unknown key 'evil\\nkey'", 1),
    "local_tag": (5, 10, "YAML tag '!include' is not allowed", 1),
    "lone_surrogate": (5, 10, "'Wall \\ud800 following' holds half of a UTF-16 surrogate pair", 1),
    "long_integer": (66, 7, "777777777777... (400 digits) does not fit a 8-bit counter", 1),
    "merge_key": (30, 5, "YAML merge key '<<' is not allowed", 1),
    "missing_cell": (36, 8, "row 4 has 7 cells for 8 columns", 1),
    "missing_row": (33, 5, "Table 1 has no row for state 6", 1),
    "nesting_too_deep": (5, 41, "nesting deeper than 32 levels", 1),
    "non_utf8": (5, 28, "byte 0xe9 is not valid UTF-8", 1),
    "nul_byte": (5, 14, "control character U+0000 is not allowed in YAML", 1),
    "null_key": (61, 3, "key '~' must be a name or a whole number", 1),
    "python_name": (5, 10, "YAML tag '!!python/name:os.system' is not allowed", 1),
    "python_object_apply": (5, 10, "YAML tag '!!python/object/apply:os.system' is not allowed", 1),
    "python_object_new": (11, 16, "YAML tag '!!python/object/new:os.system' is not allowed", 1),
    "python_subprocess": (5, 10, "YAML tag '!!python/object/apply:subprocess.check_call' is not allowed", 1),
    "python_tag_via_directive": (7, 10, "YAML tag '!!python/object/apply:os.system' is not allowed", 1),
    "radius_not_finite": (101, 20, "'radius_m' is inf: must be a finite number", 1),
    "reserved_c": (29, 13, "action name 'register' is a C or C++ keyword", 1),
    "reserved_generated_local": (13, 14, "sensor name 'index' is a name the generated code uses", 1),
    "reserved_python": (13, 14, "sensor name 'lambda' is a Python keyword or builtin", 1),
    "reserved_rust": (18, 13, "state name 'match' is a Rust keyword or type", 1),
    "syntax_bad_escape": (5, 27, "YAML syntax error: found unknown escape character 'q'", 1),
    "syntax_bad_indent": (4, 13, "YAML syntax error: mapping values are not allowed here", 1),
    "syntax_two_documents": (89, 1, "YAML syntax error: but found another document", 1),
    "syntax_unclosed_flow": (34, 6, "expected ',' or ']', but got ':' (while parsing a flow sequence from line 33)", 1),
    "syntax_unclosed_quote": (
        90,
        12,
        "expected <block end>, but found '<scalar>' (while parsing a block mapping from line 3)",
        1,
    ),
    "tab_indent": (4, 1, "tab character in indentation", 1),
    "tag_kind_mismatch": (5, 10, "YAML tag '!!map' does not fit a single value", 1),
    "threshold_huge": (11, 16, "'threshold_m' is 1e+30, out of range", 1),
    "threshold_inf": (11, 16, "'threshold_m' is inf, out of range", 1),
    "threshold_nan": (11, 16, "'threshold_m' is nan, out of range", 1),
    "threshold_negative": (11, 16, "'threshold_m' is -0.7, out of range", 1),
    "threshold_past_range_codes": (11, 16, "'threshold_m' is 1000, out of range", 1),
    "threshold_subnormal": (11, 16, "'threshold_m' is 1e-310, below the 1 mm resolution of the range codes", 1),
    "threshold_zero": (11, 16, "'threshold_m' is 0, out of range", 1),
    "tiebreak_for_decided_cell": (33, 9, "disjointness failed: (k=1, k1=1) is defined twice", 1),
    "tiebreak_missing": (36, 57, "completeness failed: (k=4, k1=7, ccw) resolves to no action", 1),
    "top_level_list": (2, 1, "the document is a list, not a mapping", 1),
    "top_level_null": (2, 1, "the document is nothing, not a mapping", 1),
    "top_level_scalar": (2, 1, "the document is 42, not a mapping", 1),
    "tunable_bound_outside_limits": (113, 54, "'max' 70 of motion.follow_distance_m lies outside the format's", 1),
    "tunable_centre_below_twice_clearance": (
        113,
        41,
        "'min' 0.4 m of motion.centre_below_m is below twice the robot's clearance 0.23 m",
        1,
    ),
    "tunable_follow_below_clearance": (
        113,
        44,
        "'min' 0.2 m of motion.follow_distance_m is below the robot's clearance 0.23 m",
        1,
    ),
    "tunable_follow_outside_range": (
        113,
        54,
        "motion.follow_distance_m is 0.8 m (line 72), outside its tunable range 0.3..0.7",
        1,
    ),
    "tunable_min_above_max": (113, 54, "range 0.7..0.3 is empty", 1),
    "tunable_old_threshold_name": (113, 13, "the text 'threshold_m' is not a tunable parameter", 1),
    "tunable_step_uneven": (113, 65, "'step' 0.15 does not divide the range 0.3..0.7", 1),
    "tunable_without_motion": (102, 13, "'motion.gain_bearing' is tunable but the spec has no motion block", 1),
    "unknown_action_invalid_input": (68, 11, "unknown action 'halt'", 1),
    "unknown_action_invariant": (75, 16, "unknown action 'reverse'", 1),
    "unknown_action_table": (39, 27, "unknown action 'forwrd'", 1),
    "unknown_nested_key": (60, 3, "unknown key 'saturates'", 2),
    "unknown_top_key": (58, 1, "unknown key 'countr'", 2),
    "velocity_nan": (26, 29, "'v_mps' is nan, out of range", 1),
    "velocity_too_large": (26, 29, "'v_mps' is 1e+300, out of range", 1),
    "wrong_type_bool_code": (29, 16, "'code' must be a whole number, not 'true'", 1),
    "wrong_type_float_code": (29, 16, "'code' must be a whole number, not 1.5", 1),
    "wrong_type_numeric_name": (29, 3, "key 5 must be a name here", 1),
    "wrong_type_states_list": (17, 3, "'states' must be a mapping (key: value), not a list", 1),
    "wrong_type_threshold": (11, 16, "'threshold_m' must be a number, not the text 'seventy cm'", 1),
    "wrong_type_yes": (17, 34, "'front' must be true or false, not the text 'no'", 1),
}
CODE_FILES = (
    "c/wallfollow.c",
    "c/wallfollow.h",
    "python/wallfollow/__init__.py",
    "python/pyproject.toml",
    "rust/Cargo.toml",
    "rust/src/lib.rs",
    "rust/src/conformance.rs",
)
# Counted in every generated code file: hostile text may add none of them (a newline, a
# comment closer or opener, a docstring or string quote, an escape, a trigraph start).
STRUCTURE = ("\n", "*/", "/*", '"""', '"', "\\", "??")


def files(root: Path) -> dict[str, bytes]:
    """Every file under ``root``, by relative path, leaving out tool caches."""
    found: dict[str, bytes] = {}
    for path in sorted(root.iterdir()):
        if path.name in CACHES or path.name.endswith(".egg-info"):
            continue
        if path.is_dir():
            found.update({f"{path.name}/{rel}": data for rel, data in files(path).items()})
        else:
            found[path.name] = path.read_bytes()
    return found


def staging_dirs() -> list[Path]:
    """Leftovers of the atomic writer beside generated/ (its parent is the repo root)."""
    return sorted(GENERATED.parent.glob(f".{GENERATED.name}.staging-*"))


def problems(stderr: str, file: str) -> list[re.Match[str]]:
    """The problem lines of a refused run; fails on any other line."""
    lines = stderr.strip().splitlines()
    found = []
    for text in lines:
        assert len(text) <= CLI_WIDTH, text
        if MORE.match(text):
            continue
        match = ERROR_LINE.match(text)
        assert match, f"not a one-line problem: {text!r}"
        assert match["file"] == file, text
        assert match["fix"].strip(), text
        found.append(match)
    return found


def test_corpus_is_complete_and_listed() -> None:
    names = {p.stem for p in BAD.glob("*.yaml")}
    assert names == set(EXPECTED)
    assert len(names) >= 40
    readme = (BAD / "README.md").read_text(encoding="utf-8")
    for path in [*BAD.glob("*.yaml"), *TEXT_OK.glob("*.yaml")]:
        assert f"`{path.relative_to(BAD).as_posix()}`" in readme, path.name


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_bad_spec_is_refused_by_check_and_generate(cli: CliServer, name: str) -> None:
    line, col, words, count = EXPECTED[name]
    rel = f"tests/bad_specs/{name}.yaml"
    before = files(GENERATED)
    reported: dict[str, list[str]] = {}
    for command in ("check", "generate"):
        result = cli.run(command, rel, cwd=ROOT)
        assert result.returncode == 2, (command, result.stdout, result.stderr)
        assert "Traceback" not in result.stdout + result.stderr
        found = problems(result.stderr, rel)
        assert len(found) == count, result.stderr
        hits = [m for m in found if words in m["what"]]
        assert hits, result.stderr
        assert (int(hits[0]["line"]), int(hits[0]["col"])) == (line, col), hits[0].group(0)
        reported[command] = [m.group(0).removesuffix("; generated: nothing written") for m in found]
    assert reported["check"] == reported["generate"]  # generate adds that it wrote nothing, on the same line
    assert files(GENERATED) == before
    assert staging_dirs() == []
    assert not (ROOT / MARKER).exists()


@pytest.mark.parametrize(("name", "fix"), [
    ("action_speed_past_int16", "use a value in [-32.767, 32.767]"),  # the generated int16 milli-units
    ("action_turn_past_int16", "use a value in [-32.767, 32.767]"),
    ("threshold_past_range_codes", "use a value in (0, 65.534]"),  # 16-bit millimetre range codes
    ("threshold_huge", "use a value in (0, 65.534]"),
    ("threshold_inf", "use a value in (0, 65.534]"),
    ("radius_not_finite", "use a finite number in (0, 2]"),  # the safety block's own range
])
def test_a_number_out_of_range_is_told_its_fields_range(name: str, fix: str) -> None:
    with pytest.raises(SpecError) as caught:
        load(BAD / f"{name}.yaml")
    assert [p.fix for p in caught.value.problems] == [fix]


@pytest.mark.parametrize("name", ["python_object_apply", "non_utf8", "lone_surrogate", "tiebreak_missing"])
def test_installed_command_answers_like_the_fork_server(cli: CliServer, name: str) -> None:
    """The corpus runs through tests/support/cli_server.py for speed; spot-check that it
    answers exactly as the installed console script does."""
    rel = f"tests/bad_specs/{name}.yaml"
    for command in ("check", "generate"):
        real, served = run_cli(command, rel), cli.run(command, rel, cwd=ROOT)
        assert (served.returncode, served.stderr) == (real.returncode, real.stderr)
        assert SECONDS.sub("?", served.stdout) == SECONDS.sub("?", real.stdout)  # check's table times each proof


@pytest.mark.parametrize("name", sorted(n for n in EXPECTED if MARKER.encode() in (BAD / f"{n}.yaml").read_bytes()))
def test_python_tags_execute_nothing(cli: CliServer, tmp_path: Path, name: str) -> None:
    shutil.copy(BAD / f"{name}.yaml", tmp_path / "spec.yaml")
    for command in ("check", "generate"):
        result = cli.run(command, "spec.yaml", cwd=tmp_path)
        assert result.returncode == 2, result.stderr
        assert "is not allowed" in result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["spec.yaml"]  # no marker, no generated/


def test_multi_megabyte_file_is_refused_unparsed(cli: CliServer, tmp_path: Path) -> None:
    big = tmp_path / "big.yaml"
    big.write_bytes(PAPER.read_bytes() + b"#" * 3_000_000 + b"\n")  # valid YAML: a long comment
    for command in ("check", "generate"):
        result = cli.run(command, str(big), cwd=ROOT, timeout=20)
        assert result.returncode == 2
        [problem] = problems(result.stderr, str(big))
        assert (problem["line"], problem["col"]) == ("1", "1")
        assert f"over the {MAX_BYTES}-byte limit" in problem["what"]


def test_size_limit_is_exact(tmp_path: Path) -> None:
    path = tmp_path / "padded.yaml"
    start = PAPER.read_bytes() + b"\n#"
    path.write_bytes(start + b"x" * (MAX_BYTES - len(start)))
    assert load(path).name == "wallfollow"
    path.write_bytes(start + b"x" * (MAX_BYTES - len(start) + 1))
    with pytest.raises(SpecError, match="over the"):
        load(path)


@pytest.mark.parametrize(("target", "words"), [("/dev/zero", "not a regular file"), ("tests", "not a regular file")])
def test_endless_or_unreadable_input_is_refused(cli: CliServer, target: str, words: str) -> None:
    """A device or a directory is refused before it is read (the loader also caps what it
    reads, test_size_limit_is_exact)."""
    result = cli.run("check", target, cwd=ROOT, timeout=20)
    assert result.returncode == 2
    [problem] = problems(result.stderr, target)
    assert words in problem["what"]


@pytest.mark.parametrize("char", ["\n", "\r", "\x85", "\u2028"])
def test_file_name_that_would_split_generated_comments_is_refused(cli: CliServer, tmp_path: Path, char: str) -> None:
    spec = tmp_path / f"spec{char}#include <stdlib.h>.yaml"
    shutil.copy(PAPER, spec)
    for command in ("check", "generate"):
        result = cli.run(command, spec.name, cwd=tmp_path)
        assert result.returncode == 2
        [problem] = problems(result.stderr, printable(spec.name))  # shown escaped
        assert "the file name holds" in problem["what"]
    assert sorted(p.name for p in tmp_path.iterdir()) == [spec.name]


@pytest.fixture(scope="module")
def pristine() -> dict[str, str]:
    """The committed output of the paper spec: the shape hostile text must not change."""
    return {rel: (GENERATED / rel).read_text(encoding="utf-8") for rel in CODE_FILES}


def hostile_text(spec: Spec) -> list[str]:
    texts = [spec.title, spec.source, *(i.doc for i in spec.invariants)]
    texts += [t for e in spec.examples for t in (e.ref, e.contradicts) if t is not None]
    return [t for t in texts if comment_text(t) != t]  # the ones that needed neutralising


def assert_inert(out: Path, spec: Spec, pristine: dict[str, str], work: Path) -> None:
    """The generated tree under ``out`` holds the spec's text only in neutralised form and
    still builds in every language."""
    texts = {rel: (out / rel).read_text(encoding="utf-8") for rel in CODE_FILES}
    for rel, text in texts.items():
        for token in STRUCTURE:
            assert text.count(token) == pristine[rel].count(token), (rel, token)
        for raw in [*hostile_text(spec), spec.path]:
            assert raw == comment_text(raw) or raw not in text, (rel, raw)
    assert comment_text(spec.title) in texts["c/wallfollow.h"].splitlines()[0]
    assert comment_text(spec.source) in texts["c/wallfollow.h"]

    obj = work / "wallfollow.o"
    build = subprocess.run(
        ["gcc", *C_FLAGS, "-c", "-o", str(obj), str(out / "c" / "wallfollow.c")], capture_output=True, text=True
    )
    assert build.returncode == 0, build.stderr

    loader = importlib.util.spec_from_file_location(
        f"_hostile_{spec.sha256[:12]}", out / "python/wallfollow/__init__.py"
    )
    assert loader is not None and loader.loader is not None
    module = importlib.util.module_from_spec(loader)
    loader.loader.exec_module(module)
    assert module.__doc__ is not None and comment_text(spec.title) in module.__doc__
    assert module.decide(1, 1, 0) == spec.code(spec.table[(1, 1)].value)

    description = f"{comment_text(spec.title)} (generated by wallspec"
    cargo = tomllib.loads(texts["rust/Cargo.toml"])
    assert cargo["package"]["description"].startswith(description) and cargo["dependencies"] == {}
    assert tomllib.loads(texts["python/pyproject.toml"])["project"]["description"].startswith(description)

    if shutil.which("rustc") is None:
        return
    crate = out / "rust"
    test_bin = work / "wallfollow-tests"
    rustc = ["rustc", "-D", "warnings", "--edition", "2021", "--test", "--crate-name", "wallfollow"]
    env = {**os.environ, "CARGO_MANIFEST_DIR": str(crate)}
    build = subprocess.run(
        [*rustc, "-o", str(test_bin), str(crate / "src/lib.rs")], env=env, capture_output=True, text=True
    )
    assert build.returncode == 0, build.stderr
    run = subprocess.run([str(test_bin), "-q"], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr


@pytest.mark.parametrize("name", sorted(p.stem for p in TEXT_OK.glob("*.yaml")))
def test_hostile_text_stays_inside_comments_and_strings(
    cli: CliServer, tmp_path: Path, pristine: dict[str, str], name: str
) -> None:
    spec = TEXT_OK / f"{name}.yaml"
    out = tmp_path / "out"
    result = cli.run("generate", str(spec.relative_to(ROOT)), "--out", str(out), cwd=ROOT)
    assert result.returncode == 0, result.stderr
    assert_inert(out, load(spec), pristine, tmp_path)
    assert not (ROOT / MARKER).exists()


def test_hostile_spec_path_stays_inside_comments(cli: CliServer, tmp_path: Path, pristine: dict[str, str]) -> None:
    """The spec's path is quoted in every header and origin comment; a directory may be named `x*`."""
    home = tmp_path / "x*" / '"y'
    home.mkdir(parents=True)
    (tmp_path / ".git").mkdir()  # a project: generated code names the spec x*/"y/spec.yaml inside it
    spec = home / "spec.yaml"
    shutil.copy(TEXT_OK / "c_comment_breakout.yaml", spec)
    out = tmp_path / "out"
    result = cli.run("generate", str(spec), "--out", str(out), cwd=ROOT)
    assert result.returncode == 0, result.stderr
    loaded = load(spec)
    assert "*/" in loaded.path
    assert_inert(out, replace(loaded, path='x*/"y/spec.yaml'), pristine, tmp_path)


@given(st.text())
def test_comment_text_leaves_nothing_that_ends_a_comment_or_string(text: str) -> None:
    safe = comment_text(text)
    for token in ("*/", "/*", '"', "\\", "??", "\n", "\r"):
        assert token not in safe
    assert all(unicodedata.category(ch)[0] != "C" and unicodedata.category(ch) not in ("Zl", "Zp") for ch in safe)
    assert comment_text(safe) == safe

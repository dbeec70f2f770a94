"""spec/five_sector.yaml: the paper's rule base on five sectors (scripts/derive_sectors.py).
It is up to date with its generator, passes every check, decides exactly as the paper spec on
every sensor sequence, and the simulator runs it to the paper spec's very actions."""

from __future__ import annotations

import json
import subprocess
import sys
from functools import cache
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.conftest import PAPER, ROOT
from tests.support.compile import missing_compilers
from wallspec.codegen.c.target import NativeLibrary, build_c
from wallspec.codegen.generate import render_all
from wallspec.codegen.python.target import PythonModule, load_python
from wallspec.sim.controllers import controller, robot_from_spec
from wallspec.sim.run import simulate
from wallspec.sim.world import builtin_world
from wallspec.spec import Spec, SpecError, load, semantics
from wallspec.verify.checks import run_checks
from wallspec.verify.conformance import run_vectors

FIVE = ROOT / "spec" / "five_sector.yaml"
GENERATOR = ROOT / "scripts" / "derive_sectors.py"
# The paper's sensor -> the five sensors whose union it is.
UNION = {"front": ("front",), "left": ("front_left", "left"), "right": ("front_right", "right")}


@cache
def _five() -> Spec:
    return load(FIVE)


@pytest.fixture
def five() -> Spec:
    return _five()


def test_derived_file_is_up_to_date() -> None:
    run = subprocess.run(
        [sys.executable, str(GENERATOR), "--check", str(PAPER.relative_to(ROOT)), str(FIVE.relative_to(ROOT))],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr


def test_every_check_is_proved(five: Spec, paper: Spec) -> None:
    results = run_checks(five)
    # The same checks as the paper's, but for the coverage the paper declares and this spec does not.
    assert [r.name for r in results] == [r.name for r in run_checks(paper) if r.name != "sectors_cover_circle"]
    assert all(r.passed for r in results), [(r.name, r.status, r.message) for r in results]


def test_shape(five: Spec, paper: Spec) -> None:
    assert [s.name for s in five.sensors] == ["front", "front_left", "left", "right", "front_right"]
    assert len(five.states) == 32 and len(five.table) == 32 * 32
    fx = sum(cell.value == "fx" for cell in five.table.values())
    assert fx > sum(cell.value == "fx" for cell in paper.table.values()) == 15
    assert five.motion is not None and five.motion.sides["cw"].sensors == ("left", "front_left")


def _paper_flags(five: Spec, paper: Spec, flags: tuple[bool, ...]) -> tuple[bool, ...]:
    by_name = dict(zip((s.name for s in five.sensors), flags, strict=True))
    return tuple(any(by_name[p] for p in UNION[s.name]) for s in paper.sensors)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(*[st.booleans()] * 5), max_size=60))
def test_decides_as_the_paper_on_every_sequence(paper: Spec, scans: list[tuple[bool, ...]]) -> None:
    five = _five()
    ks5 = [semantics.classify(five, flags) for flags in scans]
    ks3 = [semantics.classify(paper, _paper_flags(five, paper, flags)) for flags in scans]
    assert 0 not in ks5 and 0 not in ks3
    c5, c3 = semantics.Controller(five), semantics.Controller(paper)
    for k5, k3 in zip(ks5, ks3, strict=True):
        assert c5.step(k5) == c3.step(k3)
        assert c5.fx == c3.fx


def test_invalid_state_is_handled_alike(five: Spec, paper: Spec) -> None:
    c5, c3 = semantics.Controller(five), semantics.Controller(paper)
    assert c5.run([2, 0, 33, 2, 5]) == c3.run([2, 0, 9, 2, 3])


def test_simulated_actions_equal_the_papers(five: Spec, paper: Spec, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    world = builtin_world("simple_room")
    digests = [
        simulate(
            world, robot_from_spec(s), controller("python", s), impl="python", seed=0, max_time_s=60
        ).actions_sha256
        for s in (paper, five)
    ]
    assert digests[0] == digests[1]


def test_side_also_names_known_sensors_once(tmp_path: Path) -> None:
    text = FIVE.read_text(encoding="utf-8")
    for also, words in (("[front_left, nose]", "unknown sensor 'nose'"), ("[left]", "listed twice")):
        bad = tmp_path / "bad.yaml"
        bad.write_text(text.replace("also: [front_left]", f"also: {also}"), encoding="utf-8")
        with pytest.raises(SpecError) as caught:
            load(bad)
        assert any(words in p.what for p in caught.value.problems), str(caught.value)


def test_side_union_is_sought_in_perception(five: Spec, paper: Spec) -> None:
    """A wall seen only in front_left is the cw side's nearest return, as in the paper's left."""
    ranges = [semantics.RANGE_NONE] * 360
    ranges[40] = 500  # 40 deg: front_left here, left in the paper
    ranges[100] = 900
    p5 = semantics.perceive(five, ranges, 0, 1000)
    p3 = semantics.perceive(paper, ranges, 0, 1000)
    assert p5.side_mm == p3.side_mm == {"left": 500, "right": semantics.RANGE_NONE}
    assert p5.side_mdeg == p3.side_mdeg
    for fx in (0, -1):
        for action in (a.code for a in paper.actions):
            assert semantics.command(five, fx, action, p5) == semantics.command(paper, fx, action, p3)


def test_generated_targets_run_their_vectors(five: Spec, tmp_path: Path) -> None:
    """The side's `also` sectors reach the generated perception: Python and C agree with the
    reference on the spec's own vectors."""
    tree = tmp_path / "generated"
    for rel, data in render_all(five).items():
        (tree / rel).parent.mkdir(parents=True, exist_ok=True)
        (tree / rel).write_bytes(data)
    vectors = json.loads((tree / "vectors.json").read_text())
    assert run_vectors(PythonModule(load_python(five, tree)), vectors) == []
    if missing_compilers():
        pytest.skip(f"not installed: {', '.join(missing_compilers())}")
    assert run_vectors(NativeLibrary("c", build_c(five, tree, tmp_path / "build"), five), vectors) == []


def test_generated_comments_name_the_prefix_and_every_searched_sector(five: Spec) -> None:
    """No comment speaks of the paper's wf_ functions, and a side's field names all the sectors
    its nearest return is sought in."""
    import re

    files = {rel: data.decode() for rel, data in render_all(five).items() if rel.endswith((".h", ".c", ".rs", ".py"))}
    assert files
    for rel, text in files.items():
        assert not re.search(r"\bwf_[a-z]", text), rel
    header = files["c/wallfollow5.h"]
    assert "nearest valid return in the left and front_left sectors (cw side)" in header
    assert "Nearest valid return in the right and front_right sectors (ccw side)" in files["rust/src/lib.rs"]

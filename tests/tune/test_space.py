"""The search space: encoded constraints, mirror pairing, and the spec writer."""

from __future__ import annotations

from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from tests.conftest import PAPER
from wallspec.spec import Spec, load
from wallspec.tune.edit import write_spec
from wallspec.tune.search import prove
from wallspec.tune.space import Candidate, Entry, Space, base_entries


def _random(space: Space, data: st.DataObject) -> Candidate:
    actions = tuple(data.draw(st.sampled_from(o.allowed)) for o in space.orbits)
    values = tuple(data.draw(st.integers(0, len(a.values) - 1)) for a in space.axes)
    return Candidate(actions, values)


def test_origin_is_the_spec(paper: Spec) -> None:
    space = Space(paper)
    assert space.assignment(space.origin()) == base_entries(paper)
    assert space.materialize(space.origin()).table == paper.table


def test_mirror_pairs_entries(paper: Spec) -> None:
    space = Space(paper)
    pairs = [o for o in space.orbits if len(o.entries) == 2]
    # 49 action cells and 30 tie-break entries; the paper's mirror pairs up almost all of them
    assert len(base_entries(paper)) == 79
    assert len(space.orbits) < 79 * 0.6
    assert ((1, 2, None), (1, 4, None)) in [o.entries for o in pairs]
    assert ((3, 1, "cw"), (3, 1, "ccw")) in [o.entries for o in pairs]


def test_invariants_prune_actions(paper: Spec) -> None:
    space = Space(paper)
    allowed = {o.entries[0]: o.allowed for o in space.orbits}
    assert "forward" not in allowed[(3, 2, None)]  # front blocked: never forward
    assert "stop" not in allowed[(1, 1, None)]  # the invalid-input action is never searched
    assert allowed[(5, 1, None)] == ("right", "left")  # front blocked: forward pruned, turns in place allowed


@settings(max_examples=8, deadline=None)
@given(st.data())
def test_every_encoded_candidate_is_proved(paper: Spec, data: st.DataObject) -> None:
    space = Space(paper)
    assert prove(space.materialize(_random(space, data))) == []


def test_unencoded_candidates_mostly_fail(paper: Spec) -> None:
    space = Space(paper, encode=False)
    origin = space.origin()
    failing = 0
    for i, orbit in enumerate(space.orbits[:12]):
        for action in orbit.allowed:
            if action != origin.actions[i]:
                actions = list(origin.actions)
                actions[i] = action
                failing += bool(prove(space.materialize(Candidate(tuple(actions), origin.values))))
    assert failing >= 10


def test_written_spec_keeps_comments_and_marks_changes(tmp_path: Path, paper: Spec) -> None:
    space = Space(paper)
    origin = space.origin()
    i = next(i for i, o in enumerate(space.orbits) if o.entries == ((1, 2, None), (1, 4, None)))
    actions = list(origin.actions)
    actions[i] = "forward"
    cand = Candidate(tuple(actions), origin.values)
    tuned = space.materialize(cand)
    edits: dict[Entry, tuple[str, str]] = {(1, 2, None): ("left", "forward"), (1, 4, None): ("right", "forward")}
    text = write_spec(PAPER.read_text(encoding="utf-8"), tuned, edits, {}, {e: "candidate 3" for e in edits})
    out = tmp_path / "best.yaml"
    out.write_text(text, encoding="utf-8")
    lines = text.splitlines()
    original = PAPER.read_text(encoding="utf-8").splitlines()
    assert len(lines) == len(original)
    changed = [(a, b) for a, b in zip(original, lines, strict=True) if a != b]
    row = "    1: [forward, forward, fx, forward, left, right, fx, fx]  # tuned: k1=2 was left (candidate 3); "
    assert changed[0][1] == row + "k1=4 was right (candidate 3)"
    assert all("Fig. 29" in b and "contradicts" in b for _, b in changed[1:])  # they narrate k=1, k1=2: left
    loaded = load(out)
    assert loaded.table[(1, 2)].value == "forward"
    from wallspec.verify.checks import run_checks

    assert all(r.passed for r in run_checks(loaded))


def _with_tunable(tmp_path: Path, block: str) -> Path:
    path = tmp_path / "tunable.yaml"
    path.write_text(PAPER.read_text(encoding="utf-8") + "\ntunable:\n" + block, encoding="utf-8")
    return path


def test_a_sector_edge_moves_with_its_neighbour_and_its_mirror(tmp_path: Path) -> None:
    spec = load(_with_tunable(tmp_path, (
        "  - {param: sensing.threshold_m, min: 0.5, max: 0.9, step: 0.1}\n"
        "  - {param: left.from_deg, min: 15, max: 35, step: 10}\n"
        "  - {param: right.to_deg, min: -35, max: -15, step: 10}\n"  # left.from_deg's mirror: one axis
    )))
    space = Space(spec)
    assert [(a.param, a.ties, a.values) for a in space.axes] == [
        ("sensing.threshold_m", (), (0.5, 0.6, 0.7, 0.8, 0.9)),
        ("left.from_deg", (("front.from_deg", -1), ("front.to_deg", 1), ("right.to_deg", -1)), (15.0, 25.0, 35.0)),
    ]
    assert space.origin().values == (2, 1)  # the spec's 0.7 m and 25 deg
    moved = Candidate(space.origin().actions, (0, 2))
    tuned = space.materialize(moved)
    assert tuned.threshold_m == 0.5
    assert [(s.name, s.from_deg, s.to_deg) for s in tuned.sensors] == [
        ("front", -35.0, 35.0), ("left", 35.0, 180), ("right", -180, -35.0)
    ]
    assert space.changed_codes(space.origin(), moved) is None  # a parameter: no run can be reused
    assert prove(tuned) == []  # the front widens with the sides: no gap, no overlap
    # Unencoded, the edge moves alone and leaves the gaps the paper declares it has not.
    loose = Space(spec, encode=False)
    assert [a.ties for a in loose.axes] == [(), (), ()]
    assert prove(loose.materialize(Candidate(loose.origin().actions, (0, 2, 1)))) == ["sectors_cover_circle"]


def test_bad_tunable_is_one_line_with_position(tmp_path: Path) -> None:
    from wallspec.spec import SpecError

    for block, what in (
        ("  - {param: middle.from_deg, min: 0, max: 1, step: 1}\n", "unknown sensor 'middle'"),
        ("  - {param: sensing.threshold_m, min: 0.9, max: 0.5, step: 0.1}\n", "range 0.9..0.5 is empty"),
        ("  - {param: sensing.threshold_m, min: 0.1, max: 0.9, step: 0.1}\n", "below the robot's clearance 0.23 m"),
        ("  - {param: sensing.threshold_m, min: 0.3, max: 0.6, step: 0.1}\n", "is 0.7 m (line 27), outside"),
    ):
        try:
            load(_with_tunable(tmp_path, block))
        except SpecError as e:
            assert len(e.problems) == 1
            text = str(e.problems[0])
            assert what in text and "tunable.yaml:" in text and " — " in text
        else:
            raise AssertionError(f"{block!r} loaded")

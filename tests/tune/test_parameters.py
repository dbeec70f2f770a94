"""The motion law's parameters in a tune: the space moves them, a move keeps the law's spacing
(follow distance >= clearance, engage above it, centring >= follow + clearance) where the grids
allow, a candidate that breaks it is rejected by the proofs before any simulation, best.yaml
writes them, and the committed tune inputs are the specs they name plus a `tunable:` block."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import TypeVar

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.conftest import PAPER, ROOT
from wallspec.sim.campaign import Faults
from wallspec.spec import Spec, load
from wallspec.tune.edit import write_spec
from wallspec.tune.evaluate import Evaluator
from wallspec.tune.history import History
from wallspec.tune.search import Search, prove
from wallspec.tune.space import Entry, Space
from wallspec.verify.checks import TUNE_GATE, run_checks

T = TypeVar("T")
R = TypeVar("R")
TUNE_INPUTS = {
    ROOT / "spec" / "tune" / "paper_distance.yaml": PAPER,
    ROOT / "spec" / "tune" / "five_sector_distance.yaml": ROOT / "spec" / "five_sector.yaml",
}
CLEARANCE_MM = 230  # the paper spec's safety defaults: radius 0.18 m + margin 0.05 m


class NeverSimulates:
    """An executor that fails the test if anything is sent to simulation."""

    description = "none"

    def map(self, fn: Callable[[T], R], items: Iterable[T]) -> Iterator[R]:
        raise AssertionError(f"simulated: {list(items)}")

    def close(self) -> None:
        pass


def _spec(tmp_path: Path, *, centre: float, engage: float, tunable: str) -> Spec:
    """The paper spec with the centring and engage distances given and a `tunable:` block."""
    text = PAPER.read_text(encoding="utf-8")
    text = text.replace("  engage_below_m: 1.5 ", f"  engage_below_m: {engage} ")
    text = text.replace("  centre_below_m: 1.4 ", f"  centre_below_m: {centre} ")
    path = tmp_path / "distances.yaml"
    path.write_text(text + "\ntunable:\n" + tunable, encoding="utf-8")
    return load(path)


FOLLOW = "  - {param: motion.follow_distance_m, min: 0.3, max: 0.9, step: 0.1}\n"
CENTRE = "  - {param: motion.centre_below_m, min: 0.6, max: 1.6, step: 0.1}\n"
ENGAGE = "  - {param: motion.engage_below_m, min: 0.8, max: 2.0, step: 0.1}\n"


def _distances(spec: Spec) -> tuple[float, float, float]:
    assert spec.motion is not None
    return spec.motion.follow_distance_m, spec.motion.engage_below_m, spec.motion.centre_below_m


def _keeps_the_spacing(spec: Spec) -> bool:
    """The law's spacing, from the spec's values in whole millimetres (as the targets use them)."""
    follow, engage, centre = (round(v * 1000) for v in _distances(spec))
    return follow >= CLEARANCE_MM and engage > follow and centre >= follow + CLEARANCE_MM


def test_the_tune_inputs_are_their_specs_with_a_tunable_block() -> None:
    for tune_input, source in TUNE_INPUTS.items():
        text = tune_input.read_text(encoding="utf-8")
        body = source.read_text(encoding="utf-8").split("\n", 1)[1]  # below the schema line
        head, found, tail = text.partition(body)
        assert found and head.startswith("# yaml-language-server: $schema=../schema.json\n"), tune_input
        assert tail.lstrip("\n").startswith("#") and "\ntunable:\n" in tail, tune_input
        spec = load(tune_input)
        assert prove(spec) == [], tune_input
        assert {"motion.follow_distance_m", "sensing.threshold_m", "front.to_deg"} <= {t.param for t in spec.tunable}
        follow = next(t for t in spec.tunable if t.param == "motion.follow_distance_m")
        threshold = next(t for t in spec.tunable if t.param == "sensing.threshold_m")
        assert (follow.min, follow.max) == (0.3, 0.7)
        assert threshold.max > follow.max  # the search can put the threshold above the distance


def test_the_space_moves_each_new_axis(tmp_path: Path) -> None:
    space = Space(load(ROOT / "spec" / "tune" / "paper_distance.yaml"))
    origin = space.origin()
    axis = {a.param: i for i, a in enumerate(space.axes)}
    moved = {param: space.materialize(space.step(origin, axis[param], way)) for param, way in (
        ("motion.follow_distance_m", -1),
        ("sensing.threshold_m", 1),
        ("motion.centre_below_m", -1),
        ("motion.engage_below_m", 1),
        ("motion.gain_distance", 1),
        ("motion.gain_bearing", -1),
        ("front.to_deg", 1),
    )}
    motion = {p: s.motion for p, s in moved.items()}
    assert _distances(moved["motion.follow_distance_m"]) == (0.65, 1.5, 1.4)
    assert moved["sensing.threshold_m"].threshold_m == 0.75
    assert _distances(moved["motion.centre_below_m"]) == (0.7, 1.5, 1.3)
    assert _distances(moved["motion.engage_below_m"]) == (0.7, 1.6, 1.4)
    assert motion["motion.gain_distance"] is not None and motion["motion.gain_distance"].gain_distance == 1.5
    assert motion["motion.gain_bearing"] is not None and motion["motion.gain_bearing"].gain_bearing == 0.75
    assert [(s.from_deg, s.to_deg) for s in moved["front.to_deg"].sensors] == [(-30, 30), (30, 180), (-180, -30)]
    assert all(prove(spec) == [] for spec in moved.values())
    assert space.step(origin, axis["motion.follow_distance_m"], 1) == origin  # 0.7 is the top of its range


def test_a_distance_move_takes_its_spacing_along(tmp_path: Path) -> None:
    space = Space(_spec(tmp_path, centre=1.0, engage=0.8, tunable=FOLLOW + CENTRE + ENGAGE))
    origin = space.origin()
    up = space.step(origin, 0, 1)
    assert _distances(space.materialize(up)) == (0.8, 0.9, 1.1)  # engage above 0.8, centre >= 0.8 + 0.23
    assert _distances(space.materialize(space.step(up, 0, 1))) == (0.9, 1.0, 1.2)
    assert _distances(space.materialize(space.step(origin, 1, -1))) == (0.6, 0.8, 0.9)  # 0.9 - 0.23: follow 0.6
    assert _distances(space.materialize(space.step(origin, 2, 1))) == (0.7, 0.9, 1.0)  # no spacing broken
    loose = Space(space.spec, encode=False)
    assert _distances(loose.materialize(loose.step(loose.origin(), 0, 1))) == (0.8, 0.8, 1.0)  # unencoded: alone


@pytest.fixture(scope="module")
def coupled(tmp_path_factory: pytest.TempPathFactory) -> Spec:
    return _spec(tmp_path_factory.mktemp("coupled"), centre=1.0, engage=0.8, tunable=FOLLOW + CENTRE + ENGAGE)


@settings(max_examples=30, deadline=None)
@given(walk=st.lists(st.tuples(st.integers(0, 2), st.sampled_from((-1, 1))), min_size=1, max_size=12))
def test_encoded_moves_keep_the_spacing_and_the_gate_rejects_the_rest(
    coupled: Spec, walk: list[tuple[int, int]]
) -> None:
    assert "motion_distances" in TUNE_GATE
    space, loose = Space(coupled), Space(coupled, encode=False)
    c, d = space.origin(), loose.origin()
    for axis, way in walk:
        c, d = space.step(c, axis, way), loose.step(d, axis, way)
        assert _keeps_the_spacing(space.materialize(c)), space.parameters(c)
        unencoded = loose.materialize(d)
        gate = {r.name: r.passed for r in run_checks(unencoded, only={"motion_distances"})}
        assert gate == {"motion_distances": _keeps_the_spacing(unencoded)}, loose.parameters(d)


def test_a_candidate_that_breaks_the_spacing_is_rejected_before_simulation(tmp_path: Path) -> None:
    # The centring distance is not tunable: nothing can follow the follow distance up.
    space = Space(_spec(tmp_path, centre=1.1, engage=1.5, tunable=FOLLOW))
    origin = space.origin()
    fine, broken = space.step(origin, 0, 1), space.step(space.step(origin, 0, 1), 0, 1)
    assert _distances(space.materialize(fine)) == (0.8, 1.5, 1.1)  # 1.1 >= 0.8 + 0.23: kept
    assert _distances(space.materialize(broken)) == (0.9, 1.5, 1.1)  # 1.1 < 0.9 + 0.23
    assert prove(space.materialize(fine)) == []
    evaluator = Evaluator(NeverSimulates(), (3,), 60.0, (Faults(),))
    search = Search(space, evaluator, History(tmp_path / "history.jsonl"), seed=1, budget=1, deadline=None)
    assert search.evaluate(broken, None, 0) is None
    record = search.history.records[broken.key()]
    assert (record["proof"], record["failed_checks"]) == ("failed", ["motion_distances"])
    assert "outcomes" not in record and search.stats.rejected == 1


def test_best_yaml_writes_the_motion_and_sensing_parameters(tmp_path: Path) -> None:
    source = ROOT / "spec" / "tune" / "paper_distance.yaml"
    space = Space(load(source))
    axis = {a.param: i for i, a in enumerate(space.axes)}
    c = space.step(space.step(space.origin(), axis["motion.follow_distance_m"], -1), axis["sensing.threshold_m"], 1)
    changed = {"motion.follow_distance_m": (0.7, 0.65), "sensing.threshold_m": (0.7, 0.75)}
    evidence: dict[Entry | str, str] = dict.fromkeys(changed, "c 2")
    text = write_spec(source.read_text(encoding="utf-8"), space.materialize(c), {}, changed, evidence)
    out = tmp_path / "best.yaml"
    out.write_text(text, encoding="utf-8")
    tuned = load(out)
    assert tuned.threshold_m == 0.75 and _distances(tuned)[0] == 0.65
    notes = [line for line in text.splitlines() if "tuned: was 0.7 (c 2)" in line]
    assert [line.split(":")[0].strip() for line in notes] == ["threshold_m", "follow_distance_m"]
    assert prove(tuned) == []

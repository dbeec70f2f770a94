"""The generated Python float perception (perceive_ex) codes only each sector's nearest reading;
it must give exactly the percept of perceive_mm on every reading's range code, which is what the
C and Rust targets compute. Property tests on scans made to be hard: readings on both sides of a
millimetre boundary (ties in code with different floats), dropouts, no returns, any scan shape."""

from __future__ import annotations

import math
from collections.abc import Sequence
from types import ModuleType

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.conftest import PAPER, ROOT
from wallspec.codegen.generate import render_all
from wallspec.codegen.python.target import load_python
from wallspec.spec import Spec, load, semantics

SPECS = {"paper": PAPER, "five_sector": ROOT / "spec" / "five_sector.yaml"}


@pytest.fixture(scope="module", params=sorted(SPECS))
def spec(request: pytest.FixtureRequest) -> Spec:
    return load(SPECS[request.param])


@pytest.fixture(scope="module")
def module(spec: Spec, tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    tree = tmp_path_factory.mktemp(spec.name)
    for rel, data in render_all(spec).items():
        (tree / rel).parent.mkdir(parents=True, exist_ok=True)
        (tree / rel).write_bytes(data)
    return load_python(spec, tree)


def _near_boundary(code: int, ulps: int, upper: bool) -> float:
    """A reading a few ulps from the edge between code - 1 and code (or code and code + 1)."""
    r = (code + (0.5 if upper else -0.5)) / 1000.0
    for _ in range(abs(ulps)):
        r = math.nextafter(r, math.inf if ulps > 0 else 0.0)
    return r


readings = st.one_of(
    st.sampled_from([0.0, -0.0, -1.0, math.nan, math.inf, -math.inf, 5e-324, 1e-4, 0.0005, 65.5345, 65.535, 1e9]),
    st.builds(_near_boundary, st.integers(1, 3000), st.integers(-3, 3), st.booleans()),
    st.builds(_near_boundary, st.integers(65530, 65535), st.integers(-3, 3), st.booleans()),
    st.floats(0.0, 10.0),
    st.floats(allow_nan=True, allow_infinity=True),
)
# Few distinct values per scan, so that many beams tie in code while differing as floats.
scans = st.lists(readings, min_size=1, max_size=6).flatmap(
    lambda pool: st.lists(st.sampled_from(pool), max_size=400)
)
angles = st.one_of(
    st.floats(-10.0, 10.0),
    st.sampled_from([0.0, -math.pi, math.pi, 2 * math.pi / 360, -2 * math.pi / 360, math.nan, 1e12]),
)


def _expected(module: ModuleType, ranges: Sequence[float], angle_min: float, angle_increment: float) -> tuple[int, ...]:
    codes = [module.range_code(float(r)) for r in ranges]
    return tuple(module.perceive_mm(codes, module.angle_code(angle_min), module.angle_code(angle_increment)))


@settings(max_examples=400, deadline=None)
@given(ranges=scans, angle_min=angles, angle_increment=angles)
def test_float_perception_is_the_integer_one_on_the_codes(
    module: ModuleType, ranges: list[float], angle_min: float, angle_increment: float
) -> None:
    got = tuple(module.perceive_ex(ranges, angle_min, angle_increment))
    assert got == _expected(module, ranges, angle_min, angle_increment)


@settings(max_examples=200, deadline=None)
@given(ranges=scans, angle_min=angles)
def test_a_360_beam_scan_agrees_with_the_reference_semantics(
    spec: Spec, module: ModuleType, ranges: list[float], angle_min: float
) -> None:
    """360 beams, every sector full: the spec's reference semantics."""
    scan = (ranges * (360 // max(len(ranges), 1) + 1))[:360] if ranges else []
    want = semantics.perceive_scan(spec, scan, angle_min, 2 * math.pi / 360)
    sides = semantics.side_sensors(spec)
    assert tuple(module.perceive_ex(scan, angle_min, 2 * math.pi / 360)) == (
        want.k,
        *[v for name in sides for v in (want.side_mm[name], want.side_mdeg[name])],
        *([] if want.clear_mm is None else [want.clear_mm]),  # the guard's free travel, with a guard
    )


def test_readings_of_other_number_types_are_taken_as_floats(module: ModuleType) -> None:
    """numpy float32 (a LaserScan's ranges), float64 and ints perceive as their float values."""
    rng = np.random.default_rng(7)
    scan = rng.uniform(0.2, 3.0, 360).astype(np.float32)
    scan[::13] = np.nan
    scan[::29] = np.inf
    want = _expected(module, scan.tolist(), -math.pi, 2 * math.pi / 360)
    assert want[0] != 1  # something is near: the case is not trivial
    assert tuple(module.perceive_ex(scan, -math.pi, 2 * math.pi / 360)) == want
    assert tuple(module.perceive_ex(scan.astype(np.float64), -math.pi, 2 * math.pi / 360)) == want
    ints = [1, 0, 2, -1] * 90
    assert tuple(module.perceive_ex(ints, 0.0, 0.0175)) == _expected(module, ints, 0.0, 0.0175)


def test_the_first_beam_of_the_nearest_code_gives_the_bearing(module: ModuleType) -> None:
    """Two readings with the same millimetre code: the earlier beam's bearing, though the later
    one is nearer as a float."""
    ranges = [math.inf] * 360
    ranges[100] = 0.6004  # 600 mm, left side in both specs
    ranges[120] = 0.6001  # 600 mm too, nearer as a float
    percept = module.perceive_ex(ranges, 0.0, 2 * math.pi / 360)
    assert (percept.left_mm, percept.left_mdeg) == (600, 100000)


def _largest_with_code(code: int) -> float:
    """The largest float the reference semantics codes as at most ``code``, walked ulp by ulp
    from below the millimetre edge."""
    r = (code + 0.5) / 1000.0
    for _ in range(8):
        r = math.nextafter(r, 0.0)
    assert semantics.range_code(r) <= code
    while semantics.range_code(math.nextafter(r, math.inf)) <= code:
        r = math.nextafter(r, math.inf)
    return r


@settings(max_examples=300, deadline=None)
@given(code=st.integers(1, semantics.RANGE_NONE - 1), nearer_ulps=st.integers(1, 10**6))
def test_a_reading_at_the_top_of_a_code_ties_with_a_nearer_one(module: ModuleType, code: int, nearer_ulps: int) -> None:
    """The first beam reads the largest float of a code, a later one a smaller float of the same
    code: the bearing is the first beam's."""
    top = _largest_with_code(code)
    nearer = max(top - nearer_ulps * (math.nextafter(top, math.inf) - top), (code - 0.5) / 1000.0)
    if semantics.range_code(nearer) != code:
        nearer = math.nextafter(nearer, math.inf)
    assert semantics.range_code(nearer) == code == semantics.range_code(top)
    ranges = [math.inf] * 360
    ranges[100], ranges[120] = top, nearer  # both on the left side of both specs
    percept = module.perceive_ex(ranges, 0.0, 2 * math.pi / 360)
    assert (percept.left_mm, percept.left_mdeg) == (code, 100000)


def test_the_top_of_every_code_is_found(module: ModuleType) -> None:
    """Every code from 1 mm to the last before no-return: the helper's reading is coded at most
    the code, and the next float up is coded above it."""
    top = module._largest_range_coded_at_most
    for code in range(1, semantics.RANGE_NONE):
        r = top(code)
        assert semantics.range_code(r) <= code < semantics.range_code(math.nextafter(r, math.inf)), code


def test_float32_readings_and_angles_are_worked_in_double(module: ModuleType) -> None:
    """A numpy float32 angle or range codes as its value widened to double, as the Rust target's
    f32 API and the reference semantics do; numpy would otherwise compute in float32."""
    rng = np.random.default_rng(3)
    for value in rng.uniform(-4.0, 4.0, 2000).astype(np.float32):
        wide = float(value)
        assert module.angle_code(value) == module.angle_code(wide) == semantics.angle_code(value)
        assert module.range_code(abs(value)) == module.range_code(abs(wide)) == semantics.range_code(abs(value))
    angle_min, increment = np.float32(0.43632358), np.float32(2 * math.pi / 3)
    scan = [0.5, 3.0, 3.0]
    wide = module.perceive_ex(scan, float(angle_min), float(increment))
    assert module.perceive_ex(scan, angle_min, increment) == wide

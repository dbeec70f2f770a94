"""The ray casters (numpy and compiled) against pymunk, and the scan as the generated perception sees it."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Literal, Protocol

import numpy as np
import pymunk
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from tests.sim.conftest import paper_robot, paper_spec
from wallspec.sim.controllers import controller
from wallspec.sim.geometry import point_in_polygon, point_segment_distances
from wallspec.sim.lidar import Lidar, LidarConfig, RayCaster, beam_angles_deg, scan_angles, sector_beams
from wallspec.sim.lidar import pymunk_scan as lidar_pymunk_scan
from wallspec.sim.lidar_native import NativeCaster, native_library
from wallspec.sim.robot import Sector
from wallspec.sim.world import WALL_RADIUS_M, World, builtin_world, parse_world

PAPER_SECTORS = paper_robot().sectors

RANGE = 10.0
BEAMS = 360

WORLD = parse_world(
    """
name: mixed
walls:
  - [[0, 0], [10, 0], [10, 4], [5, 4], [5, 8], [0, 8]]
  - [[3, 2], [4, 2], [4, 2.5], [3, 2.5]]
  - [[6, 1], [7, 3], [8, 1.5]]
segments:
  - [[1, 7], [2, 6], [3, 7]]
  - [[0, 5], [1.5, 5]]
start: {x: 0.6, y: 2.0, heading_deg: 90}
"""
)


def pymunk_space(world: World, radius: float = WALL_RADIUS_M) -> pymunk.Space:
    space = pymunk.Space()
    for ax, ay, bx, by in world.wall_segments().tolist():
        space.add(pymunk.Segment(space.static_body, (ax, ay), (bx, by), radius))
    return space


def pymunk_scan(space: pymunk.Space, x: float, y: float, heading: float) -> np.ndarray:
    return lidar_pymunk_scan(space, x, y, heading, BEAMS, RANGE)


def in_free_space(world: World, x: float, y: float, margin: float) -> bool:
    if not point_in_polygon((x, y), world.boundary):
        return False
    if any(point_in_polygon((x, y), o) for o in world.obstacles):
        return False
    d = point_segment_distances(np.array([[x, y]]), world.wall_segments()).min()
    return bool(d > WALL_RADIUS_M + margin)


def off_wall_lines(world: World, x: float, y: float) -> bool:
    """True unless (x, y) lies within the wall radius of a wall's *infinite* centre line.

    There, beyond the end of a wall, chipmunk's segment query takes a shortcut: it only tests
    the end caps when the ray does not pass between the two ends of the near face, so a ray
    that enters the capsule through its cap but then crosses the face line is reported at the
    face line.  Our caster reports the true entry through the cap."""
    seg = world.wall_segments()
    ex, ey = seg[:, 2] - seg[:, 0], seg[:, 3] - seg[:, 1]
    d = np.abs((x - seg[:, 0]) * ey - (y - seg[:, 1]) * ex) / np.hypot(ex, ey)
    return bool(np.all(d > WALL_RADIUS_M + 1e-6))


def beam_through_a_vertex(world: World, x: float, y: float, heading: float) -> bool:
    v = world.wall_segments().reshape(-1, 2)
    bearing = np.arctan2(v[:, 1] - y, v[:, 0] - x) - heading
    units = bearing * BEAMS / (2 * math.pi)
    return bool(np.any(np.abs(units - np.round(units)) < 1e-6))


def assert_agrees(ours: np.ndarray, ref: np.ndarray) -> None:
    assert np.array_equal(np.isfinite(ours), np.isfinite(ref))
    fin = np.isfinite(ref)
    assert np.max(np.abs(ours[fin] - ref[fin]), initial=0.0) <= 1e-9


class Caster(Protocol):
    def cast(self, x: float, y: float, heading: float) -> np.ndarray: ...


def compiled(caster: RayCaster) -> NativeCaster:
    lib = native_library()
    assert lib is not None, "the compiled caster does not build: is a C compiler installed?"
    return NativeCaster(caster, lib)


SPACE = pymunk_space(WORLD)
SPACE_THIN = pymunk_space(WORLD, radius=0.0)
NUMPY_CASTERS = {
    "from_world": RayCaster.from_world(WORLD, WALL_RADIUS_M, BEAMS, RANGE),
    "from_segments": RayCaster.from_segments(WORLD.wall_segments(), WALL_RADIUS_M, BEAMS, RANGE),
}
CASTERS: dict[str, Caster] = {
    **NUMPY_CASTERS,
    **{f"{kind}, compiled": compiled(c) for kind, c in NUMPY_CASTERS.items()},
}
THIN_NUMPY = RayCaster.from_world(WORLD, 0.0, BEAMS, RANGE)
THIN: dict[str, Caster] = {"numpy": THIN_NUMPY, "compiled": compiled(THIN_NUMPY)}


@pytest.mark.parametrize("kind", sorted(CASTERS))
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(
    x=st.floats(0.0, 10.0),
    y=st.floats(0.0, 8.0),
    heading=st.floats(-4 * math.pi, 4 * math.pi),
)
def test_caster_matches_pymunk_segment_query(kind: str, x: float, y: float, heading: float) -> None:
    assume(in_free_space(WORLD, x, y, margin=0.05))
    assume(off_wall_lines(WORLD, x, y))
    assert_agrees(CASTERS[kind].cast(x, y, heading), pymunk_scan(SPACE, x, y, heading))


@pytest.mark.parametrize("kind", sorted(THIN))
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(
    x=st.floats(0.0, 10.0),
    y=st.floats(0.0, 8.0),
    heading=st.floats(-4 * math.pi, 4 * math.pi),
)
def test_caster_matches_pymunk_for_zero_radius_walls(kind: str, x: float, y: float, heading: float) -> None:
    assume(in_free_space(WORLD, x, y, margin=0.05))
    # A beam exactly through a wall corner grazes it: which side it falls on is a matter of
    # rounding (chipmunk and we may differ), so such poses are not compared.
    assume(not beam_through_a_vertex(WORLD, x, y, heading))
    assert_agrees(THIN[kind].cast(x, y, heading), pymunk_scan(SPACE_THIN, x, y, heading))


@pytest.mark.parametrize("kind", ["from_world", "from_world, compiled"])
def test_cap_entry_beyond_a_wall_end(kind: str) -> None:
    # On the extension of the thin wall (1, 7) -> (2, 6): the beam along it enters the wall
    # through its round end cap at (1, 7), 0.2 * sqrt(2) ... minus the radius away.
    x, y = 0.75, 7.25
    r = CASTERS[kind].cast(x, y, 0.0)
    assert r[315] == pytest.approx(math.hypot(0.25, 0.25) - WALL_RADIUS_M, abs=1e-12)
    assert r[314] < math.hypot(0.25, 0.25)  # pymunk reports 1.146 m here (the face line)


@pytest.mark.parametrize("kind", ["numpy", "compiled"])
@pytest.mark.parametrize("name", ["corners", "irregular", "central_wall", "complex_room"])
def test_caster_matches_pymunk_in_builtin_worlds(name: str, kind: str) -> None:
    world = builtin_world(name)
    space = pymunk_space(world)
    numpy_caster = RayCaster.from_world(world, WALL_RADIUS_M, BEAMS, RANGE)
    caster: Caster = numpy_caster if kind == "numpy" else compiled(numpy_caster)
    rng = np.random.default_rng(7)
    lo = np.min(world.boundary, axis=0)
    hi = np.max(world.boundary, axis=0)
    done = 0
    while done < 15:
        x, y = rng.uniform(lo, hi)
        if not in_free_space(world, x, y, margin=0.2) or not off_wall_lines(world, x, y):
            continue
        h = float(rng.uniform(-math.pi, math.pi))
        assert_agrees(caster.cast(x, y, h), pymunk_scan(space, x, y, h))
        done += 1


@pytest.mark.parametrize("kind", ["numpy", "compiled"])
def test_out_of_range_is_inf(kind: str) -> None:
    world = parse_world(
        "name: big\nwalls:\n  - [[0, 0], [30, 0], [30, 30], [0, 30]]\nstart: {x: 1, y: 15, heading_deg: 0}\n"
    )
    numpy_caster = RayCaster.from_world(world, WALL_RADIUS_M, BEAMS, RANGE)
    caster: Caster = numpy_caster if kind == "numpy" else compiled(numpy_caster)
    r = caster.cast(1.0, 15.0, 0.0)
    assert np.isinf(r[0])  # 29 m ahead, beyond range
    assert r[180] == pytest.approx(1.0 - WALL_RADIUS_M)


# ---------------------------------------------------------------------------- perception
# The closed loop perceives through the generated code of the target under test; here the
# generated Python module, fed the scan exactly as simulate() feeds it.

ANGLES = beam_angles_deg(BEAMS)


def flags_k(ranges: np.ndarray) -> int:
    ctl = controller("python", paper_spec())
    return ctl.perceive(ranges, *scan_angles(BEAMS))[0]


def test_sectors_are_by_angle_not_index_and_half_open() -> None:
    for beams in (360, 720, 90):
        ang = beam_angles_deg(beams)
        front, left, right = (ang[sector_beams(s, beams)] for s in PAPER_SECTORS)
        assert set(front) == {a for a in ang if a < 25 or a >= 335}
        assert set(left) == {a for a in ang if 25 <= a < 180}
        assert set(right) == {a for a in ang if 180 <= a < 335}  # -180 deg, straight back, is right's


def test_a_sector_between_two_beams_holds_none_and_never_crashes() -> None:
    inside = sector_beams(Sector("sliver", 10.2, 10.4), BEAMS)
    assert inside.shape == (BEAMS,) and not inside.any()  # the perception then counts it blocked


def test_inf_means_clear() -> None:
    assert flags_k(np.full(BEAMS, np.inf)) == 1  # clear


def test_near_reading_flags_its_sector_only() -> None:
    r = np.full(BEAMS, 5.0)
    r[90] = 0.5  # straight left
    assert flags_k(r) == 2  # left_wall
    r[90] = 0.7  # the threshold itself is not "closer than"
    assert flags_k(r) == 1
    r[25] = 0.3  # on the front/left boundary: the sector it starts, left
    assert flags_k(r) == 2
    r[335] = 0.3  # the start of front
    assert flags_k(r) == 5  # left_front
    r = np.full(BEAMS, 5.0)
    r[180] = 0.3  # straight back, on the left/right boundary: the sector it starts, right
    assert flags_k(r) == 4  # right_wall


@pytest.mark.parametrize("invalid", [0.0, math.nan, -1.0])
def test_invalid_beams_are_ignored(invalid: float) -> None:
    r = np.full(BEAMS, np.inf)
    r[0] = invalid
    r[100] = invalid
    assert flags_k(r) == 1


def test_sector_without_valid_beam_is_blocked() -> None:
    r = np.full(BEAMS, np.inf)
    r[sector_beams(PAPER_SECTORS[0], BEAMS)] = np.nan  # front blind
    assert flags_k(r) == 3  # front_wall
    r[sector_beams(PAPER_SECTORS[2], BEAMS)] = 0.0  # right blind too
    assert flags_k(r) == 6  # right_front


@pytest.mark.parametrize("kind", ["numpy", "compiled"])
def test_lidar_noise_is_seeded(kind: Literal["numpy", "compiled"]) -> None:
    caster = RayCaster.from_world(WORLD, WALL_RADIUS_M, BEAMS, RANGE)
    cfg = LidarConfig(noise_std_m=0.01, dropout=0.05, caster=kind)
    a = Lidar(cfg, caster, np.random.default_rng(3))
    b = Lidar(cfg, caster, np.random.default_rng(3))
    c = Lidar(cfg, caster, np.random.default_rng(4))
    for _ in range(300):  # crosses a block refill
        ra, rb, rc = a.scan(2.0, 3.0, 0.1), b.scan(2.0, 3.0, 0.1), c.scan(2.0, 3.0, 0.1)
        assert np.array_equal(ra, rb, equal_nan=True)
    assert not np.array_equal(ra, rc, equal_nan=True)
    assert np.any(ra == 0.0) or np.any(np.isnan(ra))


@pytest.mark.parametrize(("noise", "dropout"), [(0.0, 0.0), (0.01, 0.01), (0.0, 0.05), (0.02, 0.0), (0.05, 0.3)])
def test_compiled_scans_equal_numpy_scans(noise: float, dropout: float) -> None:
    # The same seed through both noise paths: the same garbage beams (0, NaN, inf) at the same
    # places and the same readings elsewhere, across block refills.
    caster = RayCaster.from_world(WORLD, WALL_RADIUS_M, BEAMS, RANGE)
    ref = Lidar(LidarConfig(noise_std_m=noise, dropout=dropout, caster="numpy"), caster, np.random.default_rng(5))
    fast = Lidar(LidarConfig(noise_std_m=noise, dropout=dropout), caster, np.random.default_rng(5))
    assert fast.compiled and not ref.compiled
    for i in range(300):
        x, y, h = 0.6 + 0.01 * i, 1.7, 0.07 * i  # clear of every wall (the box starts at y = 2)
        a, b = ref.scan(x, y, h), fast.scan(x, y, h)
        for kind in (np.isnan, np.isinf, lambda r: r == 0.0):
            assert np.array_equal(kind(a), kind(b))
        fin = np.isfinite(a)
        assert np.max(np.abs(a[fin] - b[fin]), initial=0.0) <= 1e-9


def test_without_a_compiler_the_numpy_caster_is_used(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("CC", str(tmp_path / "no-such-cc"))
    monkeypatch.setenv("WALLSPEC_CACHE_DIR", str(tmp_path / "cache"))
    native_library.cache_clear()
    try:
        assert native_library() is None
        lidar = Lidar(LidarConfig(), RayCaster.from_world(WORLD, WALL_RADIUS_M, BEAMS, RANGE), np.random.default_rng(0))
        assert not lidar.compiled
        assert np.isfinite(lidar.scan(0.6, 2.0, 0.0)).sum() > 300
    finally:
        native_library.cache_clear()

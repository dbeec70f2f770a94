"""The random room generator."""

from __future__ import annotations

import math

import numpy as np

from wallspec.sim.geometry import closed_edges, point_segment_distances
from wallspec.sim.rooms import CORRIDOR_WIDTH_M, random_room, random_room_info
from wallspec.sim.world import dump_world, parse_world, validate_world


def test_same_seed_same_room() -> None:
    assert random_room(11) == random_room(11)
    assert random_room(11) != random_room(12)


def test_rooms_are_valid_worlds() -> None:
    for seed in range(40):
        w = random_room(seed)
        assert validate_world(w) == w
        assert parse_world(dump_world(w)) == w
        size = np.ptp(np.asarray(w.boundary), axis=0)
        assert 4.0 <= size.max() <= 16.0


def test_generator_draws_every_kind_of_feature() -> None:
    outlines: set[str] = set()
    features: set[str] = set()
    obstacles: set[str] = set()
    sides: set[str] = set()
    non_right_angle = False
    for seed in range(60):
        w, info = random_room_info(seed)
        outlines.add(info.outline)
        features.update(info.features)
        obstacles.update(info.obstacles)
        sides.add(info.start_side)
        e = closed_edges(w.boundary)
        d = np.stack([e[:, 2] - e[:, 0], e[:, 3] - e[:, 1]], axis=1)
        cos = np.abs((d * np.roll(d, -1, axis=0)).sum(1)) / (np.hypot(*d.T) * np.hypot(*np.roll(d, -1, axis=0).T))
        non_right_angle |= bool(np.any((cos > 0.05) & (cos < 0.999)))
    assert outlines == {"rectangle", "l-shape", "irregular"}
    assert features == {"notch", "alcove", "corridor"}
    assert obstacles == {"near-wall", "free"}
    assert sides == {"left", "right"}
    assert non_right_angle


def test_near_wall_obstacles_leave_a_narrow_corridor() -> None:
    found = 0
    for seed in range(60):
        w, info = random_room_info(seed)
        for kind, obstacle in zip(info.obstacles, w.obstacles, strict=True):
            if kind != "near-wall":
                continue
            gap = point_segment_distances(np.asarray(obstacle), closed_edges(w.boundary)).min()
            assert CORRIDOR_WIDTH_M[0] - 1e-5 <= gap < 2 * 0.7
            found += 1
    assert found > 10


def test_start_is_next_to_a_wall_and_heads_along_it() -> None:
    for seed in range(30):
        w = random_room(seed)
        s = w.start
        d = point_segment_distances(np.array([[s.x, s.y]]), closed_edges(w.boundary))[0]
        i = int(np.argmin(d))
        assert abs(d[i] - 0.45) < 1e-4
        ax, ay, bx, by = closed_edges(w.boundary)[i]
        wall = math.atan2(by - ay, bx - ax)
        rel = (s.heading_rad - wall) % math.pi
        assert min(rel, math.pi - rel) < 1e-6

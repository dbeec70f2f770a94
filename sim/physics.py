"""The pymunk side of the simulation: static capsule walls and a dynamic circular robot.

The robot is a DYNAMIC body (a kinematic body would pass through static walls).  Before every
physics step its linear velocity is set to ``v`` along the current heading and its angular
velocity to ``omega``; the contact solver then keeps it out of the walls, so a collision is a
real contact.  Collisions are counted as contact *begin* events between the robot and any wall
segment (touching a polygon corner can begin two contacts, one per segment).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import pymunk
from pymunk._chipmunk_cffi import lib as _cp

from wallspec.sim.geometry import FloatArray


# pymunk 7 routes attribute assignment through a Python-level ``__setattr__`` (a typing aid);
# calling the property setters directly skips that frame, twice per physics step.
def _setter(name: str) -> Callable[[pymunk.Body, Any], None]:
    prop = vars(pymunk.Body)[name]
    assert isinstance(prop, property) and prop.fset is not None
    return prop.fset


_set_velocity = _setter("velocity")
_set_angular_velocity = _setter("angular_velocity")

# ``Space.step`` wraps chipmunk's cpSpaceStep in bookkeeping for shapes added or removed and
# post-step callbacks requested during a step; this simulator does neither (its one collision
# handler only counts), so :meth:`PhysicsWorld.advance` calls cpSpaceStep directly: the same
# C call, a third of the cost per physics step (pymunk is pinned, see pyproject.toml).
_space_step = _cp.cpSpaceStep

ROBOT_COLLISION_TYPE = 1
WALL_COLLISION_TYPE = 2

#: Robot mass; irrelevant to the kinematics (velocities are imposed) but needed by pymunk.
ROBOT_MASS_KG = 10.0


class PhysicsWorld:
    """Walls + robot in a pymunk space stepped at a fixed rate."""

    def __init__(
        self,
        segments: FloatArray,
        wall_radius: float,
        robot_radius: float,
        start: tuple[float, float, float],
        physics_hz: float,
    ) -> None:
        if physics_hz <= 0:
            raise ValueError("physics_hz must be > 0")
        self.dt = 1.0 / physics_hz
        space = pymunk.Space()
        space.gravity = (0.0, 0.0)
        # Chipmunk's default slop (0.1 length units) would let the robot sink 10 cm into a wall,
        # and its default bias (10 % of an overlap fixed per 1/60 s) about 3 cm when the robot
        # keeps driving into one; fixing half of it per step keeps that under 1 cm.
        space.collision_slop = 0.0005
        space.collision_bias = 0.5**physics_hz
        space.iterations = 10
        for ax, ay, bx, by in segments.tolist():
            wall = pymunk.Segment(space.static_body, (ax, ay), (bx, by), wall_radius)
            wall.collision_type = WALL_COLLISION_TYPE
            wall.friction = 0.0
            wall.elasticity = 0.0
            space.add(wall)
        body = pymunk.Body(ROBOT_MASS_KG, pymunk.moment_for_circle(ROBOT_MASS_KG, 0.0, robot_radius))
        body.position = (start[0], start[1])
        body.angle = start[2]
        shape = pymunk.Circle(body, robot_radius)
        shape.collision_type = ROBOT_COLLISION_TYPE
        shape.friction = 0.0
        shape.elasticity = 0.0
        space.add(body, shape)
        self.collisions = 0
        space.on_collision(ROBOT_COLLISION_TYPE, WALL_COLLISION_TYPE, begin=self._on_begin)
        self.space = space
        self.body = body
        self.steps = 0

    def _on_begin(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        self.collisions += 1

    def advance(self, v: float, omega: float, n_steps: int) -> None:
        """Hold the command (v, omega) for ``n_steps`` physics steps."""
        body, dt = self.body, self.dt
        space = self.space._space
        set_velocity, set_angular_velocity, step = _set_velocity, _set_angular_velocity, _space_step
        if omega == 0.0 or v == 0.0:
            # The heading cannot change within the hold (no rotation commanded, and contacts
            # with a frictionless circle exert no torque), so neither does the velocity vector;
            # it is still re-imposed every step because contacts alter it.
            a = body.angle
            vel = (v * math.cos(a), v * math.sin(a)) if v != 0.0 else (0.0, 0.0)
            for _ in range(n_steps):
                set_velocity(body, vel)
                set_angular_velocity(body, omega)
                step(space, dt)
        else:
            for _ in range(n_steps):
                a = body.angle
                set_velocity(body, (v * math.cos(a), v * math.sin(a)))
                set_angular_velocity(body, omega)
                step(space, dt)
        self.steps += n_steps

    def pose(self) -> tuple[float, float, float]:
        """(x, y, heading) with the heading unwrapped (continuous since the start)."""
        p = self.body.position
        return p.x, p.y, self.body.angle

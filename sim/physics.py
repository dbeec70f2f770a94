"""The pymunk side of the simulation: static capsule walls and a dynamic circular robot.

The robot is a DYNAMIC body (a kinematic body would pass through static walls).  Before every
physics step its linear velocity is set to ``v`` along the current heading and its angular
velocity to ``omega``; the contact solver then keeps it out of the walls, so a collision is a
real contact.  Collisions are counted as contact *begin* events between the robot and any wall
segment (touching a polygon corner can begin two contacts, one per segment).
"""

from __future__ import annotations

import ctypes
import math
from typing import Any

import pymunk
from pymunk._chipmunk_cffi import ffi as _ffi
from pymunk._chipmunk_cffi import lib as _cp

from wallspec.sim.geometry import FloatArray
from wallspec.sim.lidar_native import native_library

# The hold loop calls chipmunk's C functions on the body and space pointers directly:
# pymunk 7's property setters and ``Space.step`` add Python frames (``__setattr__``, and
# bookkeeping for shapes added or removed and post-step callbacks requested during a step,
# which this simulator never does; its one collision handler only counts). Same C calls,
# about half the cost per physics step (pymunk is pinned, see pyproject.toml).
_space_step = _cp.cpSpaceStep
_set_velocity = _cp.cpBodySetVelocity
_set_angular_velocity = _cp.cpBodySetAngularVelocity
_get_angle = _cp.cpBodyGetAngle
_get_position = _cp.cpBodyGetPosition


class _HoldStruct(ctypes.Structure):
    """physics_hold.c's ph_hold_t."""

    _fields_ = [
        ("step", ctypes.c_void_p),
        ("set_velocity", ctypes.c_void_p),
        ("set_angular_velocity", ctypes.c_void_p),
        ("get_angle", ctypes.c_void_p),
        ("space", ctypes.c_void_p),
        ("body", ctypes.c_void_p),
        ("dt", ctypes.c_double),
    ]


def _address(cdata: Any) -> int:
    return int(_ffi.cast("uintptr_t", cdata))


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
        *,
        compiled: bool = True,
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
        # The hold loop in C (physics_hold.c) when it builds here; else the Python loop below.
        lib = native_library() if compiled else None
        self._hold: tuple[Any, int] | None = None
        if lib is not None:
            fns = ("cpSpaceStep", "cpBodySetVelocity", "cpBodySetAngularVelocity", "cpBodyGetAngle")
            self._hold_struct = _HoldStruct(  # kept alive: the library reads it at every hold
                *(_address(_ffi.addressof(_cp, name)) for name in fns),
                _address(space._space),
                _address(body._body),
                self.dt,
            )
            self._hold = (lib.ph_advance, ctypes.addressof(self._hold_struct))

    @property
    def compiled(self) -> bool:
        """True when the hold loop runs in C."""
        return self._hold is not None

    def _on_begin(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        self.collisions += 1

    def advance(self, v: float, omega: float, n_steps: int) -> None:
        """Hold the command (v, omega) for ``n_steps`` physics steps."""
        if self._hold is not None:
            advance, ptr = self._hold
            advance(ptr, v, omega, n_steps)
            self.steps += n_steps
            return
        body, space, dt = self.body._body, self.space._space, self.dt
        set_velocity, set_angular_velocity, step = _set_velocity, _set_angular_velocity, _space_step
        get_angle, cos, sin = _get_angle, math.cos, math.sin
        if omega == 0.0 or v == 0.0:
            # The heading cannot change within the hold (no rotation commanded, and contacts
            # with a frictionless circle exert no torque), so neither does the velocity vector;
            # it is still re-imposed every step because contacts alter it.
            a = get_angle(body)
            vel = (v * cos(a), v * sin(a)) if v != 0.0 else (0.0, 0.0)
            for _ in range(n_steps):
                set_velocity(body, vel)
                set_angular_velocity(body, omega)
                step(space, dt)
        else:
            for _ in range(n_steps):
                a = get_angle(body)
                set_velocity(body, (v * cos(a), v * sin(a)))
                set_angular_velocity(body, omega)
                step(space, dt)
        self.steps += n_steps

    def pose(self) -> tuple[float, float, float]:
        """(x, y, heading) with the heading unwrapped (continuous since the start)."""
        body = self.body._body
        p = _get_position(body)
        return p.x, p.y, _get_angle(body)

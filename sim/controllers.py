"""Controllers for the closed loop, from a spec and any of its implementations.

Perception, decision and velocity command all come from the chosen target (reference, python,
c or rust) through wallspec.codegen's targets: the simulator runs what the firmware runs. The robot's
sectors and threshold come from the spec only for fault injection and metrics.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from wallspec.codegen.c.target import NativeController
from wallspec.codegen.load import load_target
from wallspec.codegen.targets import PerceptTuple, Stepper, Target
from wallspec.sim.geometry import FloatArray
from wallspec.spec.model import Spec
from wallspec.spec.semantics import milli16

from .robot import DEFAULT_ROBOT_RADIUS_M, RobotConfig, Sector, composed_tick


def robot_from_spec(spec: Spec, radius_m: float = DEFAULT_ROBOT_RADIUS_M) -> RobotConfig:
    """The robot the spec describes: its sectors in sensor order, its threshold and its
    actions' forward speeds as the targets command them (whole mm/s)."""
    sectors = tuple(
        Sector(s.name, s.from_deg, s.to_deg if s.to_deg > s.from_deg else s.to_deg + 360.0) for s in spec.sensors
    )
    forward = tuple((a.code, milli16(a.v_mps) / 1000.0) for a in spec.actions if a.v_mps > 0)
    return RobotConfig(radius_m=radius_m, sectors=sectors, threshold_m=spec.threshold_m, forward_mps=forward)


def follow_distance(spec: Spec) -> float:
    """The distance the spec's robot keeps from the wall: the motion law's, or without one the
    obstacle threshold it turns at."""
    return spec.motion.follow_distance_m if spec.motion is not None else spec.threshold_m


def declared_motions(spec: Spec) -> dict[int, tuple[float, float]]:
    """Each action code's declared (v m/s, omega rad/s); the follow action's omega is what it
    gets with no wall near enough to steer by."""
    return {a.code: (a.v_mps, a.omega_radps) for a in spec.actions}


@dataclass
class TargetController:
    """One implementation of the spec, seen through the simulator's Controller protocol."""

    target: Target
    stepper: Stepper

    def perceive(self, ranges_m: FloatArray, angle_min: float, angle_increment: float) -> PerceptTuple:
        return self.target.perceive_scan(ranges_m, angle_min, angle_increment)

    def step(self, k: int) -> int:
        return self.stepper.step(k)

    def command(self, action: int, percept: PerceptTuple) -> tuple[float, float]:
        v_mmps, omega_mradps = self.stepper.command(action, percept)
        return v_mmps / 1000.0, omega_mradps / 1000.0

    def tick(self, ranges_m: FloatArray, angle_min: float, angle_increment: float) -> tuple[int, int, float, float]:
        """perceive, step and command of one scan; a native target does them in one foreign
        call, to the same three functions of the same library."""
        if isinstance(self.stepper, NativeController):
            k, action, v_mmps, omega_mradps = self.stepper.tick(ranges_m, angle_min, angle_increment)
            return k, action, v_mmps / 1000.0, omega_mradps / 1000.0
        return self._composed(ranges_m, angle_min, angle_increment)

    def __post_init__(self) -> None:
        self._composed = composed_tick(self)

    @property
    def k1(self) -> int:
        return self.stepper.k1

    @property
    def fx(self) -> int:
        return self.stepper.fx


def controller(
    impl: str, spec: Spec, generated: Path | None = None, build: Path | None = None
) -> TargetController:
    """A fresh controller (initial history) of implementation ``impl`` for ``spec``."""
    target = load_target(impl, spec, generated, build)
    return TargetController(target, target.controller())

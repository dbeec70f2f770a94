"""Controllers for the closed loop, from a spec and any of its implementations.

The robot's sectors, threshold and motion commands come from the spec; the decision comes
from the chosen target (reference, python, c or rust) through verify.targets.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from wallspec.spec.model import Spec
from wallspec.verify.targets import Stepper, Target, load_target

from .robot import DEFAULT_ROBOT_RADIUS_M, RobotConfig, Sector


def robot_from_spec(spec: Spec, radius_m: float = DEFAULT_ROBOT_RADIUS_M) -> RobotConfig:
    """The robot the spec describes: its sectors in sensor order, threshold and motions."""
    sectors = tuple(
        Sector(s.name, s.from_deg, s.to_deg if s.to_deg > s.from_deg else s.to_deg + 360.0) for s in spec.sensors
    )
    motions = {a.code: (a.v_mps, a.omega_radps) for a in spec.actions}
    return RobotConfig(radius_m=radius_m, sectors=sectors, threshold_m=spec.threshold_m, motions=motions)


@dataclass
class TargetController:
    """One implementation of the spec, seen through the simulator's Controller protocol."""

    target: Target
    stepper: Stepper

    def classify(self, flags: Sequence[bool]) -> int:
        return self.target.classify(flags)

    def step(self, k: int) -> int:
        return self.stepper.step(k)

    @property
    def k1(self) -> int:
        return self.stepper.k1

    @property
    def fx(self) -> int:
        return self.stepper.fx


def controller(
    impl: str, spec: Spec, generated: Path = Path("generated"), build: Path = Path("build")
) -> TargetController:
    """A fresh controller (initial history) of implementation ``impl`` for ``spec``."""
    target = load_target(impl, spec, generated, build)
    return TargetController(target, target.controller())

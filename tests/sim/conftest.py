"""Fixtures for the simulator tests: the paper spec's robot and controllers.

The closed loop is tested with the reference semantics of spec/wall_following.yaml (the
same controller every generated target is checked against), and with a constant
controller for physics tests.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache

import pytest

from tests.conftest import PAPER
from wallspec.sim.controllers import TargetController, controller, robot_from_spec
from wallspec.sim.geometry import FloatArray
from wallspec.sim.robot import Percept, RobotConfig
from wallspec.spec import Spec, load
from wallspec.spec.semantics import perceive_scan


@cache
def paper_spec() -> Spec:
    return load(PAPER)


def paper_robot() -> RobotConfig:
    return robot_from_spec(paper_spec())


FORWARD, RIGHT, LEFT = (paper_spec().code(name) for name in ("forward", "right", "left"))


class ConstantController:
    """Perceives like the rule base but always returns the same action, moving with that
    action's declared (v, omega): no wall following, a test double for the physics."""

    def __init__(self, action: int) -> None:
        self.action = action
        self.k1 = 1

    def perceive(self, ranges_m: FloatArray, angle_min: float, angle_increment: float) -> Percept:
        return (perceive_scan(paper_spec(), ranges_m, angle_min, angle_increment).k,)

    def step(self, k: int) -> int:
        self.k1 = k
        return self.action

    def command(self, action: int, percept: Percept) -> tuple[float, float]:
        chosen = next(a for a in paper_spec().actions if a.code == action)
        return chosen.v_mps, chosen.omega_radps


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers",
        "sim_lap: a full closed-loop lap (a few seconds each; spread them with pytest -n auto)",
    )


@pytest.fixture
def rule_controller() -> Callable[[], TargetController]:
    """Factory for fresh controllers of the paper spec's reference semantics."""
    return lambda: controller("reference", paper_spec())


@pytest.fixture
def constant_controller() -> Callable[[int], ConstantController]:
    """Factory for controllers that always return the given action code."""
    return ConstantController

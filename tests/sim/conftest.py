"""Fixtures for the simulator tests: the paper spec's robot and controllers.

The closed loop is tested with the reference semantics of spec/wall_following.yaml (the
same controller every generated target is checked against), and with a constant
controller for physics tests.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import cache

import pytest

from tests.conftest import PAPER
from wallspec.sim.controllers import TargetController, controller, robot_from_spec
from wallspec.sim.robot import RobotConfig
from wallspec.sim.world import builtin_world_names
from wallspec.spec import Spec, load
from wallspec.spec.semantics import classify


@cache
def paper_spec() -> Spec:
    return load(PAPER)


def paper_robot() -> RobotConfig:
    return robot_from_spec(paper_spec())


def lapping_worlds() -> list[object]:
    """The built-in worlds for tests that demand an honest lap.  With today's motion (straight
    forward, in-place turns) the irregular world's loop passes only 83 % of its outer wall,
    which is no honest lap: a strict xfail, so that it is noticed once the motion laps it."""
    reason = "passes 83 % of the outer wall with the straight-forward motion (honest lap needs 90 %)"
    return [
        pytest.param(name, marks=pytest.mark.xfail(strict=True, reason=reason)) if name == "irregular" else name
        for name in builtin_world_names()
    ]


FORWARD, RIGHT, LEFT = (paper_spec().code(name) for name in ("forward", "right", "left"))


class ConstantController:
    """Classifies like the rule base but always returns the same action."""

    def __init__(self, action: int) -> None:
        self.action = action
        self.k1 = 1

    def classify(self, flags: Sequence[bool]) -> int:
        return classify(paper_spec(), flags)

    def step(self, k: int) -> int:
        self.k1 = k
        return self.action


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

"""Fixtures for the simulator tests: the paper spec's robot and controllers.

The closed loop is tested with the reference semantics of spec/wall_following.yaml (the
same controller every generated target is checked against), and with a constant
controller for physics tests.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from functools import cache
from pathlib import Path

import pytest

from tests.conftest import PAPER
from wallspec.sim.controllers import TargetController, controller, robot_from_spec
from wallspec.sim.geometry import FloatArray
from wallspec.sim.robot import Percept, RobotConfig
from wallspec.sim.world import builtin_world_names
from wallspec.spec import Spec, load
from wallspec.spec.semantics import perceive_scan


@cache
def paper_spec() -> Spec:
    return load(PAPER)


def straight_ahead(directory: Path) -> Path:
    """The paper spec without its motion block, in ``directory``: forward drives straight
    ahead at its declared speed, no wall steers it (the motion before wall following)."""
    text = re.sub(r"^motion:\n(?: .*\n)*", "", PAPER.read_text(encoding="utf-8"), count=1, flags=re.M)
    assert "follow_action" not in text
    path = directory / "straight_ahead.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def paper_robot() -> RobotConfig:
    return robot_from_spec(paper_spec())


def lapping_worlds() -> list[object]:
    """The built-in worlds for tests that demand an honest lap: all of them."""
    return list(builtin_world_names())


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

"""Load the generated Python: ``generated/python/<name>`` imported under a name unique to its
spec, behind the :class:`~wallspec.codegen.targets.Target` interface."""

from __future__ import annotations

import importlib.util
import sys
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

import numpy as np

from wallspec.spec.model import Spec

from ..build import BuildError
from ..targets import PerceptTuple, Stepper


@dataclass(frozen=True)
class PythonModule:
    module: ModuleType
    name: str = "python"
    fx_bits: int | None = None

    def classify(self, flags: Sequence[bool]) -> int:
        return int(self.module.classify(*flags))

    def decide(self, k: int, k1: int, fx: int) -> int:
        return int(self.module.decide(k, k1, fx))

    def controller(self) -> Stepper:
        return _PythonStepper(self.module)

    def perceive(self, ranges_mm: Sequence[int], angle_min_mdeg: int, angle_increment_mdeg: int) -> PerceptTuple:
        return tuple(self.module.perceive_mm(ranges_mm, angle_min_mdeg, angle_increment_mdeg))

    def perceive_scan(self, ranges_m: Iterable[float], angle_min: float, angle_increment: float) -> PerceptTuple:
        if isinstance(ranges_m, np.ndarray):  # the simulator's scan: Python floats at once, not one by one
            ranges_m = ranges_m.tolist()
        return tuple(self.module.perceive_ex(ranges_m, angle_min, angle_increment))


class _PythonStepper:
    """The generated Controller, with the module's command_mm bound to it."""

    def __init__(self, module: ModuleType) -> None:
        self._module = module
        self._ctl = module.Controller()

    @property
    def k1(self) -> int:
        return int(self._ctl.k1)

    @k1.setter
    def k1(self, value: int) -> None:
        self._ctl.k1 = value

    @property
    def fx(self) -> int:
        return int(self._ctl.fx)

    @fx.setter
    def fx(self, value: int) -> None:
        self._ctl.fx = value

    def step(self, k: int) -> int:
        return int(self._ctl.step(k))

    def run(self, ks: Sequence[int]) -> list[int]:
        return [int(a) for a in self._ctl.run(ks)]

    def command(self, action: int, percept: PerceptTuple) -> tuple[int, int]:
        v, omega = self._module.command_mm(self._ctl, action, self._module.Percept(*percept))
        return int(v), int(omega)


def load_python(spec: Spec, generated: Path) -> ModuleType:
    """Import generated/python/<name> under a name unique to its spec hash."""
    init = generated / "python" / spec.name / "__init__.py"
    unique = f"_wallspec_{spec.name}_{spec.sha256[:12]}"
    if unique in sys.modules:
        return sys.modules[unique]
    loader_spec = importlib.util.spec_from_file_location(unique, init)
    if loader_spec is None or loader_spec.loader is None:
        raise BuildError(f"cannot import {init}", "run `wallspec generate` for the spec")
    module = importlib.util.module_from_spec(loader_spec)
    sys.modules[unique] = module
    loader_spec.loader.exec_module(module)
    return module

"""Robot parameters and the controller protocol the simulator drives.

The rule base itself lives in the spec; the simulator only needs what is declared here:

* :class:`Sector` / :class:`RobotConfig` -- the sensing sectors (for blinding one) and the
  obstacle threshold (for the coverage metric), normally built from the spec by the caller, plus
  the robot radius, which is a property of the *simulated body* and therefore owned by ``sim``
  (:data:`DEFAULT_ROBOT_RADIUS_M`).
* :class:`Controller` -- the three calls the closed loop makes once per lidar scan: perception,
  step and command, all of them the generated code of the target under test.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, TypeAlias, runtime_checkable

if TYPE_CHECKING:  # numpy stays unimported for the CLI, which reads the constants below
    from collections.abc import Callable

    from wallspec.sim.geometry import FloatArray

#: Radius of the simulated circular differential-drive robot, in metres.
#: 0.18 m is the footprint of the common round research bases (e.g. a Kobuki base is 0.176 m);
#: the paper (section 3) only says "circular chassis" with a lidar at the centre.  The lidar is
#: mounted at the body centre, so a range reading r means the body surface is r - 0.18 m away.
DEFAULT_ROBOT_RADIUS_M = 0.18

#: The simulated lidar's ordinary imperfections: Gaussian range noise and the share of beams
#: returning garbage (0, NaN or inf). Kept here, dependency-free, so the CLI can show them.
LIDAR_NOISE_M = 0.01
LIDAR_DROPOUT = 0.01

#: Simulated seconds a run may take to lap before it counts as no lap.
MAX_LAP_TIME_S = 900.0


@dataclass(frozen=True)
class Sector:
    """An angular sensing sector, in degrees counter-clockwise from the robot heading.

    A beam at angle ``a`` belongs to the sector when ``from_deg <= a < to_deg`` (half-open,
    angles compared modulo 360, as the spec's sectors), so a beam exactly on a shared boundary
    counts for the sector it starts. ``to_deg - from_deg`` must be in (0, 360].
    """

    name: str
    from_deg: float
    to_deg: float

    def __post_init__(self) -> None:
        span = self.to_deg - self.from_deg
        if not 0.0 < span <= 360.0:
            raise ValueError(f"sector {self.name!r}: to_deg - from_deg must be in (0, 360], got {span}")


@dataclass(frozen=True)
class RobotConfig:
    """What the closed loop needs about the robot besides its controller: the body radius, the
    sectors (in sensor order; a fault may blind one), the obstacle threshold (the reach of
    the wall-coverage metric) and each action code's declared forward speed (a commanded speed
    below it is the collision guard slowing the robot)."""

    radius_m: float
    sectors: tuple[Sector, ...]
    threshold_m: float
    forward_mps: tuple[tuple[int, float], ...] = ()  # (action code, declared v > 0)

    def __post_init__(self) -> None:
        if not self.radius_m > 0.0:
            raise ValueError(f"radius_m must be > 0, got {self.radius_m}")
        if not self.threshold_m > 0.0:
            raise ValueError(f"threshold_m must be > 0, got {self.threshold_m}")
        if not self.sectors:
            raise ValueError("at least one sector is required")


Percept = tuple[int, ...]
"""What a controller's perception returns: k first, then whatever its command needs."""


@runtime_checkable
class Controller(Protocol):
    """What the simulator calls once per lidar scan, in this order."""

    def perceive(self, ranges_m: FloatArray, angle_min: float, angle_increment: float) -> Percept:
        """One scan (metres, radians, as sensor_msgs/LaserScan) -> the percept, k first."""
        ...

    def step(self, k: int) -> int:
        """Advance the controller with state k and return the action code."""
        ...

    def command(self, action: int, percept: Percept) -> tuple[float, float]:
        """The body velocity (v m/s, omega rad/s counter-clockwise) to hold until the next scan."""
        ...


Tick: TypeAlias = "Callable[[FloatArray, float, float], tuple[int, int, float, float]]"
"""One scan -> (k, action, v m/s, omega rad/s): perceive, step and command in one call."""


@runtime_checkable
class Ticker(Protocol):
    """A controller that also does the three calls of one scan at once (a native target)."""

    def tick(self, ranges_m: FloatArray, angle_min: float, angle_increment: float) -> tuple[int, int, float, float]:
        """As :data:`Tick`."""
        ...


def composed_tick(controller: Controller) -> Tick:
    """The :data:`Tick` of any controller: its perceive, step and command in that order."""

    def tick(ranges_m: FloatArray, angle_min: float, angle_increment: float) -> tuple[int, int, float, float]:
        percept = controller.perceive(ranges_m, angle_min, angle_increment)
        action = controller.step(percept[0])
        return (percept[0], action, *controller.command(action, percept))

    return tick

"""`wallspec ros`: the rule base as a ROS 2 node; and `wallspec sim --ros`'s robot on the graph.

Both need the ``ros`` extra; without it they say in one line what to install (exit 2).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from wallspec.console import err
from wallspec.spec import Spec

from .common import DEFAULT_SPEC_PATH, TargetImpl, building, load_or_exit, refuse

if TYPE_CHECKING:
    from wallspec.codegen.targets import Target
    from wallspec.sim.replay import ScanStepper
    from wallspec.sim.run import ProgressFn, RunResult, SimConfig
    from wallspec.sim.world import World

#: Seconds `sim --ros` waits for a controller to appear on the graph.
CONTROLLER_WAIT_S = 60.0


def ros_or_exit(command: str) -> None:
    """Refuse, in one line naming the install line, when the ``ros`` extra is missing."""
    from wallspec.ros import INSTALL_LINE, missing

    lacking = missing()
    if lacking is not None:
        refuse(f"{command} needs ROS 2 (rclpy and its messages; no module {lacking} here)",
               f"install the extra: {INSTALL_LINE}")


def ros(
    ctx: typer.Context,
    spec: Annotated[Path, typer.Argument(help="the spec file", metavar="SPEC")] = DEFAULT_SPEC_PATH,
    impl: Annotated[TargetImpl, typer.Option("--impl", help="the implementation that decides")] = "c",
    scan: Annotated[str, typer.Option("--scan", help="the sensor_msgs/LaserScan topic")] = "/scan",
    cmd: Annotated[str, typer.Option("--cmd", help="the velocity command topic")] = "/cmd_vel",
    decision: Annotated[str, typer.Option("--decision", help="each decision as JSON")] = "/wallspec/decision",
    stamped: Annotated[bool, typer.Option("--stamped", help="publish TwistStamped, not Twist")] = False,
    watchdog: Annotated[float, typer.Option("--watchdog", help="zero Twist after this many seconds without a scan")] = (
        0.5
    ),
) -> None:
    """Run the rule base as a ROS 2 node: every LaserScan through the generated perception,
    step and command; a Twist back. Each option is also a ROS parameter (scan_topic, cmd_topic,
    decision_topic, stamped, watchdog_s, impl) for a launch file's `--ros-args -p name:=value`.
    Runs until SIGINT or SIGTERM, which send a zero Twist first; exit 0, 2 on bad input."""
    ros_args = list(ctx.obj or [])  # from --ros-args on, split off by wallspec.cli
    if not (math.isfinite(watchdog) and watchdog > 0):
        refuse(f"--watchdog {watchdog}", "use a positive number of seconds, e.g. 0.5 (five periods of a 10 Hz lidar)")
    ros_or_exit("wallspec ros")
    model = load_or_exit(spec)
    from wallspec.ros.node import NodeSettings, run_node

    defaults = NodeSettings(impl, scan, cmd, decision, stamped, watchdog)

    def ready(settings: NodeSettings) -> None:
        kind = "TwistStamped" if settings.stamped else "Twist"
        err.print(
            f"wallspec ros: {settings.impl} on {settings.scan_topic} -> {kind} on {settings.cmd_topic}, decisions on "
            f"{settings.decision_topic}, watchdog {settings.watchdog_s:g} s (spec sha256 {model.sha256[:12]})",
            markup=False,
            highlight=False,
        )

    run_node(defaults, lambda name: stepper_or_exit(name, model), {a.code: a.name for a in model.actions}, ros_args,
             ready)


def stepper_or_exit(impl: str, model: Spec) -> ScanStepper:
    """The named implementation's generated perception, step and command, built if need be."""
    from wallspec.codegen.targets import IMPLEMENTATIONS
    from wallspec.sim.controllers import controller
    from wallspec.sim.replay import SectorStepper

    if impl not in IMPLEMENTATIONS:
        refuse(f"parameter impl {impl!r}: no such implementation", f"use one of {', '.join(IMPLEMENTATIONS)}")
    with building(impl):
        return SectorStepper(controller(impl, model))


def simulate_over_ros(
    model: Spec,
    world: World,
    config: SimConfig,
    max_time_s: float,
    seed: int,
    *,
    lockstep: bool,
    stamped: bool,
    progress: ProgressFn,
) -> RunResult:
    """One run of ``world`` whose controller is whatever answers on /cmd_vel."""
    from wallspec.codegen.load import load_target
    from wallspec.ros.graph import joined

    with building("python"):
        judge = load_target("python", model)  # k of each scan, for the run's log: the generated perception
    with joined():
        return _lap(model, world, config, max_time_s, seed, judge, lockstep, stamped, progress)


def _lap(
    model: Spec,
    world: World,
    config: SimConfig,
    max_time_s: float,
    seed: int,
    judge: Target,
    lockstep: bool,
    stamped: bool,
    progress: ProgressFn,
) -> RunResult:
    from rclpy.node import Node

    from wallspec.ros.robot import NODE_NAME, RosRobot
    from wallspec.sim.controllers import declared_motions, robot_from_spec
    from wallspec.sim.run import simulate

    steered = model.code(model.motion.follow_action) if model.motion is not None else None
    node = Node(NODE_NAME)
    try:
        robot = RosRobot(node, world, config.lidar, judge, declared_motions(model), steered, lockstep=lockstep,
                         stamped=stamped)
        with err.status("sim --ros: waiting for a controller on /scan and /cmd_vel"):
            robot.wait_for_controller(CONTROLLER_WAIT_S)
        mode = "lockstep" if lockstep else "real-time"
        return simulate(world, robot_from_spec(model), robot, impl=f"ros {mode}", seed=seed, max_time_s=max_time_s,
                        progress=progress, config=config, on_scan=robot)
    finally:
        node.destroy_node()

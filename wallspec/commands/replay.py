"""`wallspec replay`: run the rule base over a recorded bag's lidar scans."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from wallspec.console import err, out

from .common import DEFAULT_SPEC_PATH, TargetImpl, building, emit, envelope, load_or_exit, refuse, writes_or_exit

if TYPE_CHECKING:
    from wallspec.sim.replay import Disagreement, ReplayLog

MAX_LISTED = 20  # disagreement spans printed; replay.json has every scan


def spans(disagreements: list[Disagreement]) -> list[tuple[Disagreement, Disagreement]]:
    """Runs of consecutive scans that disagree the same way, as (first, last)."""
    runs: list[tuple[Disagreement, Disagreement]] = []
    for d in disagreements:
        if runs and runs[-1][1].scan == d.scan - 1 and (runs[-1][1].action, runs[-1][1].recorded) == (
            d.action,
            d.recorded,
        ):
            runs[-1] = (runs[-1][0], d)
        else:
            runs.append((d, d))
    return runs


def report_lines(log: ReplayLog, result: dict[str, Any], topic: str, cmd_topic: str, impl: str) -> list[str]:
    counts = ", ".join(f"{name} {n}" for name, n in result["actions"].items())
    mount = result["mount"]
    lines = [
        f"replay {result['bag_path']}: {result['scans']} scans on {topic} over {result['duration_s']:.1f} s "
        f"through {impl} (spec sha256 {result['spec_sha256'][:12]})",
        f"actions: {counts}; actions sha256 {result['actions_sha256'][:12]}",
    ]
    if mount["from"] != "none":
        lines.insert(1, f"lidar mounted at yaw {mount['yaw_deg']:g}° (from {mount['from']})")
    cmds = result["commands"]
    if cmds is None:
        lines.append(f"commands: no {cmd_topic} in the bag, nothing to compare")
    else:
        lines.append(
            f"commands on {cmd_topic}: {cmds['compared']} scans answered, {cmds['agree']} agree, "
            f"{cmds['disagree']} disagree"
        )
        runs = spans(log.disagreements)
        for first, last in runs[:MAX_LISTED]:
            where = (
                f"scan {first.scan} ({first.t_s:.1f} s)"
                if first is last
                else f"scans {first.scan}-{last.scan} ({first.t_s:.1f}-{last.t_s:.1f} s)"
            )
            lines.append(
                f"  {where}: rule base {first.action}, recorded {first.recorded} (k={first.k}, k1={first.k1}, "
                f"fx={first.fx}; v={first.recorded_v_mps:.2f} m/s, omega={first.recorded_omega_radps:.2f} rad/s)"
            )
        if len(runs) > MAX_LISTED:
            lines.append(f"  ... and {len(runs) - MAX_LISTED} more spans (all in replay.json)")
    lines.append(f"wrote {len(result['files'])} files into {result['out']}: {', '.join(result['files'])}")
    return lines


def replay(
    bag: Annotated[Path, typer.Argument(help="a ROS 2 bag directory (sqlite3 or MCAP) or a ROS 1 .bag file")],
    topic: Annotated[str, typer.Option("--topic", help="the sensor_msgs/LaserScan topic")] = "/scan",
    cmd_topic: Annotated[str, typer.Option("--cmd-topic", help="the geometry_msgs/Twist topic, if recorded")] = (
        "/cmd_vel"
    ),
    impl: Annotated[TargetImpl, typer.Option("--impl", help="the implementation to run")] = "c",
    spec_path: Annotated[Path, typer.Option("--spec", help="the rule base", metavar="SPEC")] = DEFAULT_SPEC_PATH,
    out_dir: Annotated[Path, typer.Option("--out", help="where replay.csv, replay.json and the plots go")] = Path(
        "reports/replay"
    ),
    mount_yaw: Annotated[
        float | None,
        typer.Option("--mount-yaw", metavar="DEG",
                     help="the lidar's yaw on the robot, degrees counter-clockwise (overrides /tf_static)"),
    ] = None,
    base_frame: Annotated[
        str, typer.Option("--base-frame", help="the robot's frame, where /tf_static's chain to the lidar starts")
    ] = "base_link",
    as_json: Annotated[bool, typer.Option("--json", help="the summary as JSON on stdout")] = False,
) -> None:
    """Replay a bag's lidar scans through the rule base: per-scan k, k1, f_x and action as CSV
    and JSON, the k(t) and decision plots, and where the recorded commands disagree.
    A lidar mounted rotated: its yaw from --mount-yaw, else from the bag's /tf_static (the
    chain from --base-frame to the scans' frame), else 0 (beam angles are the robot's).
    Exit 0 when every recorded command agrees (or none is recorded), 1 when some disagree,
    2 on bad input (no bag, a file that is no bag, a damaged bag, a missing topic, a topic of
    the wrong type, a /tf_static with no chain to the lidar or a tilted one)."""
    from wallspec.codegen.writer import write_tree
    from wallspec.sim.controllers import controller, declared_motions
    from wallspec.sim.mount import Mount, MountError, mount_from_tf
    from wallspec.sim.replay import ReplayError, SectorStepper, render_files, summary
    from wallspec.sim.replay import replay as run_replay
    from wallspec.sim.rosbag_io import BagError, read_bag

    from .common import out_dir_or_exit

    if mount_yaw is not None and not (math.isfinite(mount_yaw) and abs(mount_yaw) <= 360.0):
        refuse(f"--mount-yaw {mount_yaw:g} is not an angle within ±360°", "give the lidar's yaw in degrees, e.g. 180")
    model = load_or_exit(spec_path)
    out_dir_or_exit(out_dir)
    names = {a.code: a.name for a in model.actions}
    steered = model.code(model.motion.follow_action) if model.motion is not None else None
    try:
        with err.status(f"replay: reading {bag}"):
            recording = read_bag(bag, topic, cmd_topic)
        if mount_yaw is not None:
            mount = Mount(math.radians(math.remainder(mount_yaw, 360.0)), "--mount-yaw")  # in [-180, 180]
        else:
            mount = mount_from_tf(recording.static_transforms, base_frame, recording.laser_frame)
        with building(impl):
            stepper = SectorStepper(controller(impl, model))  # the generated perception, step and command
        with err.status(f"replay: {len(recording.scans)} scans through {impl}"):
            log = run_replay(recording, stepper, impl, declared_motions(model), names, steered, mount.yaw_rad)
    except (BagError, ReplayError, MountError) as e:  # the bag's, its mounting's or a scan's: all at the bag
        raise e.within(file=str(bag)) from e
    meta: dict[str, Any] = {"bag_path": str(bag), "topic": topic, "cmd_topic": cmd_topic}
    meta["mount"] = {"yaw_deg": round(mount.yaw_deg, 9), "from": mount.source, "laser_frame": recording.laser_frame,
                     "base_frame": base_frame}
    meta |= {"spec": model.path, "spec_sha256": model.sha256}
    files = render_files(log, names, meta)
    with writes_or_exit(out_dir):
        write_tree(out_dir, files)
    result = {**meta, **summary(log, names), "out": str(out_dir), "files": sorted(files)}
    if as_json:
        emit(envelope(model, **{k: v for k, v in result.items() if k not in ("spec", "spec_sha256")}))
    else:
        for line in report_lines(log, result, topic, cmd_topic, impl):
            out.print(line, markup=False, highlight=False, soft_wrap=True)
    raise typer.Exit(1 if log.disagreements else 0)

"""Replaying a recorded run through the rule base: every scan -> (k, k1, f_x, action, v, omega).

The rule base sees the bag's scans through a :class:`ScanStepper`: one call per scan, from the
raw ranges (metres, ``inf`` = no return, ``0``/``NaN`` = invalid) and the scan's angles to
the decision. :class:`SectorStepper` runs the chosen implementation's generated code, as the
simulator does: its perception (``wf_perceive_ex`` in C and Rust, ``perceive_ex`` in Python,
the spec's sectors and ``sensing.beams`` policy), its step, and its velocity command.

A lidar mounted rotated reports its beams' angles in its own frame; ``mount_yaw_rad`` (see
:mod:`sim.mount`) turns them into the robot's before the perception sees them.

When the bag holds velocity commands, each scan is paired with the first command recorded
at or after it and before the next scan (the command that answered it), the command is read
back as the action whose motion it matches, and every scan where that differs from the rule
base's action is a :class:`Disagreement`.
"""

from __future__ import annotations

import csv
import io
import json
import math
import tempfile
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from wallspec.sim.controllers import TargetController
from wallspec.sim.geometry import FloatArray
from wallspec.sim.rosbag_io import Command, Recording
from wallspec.sim.run import actions_digest
from wallspec.spec.errors import Refusal
from wallspec.spec.jsonable import finite

IntArray = NDArray[np.int64]

#: Below this a recorded speed counts as zero when reading a command back as an action.
STILL_MPS = 1e-3
STILL_RADPS = 1e-3


class ReplayError(Refusal):
    """A scan the rule base cannot be run on."""


@dataclass(frozen=True)
class ScanDecision:
    """The rule base's answer to one scan; ``k1`` and ``fx`` are the history it decided with."""

    k: int
    k1: int
    fx: int
    action: int
    v_mps: float
    omega_radps: float


class ScanStepper(Protocol):
    """One scan in, one decision out; the stepper keeps the history (k1, f_x) between calls."""

    def step(self, ranges: FloatArray, angle_min: float, angle_increment: float) -> ScanDecision: ...


class SectorStepper:
    """One implementation's generated perception, step and command (``perceive_ex``, ``step``,
    ``command``): the scan reaches the rule base exactly as in the simulator and the firmware."""

    def __init__(self, controller: TargetController) -> None:
        self._controller = controller

    def step(self, ranges: FloatArray, angle_min: float, angle_increment: float) -> ScanDecision:
        ctl = self._controller
        k1, fx = ctl.k1, ctl.fx
        try:
            percept = ctl.perceive(ranges, angle_min, angle_increment)
        except ValueError as e:  # C and Rust take the beam count as a uint16
            raise ReplayError(str(e), "replay it with --impl python, whose perception takes any length") from None
        action = ctl.step(percept[0])
        v, omega = ctl.command(action, percept)
        return ScanDecision(percept[0], k1, fx, action, v, omega)


@dataclass(frozen=True)
class Disagreement:
    scan: int
    t_s: float
    k: int
    k1: int
    fx: int
    action: str  # the rule base's
    recorded: str  # the action the recorded command matches, or "unknown"
    recorded_v_mps: float
    recorded_omega_radps: float


@dataclass
class ReplayLog:
    """Per-scan decisions of one replay. ``world`` and ``impl`` name it in the plots."""

    world: str
    impl: str
    t: FloatArray
    k: IntArray
    k1: IntArray
    fx: IntArray
    action: IntArray
    v: FloatArray
    omega: FloatArray
    recorded: list[Command | None]  # the command that answered each scan; all None without a command topic
    disagreements: list[Disagreement]
    has_commands: bool


def replay(
    recording: Recording,
    stepper: ScanStepper,
    impl: str,
    motions: Mapping[int, tuple[float, float]],
    action_names: Mapping[int, str],
    steered: int | None = None,
    mount_yaw_rad: float = 0.0,
) -> ReplayLog:
    """Run ``stepper`` over every scan, its angles turned by ``mount_yaw_rad`` into the base
    frame; ``motions`` (the spec's action code -> declared (v, omega)) reads the recorded
    commands back as actions, ``steered`` (the follow action's code) with any omega."""
    decisions = [stepper.step(s.ranges, s.angle_min + mount_yaw_rad, s.angle_increment) for s in recording.scans]
    t = np.asarray([s.t_s for s in recording.scans])
    recorded = answering_commands(t, recording.commands or [])
    log = ReplayLog(
        world=recording.path.name,
        impl=impl,
        t=t,
        k=np.asarray([d.k for d in decisions], dtype=np.int64),
        k1=np.asarray([d.k1 for d in decisions], dtype=np.int64),
        fx=np.asarray([d.fx for d in decisions], dtype=np.int64),
        action=np.asarray([d.action for d in decisions], dtype=np.int64),
        v=np.asarray([d.v_mps for d in decisions]),
        omega=np.asarray([d.omega_radps for d in decisions]),
        recorded=recorded,
        disagreements=[],
        has_commands=recording.commands is not None,
    )
    for i, (d, cmd) in enumerate(zip(decisions, recorded, strict=True)):
        if cmd is None:
            continue
        seen = action_of(cmd, motions, steered)
        if seen != d.action:
            log.disagreements.append(
                Disagreement(
                    i,
                    float(t[i]),
                    d.k,
                    d.k1,
                    d.fx,
                    action_names.get(d.action, str(d.action)),
                    "unknown" if seen is None else action_names.get(seen, str(seen)),
                    cmd.v_mps,
                    cmd.omega_radps,
                )
            )
    return log


def answering_commands(t: FloatArray, commands: list[Command]) -> list[Command | None]:
    """For scan i, the first command at or after t[i] and before t[i + 1] (None if there is none)."""
    times = np.asarray([c.t_s for c in commands])
    first = np.searchsorted(times, t, side="left")
    ends = np.append(t[1:], math.inf)
    return [commands[j] if j < len(commands) and times[j] < end else None for j, end in zip(first, ends, strict=True)]


def _sign(x: float, still: float) -> int:
    return 0 if abs(x) < still else (1 if x > 0 else -1)


def action_of(cmd: Command, motions: Mapping[int, tuple[float, float]], steered: int | None = None) -> int | None:
    """The action whose motion has the command's direction (signs of v and omega), the nearest
    one if several do; None if no action moves that way (or the command is not finite). The
    ``steered`` action (wall following) matches on v alone: its omega is whatever steering gave."""
    if not (math.isfinite(cmd.v_mps) and math.isfinite(cmd.omega_radps)):
        return None
    signs = (_sign(cmd.v_mps, STILL_MPS), _sign(cmd.omega_radps, STILL_RADPS))

    def moves_so(code: int) -> bool:
        v, w = motions[code]
        if code == steered:
            return _sign(v, STILL_MPS) == signs[0] != 0
        return (_sign(v, STILL_MPS), _sign(w, STILL_RADPS)) == signs

    def distance(code: int) -> float:
        v, w = motions[code]
        return abs(v - cmd.v_mps) if code == steered else math.hypot(v - cmd.v_mps, w - cmd.omega_radps)

    same = [code for code in motions if moves_so(code)]
    return min(same, key=distance) if same else None


def summary(log: ReplayLog, action_names: Mapping[int, str]) -> dict[str, Any]:
    compared = sum(c is not None for c in log.recorded)
    counts = {name: int(np.sum(log.action == code)) for code, name in action_names.items()}
    return {
        "bag": log.world,
        "impl": log.impl,
        "scans": len(log.t),
        "duration_s": float(log.t[-1]) if len(log.t) else 0.0,
        "actions": counts,
        "actions_sha256": actions_digest(log.action),
        "commands": (
            {"compared": compared, "agree": compared - len(log.disagreements), "disagree": len(log.disagreements)}
            if log.has_commands
            else None
        ),
    }


def rows(log: ReplayLog, action_names: Mapping[int, str]) -> list[dict[str, Any]]:
    """One row per scan: the CSV and JSON records."""
    out = []
    disagree = {d.scan for d in log.disagreements}
    for i in range(len(log.t)):
        cmd = log.recorded[i]
        out.append(
            {
                "scan": i,
                "t_s": round(float(log.t[i]), 9),
                "k": int(log.k[i]),
                "k1": int(log.k1[i]),
                "fx": int(log.fx[i]),
                "action": int(log.action[i]),
                "action_name": action_names.get(int(log.action[i]), str(log.action[i])),
                "v_mps": float(log.v[i]),
                "omega_radps": float(log.omega[i]),
                "cmd_v_mps": None if cmd is None else cmd.v_mps,
                "cmd_omega_radps": None if cmd is None else cmd.omega_radps,
                "agrees": None if cmd is None else i not in disagree,
            }
        )
    return out


def render_files(log: ReplayLog, action_names: Mapping[int, str], meta: Mapping[str, Any]) -> dict[str, bytes]:
    """replay.csv, replay.json and the k(t) and decision plots (PNG and SVG), in memory."""
    from wallspec.sim.plots import plot_decisions, plot_k

    table = rows(log, action_names)
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=list(table[0]), lineterminator="\n")
    writer.writeheader()
    writer.writerows({k: "" if v is None else v for k, v in r.items()} for r in table)
    document = {
        **meta,
        **summary(log, action_names),
        "disagreements": [asdict(d) for d in log.disagreements],
        "per_scan": table,
    }
    files = {
        "replay.csv": text.getvalue().encode(),
        "replay.json": (json.dumps(finite(document), indent=2, allow_nan=False) + "\n").encode(),
    }
    with tempfile.TemporaryDirectory() as tmp:
        plots = plot_k(log, Path(tmp) / "k") + plot_decisions(log, Path(tmp) / "decisions", action_names=action_names)
        files.update({p.name: p.read_bytes() for p in plots})
    return files

"""Where the lidar points on the robot: the yaw of the laser frame in the base frame, which
replay adds to every beam's angle, from ``--mount-yaw`` or from the bag's ``/tf_static``.

The rule base's sectors are angles from the robot's heading; a lidar mounted rotated (beam 0
backwards, say) reports angles in its own frame. ``/tf_static`` holds the mounting as a chain
of transforms from the base frame (``base_link``) to the scan's ``header.frame_id``; the
chain's rotation composed gives the yaw. A laser frame tilted out of the base frame's plane
(upside down, on its side) is refused: its beams do not sweep the plane the sectors divide.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from wallspec.spec.errors import Refusal

#: A laser frame tilted more than this from the base frame's plane is refused.
MAX_TILT_DEG = 10.0


class MountError(Refusal):
    """What is wrong with the lidar's mounting, and how to fix it."""


@dataclass(frozen=True)
class FrameTransform:
    """One transform of ``/tf_static``: the child frame's rotation in the parent frame."""

    parent: str
    child: str
    rotation: tuple[float, float, float, float]  # quaternion x, y, z, w


@dataclass(frozen=True)
class Mount:
    """The laser frame's yaw in the base frame (counter-clockwise), and where it came from:
    ``--mount-yaw``, ``/tf_static``, or ``none`` (the scan is taken as in the base frame)."""

    yaw_rad: float
    source: str

    @property
    def yaw_deg(self) -> float:
        return math.degrees(self.yaw_rad)


def frame_name(frame_id: str) -> str:
    """A frame as tf2 names it: ROS 1 bags may spell it with a leading slash."""
    return frame_id.removeprefix("/")


def _matrix(q: tuple[float, float, float, float]) -> np.ndarray:
    x, y, z, w = q
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    if not math.isfinite(norm) or norm == 0.0:
        raise MountError(f"/tf_static holds the rotation {q}, which is no quaternion", "fix the transform")
    x, y, z, w = x / norm, y / norm, z / norm, w / norm
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def mount_from_tf(transforms: Iterable[FrameTransform], base_frame: str, laser_frame: str) -> Mount:
    """The laser frame's yaw from the chain of static transforms between it and ``base_frame``;
    ``none`` (yaw 0) when the scan is in the base frame or ``/tf_static`` does not have its frame."""
    base, laser = frame_name(base_frame), frame_name(laser_frame)
    parents = {frame_name(t.child): t for t in transforms}
    if laser in ("", base) or laser not in parents:
        return Mount(0.0, "none")
    rotation, frame, seen = np.eye(3), laser, set()
    while frame != base:
        edge = parents.get(frame)
        if edge is None or frame in seen:
            raise MountError(
                f"/tf_static has the laser frame {laser} but no chain of transforms to {base} (it stops at "
                f"{frame})",
                "name the robot's frame with --base-frame, or give the yaw with --mount-yaw DEG",
            )
        seen.add(frame)
        rotation = _matrix(edge.rotation) @ rotation
        frame = frame_name(edge.parent)
    tilt = math.degrees(math.acos(float(np.clip(rotation[2, 2], -1.0, 1.0))))
    if tilt > MAX_TILT_DEG:
        raise MountError(
            f"/tf_static: the laser frame {laser} is tilted {tilt:.0f}° out of {base}'s plane, more than "
            f"{MAX_TILT_DEG:.0f}°",
            "replay takes a lidar mounted level; give --mount-yaw DEG to override /tf_static",
        )
    return Mount(math.atan2(rotation[1, 0], rotation[0, 0]), "/tf_static")

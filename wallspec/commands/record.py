"""`wallspec sim --record run.mcap`: the run as MCAP, written whole or not at all."""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING

from wallspec.spec import Spec

from .common import refuse

if TYPE_CHECKING:
    from wallspec.sim.controllers import TargetController
    from wallspec.sim.lidar import LidarConfig
    from wallspec.sim.run import ScanHook
    from wallspec.sim.world import World


def record_path_or_exit(path: Path) -> None:
    """Refuse, before the run, a recording that could not be written."""
    parent = path.absolute().parent
    if path.name.lower() == ".mcap":  # Path reads it as a hidden file with no suffix
        refuse("the file name is missing before .mcap", "give a file name, e.g. run.mcap", file=f"--record {path}")
    if path.suffix.lower() != ".mcap":  # the file is MCAP whatever its name; a .json or .bag name would lie
        name = f"{path.stem if path.suffix else path.name}.mcap"
        refuse("--record writes MCAP, and the name does not end in .mcap", f"name it {name}", file=f"--record {path}")
    if path.is_dir():
        refuse("is a directory", "give a file name, e.g. run.mcap", file=f"--record {path}")
    if not (parent.is_dir() and os.access(parent, os.W_OK | os.X_OK)):
        refuse(f"cannot write into {parent}", "give a path in an existing, writable directory", file=f"--record {path}")


@contextmanager
def recording_or_exit(
    path: Path | None, world: World, ctl: TargetController | None, lidar: LidarConfig, model: Spec
) -> Iterator[ScanHook | None]:
    """An MCAP recorder as the run's scan hook, written beside ``path`` and renamed over it only
    when the run is complete; a path that cannot be written is one line and exit 2. Without a
    generated controller (the built-in follower) there is nothing to record."""
    if path is None or ctl is None:
        yield None
        return
    from wallspec.sim.record import McapRecorder

    partial_path = path.with_name(f".{path.name}.partial")
    try:
        stream = partial_path.open("wb")
    except OSError as e:
        refuse(f"cannot write ({e.strerror})", "check the directory and its permissions", file=f"--record {path}")
    try:
        with stream, McapRecorder(stream, world, ctl, lidar, {a.code: a.name for a in model.actions}) as recorder:
            yield recorder
        partial_path.replace(path)
    finally:
        partial_path.unlink(missing_ok=True)

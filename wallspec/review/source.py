"""Where a reviewed spec comes from: a file, or ``REV:PATH`` read from git."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

from wallspec.spec.errors import Refusal


class SourceError(Refusal):
    """A spec argument that names no readable spec."""


def spec_file(arg: str, scratch: Path) -> Path:
    """The file to load for ``arg``: the path itself when it exists, else ``REV:PATH`` from
    git (``git show REV:PATH``, run in the current directory), copied into ``scratch``."""
    if Path(arg).exists() or ":" not in arg:
        if Path(arg).exists() and not Path(arg).is_file():  # the words `wallspec check` uses
            raise SourceError("not a regular file", "give the path of a spec YAML file, or REV:PATH from git", file=arg)
        if not Path(arg).is_file():
            raise SourceError("no such spec file", "give a spec path or REV:PATH from git", file=arg)
        return Path(arg)
    rev, _, path = arg.partition(":")
    if not rev or not path:
        raise SourceError("REV:PATH needs both", "e.g. main:spec/wall_following.yaml", file=arg)
    try:
        proc = subprocess.run(["git", "show", f"{rev}:{path}"], capture_output=True, check=False)
    except OSError as e:
        raise SourceError(f"cannot run git ({e.strerror})", "install git or give a spec file", file=arg) from None
    if proc.returncode != 0:
        why = (proc.stderr.decode(errors="replace").strip().splitlines() or ["git show failed"])[-1]
        raise SourceError(why.removeprefix("fatal: ").rstrip("."), "check the revision and the path in it", file=arg)
    out = scratch / re.sub(r"[^A-Za-z0-9._-]", "_", rev) / Path(path).name
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_bytes(proc.stdout)
    return out

"""How generated code names its spec: by its path inside the project that holds it (the
nearest directory above it with a .git or a pyproject.toml), else by its file name. So one
spec generates the same bytes from any checkout, any working directory and any spelling of
its path."""

from __future__ import annotations

import os
from pathlib import Path

PROJECT_MARKERS = (".git", "pyproject.toml")


def spec_name(path: str) -> str:
    """``spec/wall_following.yaml`` for the paper spec, whatever path it was loaded by."""
    file = Path(os.path.abspath(path))  # not resolved: a symlinked spec keeps its name
    for parent in file.parents:
        if any((parent / marker).exists() for marker in PROJECT_MARKERS):
            return file.relative_to(parent).as_posix()
    return file.name

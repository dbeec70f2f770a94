"""Where a spec's defaults live, so that no result depends on the current directory.

A spec belongs to a project: the nearest folder, from the spec's own upward, that holds a
``generated/`` tree (this repository, for every spec in it); without one, the folder above a
``spec/`` folder, else the spec's own folder. The default generated tree and build folder are
the project's, and generated files name the spec relative to it."""

from __future__ import annotations

import os
from pathlib import Path

#: The paper's rule base, as the installed package holds it.
DEFAULT_SPEC = Path(__file__).resolve().with_name("wall_following.yaml")


def project_dir(spec_path: str | Path) -> Path:
    folder = Path(spec_path).resolve().parent
    for candidate in (folder, *folder.parents):
        if (candidate / "generated").is_dir():
            return candidate
    return folder.parent if folder.name == "spec" else folder


def generated_dir(spec_path: str | Path) -> Path:
    """The generated tree a spec's commands read by default: ``generated/`` in its project, or, when
    the project has none (a candidate edited in a scratch folder), the installed package's, which a
    report compares it with. ``generate`` writes into the project's own (``project_dir``)."""
    own = project_dir(spec_path) / "generated"
    return own if own.is_dir() else project_dir(DEFAULT_SPEC) / "generated"


def build_dir(spec_path: str | Path) -> Path:
    """``build/`` in the spec's project: where the build cache is unless ``$WALLSPEC_CACHE_DIR``
    names one (wallspec.codegen.build.cache_dir)."""
    return project_dir(spec_path) / "build"


def name_in_project(spec_path: str | Path) -> str:
    """The spec's path as generated files name it: relative to its project, e.g. spec/wall_following.yaml."""
    return Path(os.path.relpath(Path(spec_path).resolve(), project_dir(spec_path))).as_posix()

"""mypy over the real files, each under its one import name (`make lint` runs it; arguments go to mypy).

pyproject.toml maps the design's folders into the package (spec/ is wallspec.spec). mypy cannot read
that mapping, nor the import hook of the editable install that applies it, so the mapped folders are
added here as sources named by their package: spec/model.py is checked once, as wallspec.spec.model."""

from __future__ import annotations

import os
import sys
import time
import tomllib
from pathlib import Path

from mypy.fscache import FileSystemCache
from mypy.main import process_options, run_build
from mypy.modulefinder import BuildSource
from mypy.util import count_stats

ROOT = Path(__file__).resolve().parent.parent


def package_dirs() -> dict[str, Path]:
    """pyproject.toml's [tool.setuptools.package-dir]: package name -> its folder."""
    table = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["setuptools"]["package-dir"]
    return {package: ROOT / folder for package, folder in table.items()}


def mapped_sources() -> list[BuildSource]:
    sources = []
    for package, folder in package_dirs().items():
        for path in sorted(folder.rglob("*.py")):
            parts = path.relative_to(folder).with_suffix("").parts
            module = ".".join((package, *(parts[:-1] if parts[-1] == "__init__" else parts)))
            sources.append(BuildSource(os.path.relpath(path), module, None, str(ROOT)))
    return sources


def main(args: list[str]) -> int:
    fscache = FileSystemCache()
    sources, options = process_options(args, fscache=fscache)
    sources += mapped_sources()
    _, messages, blockers = run_build(sources, options, fscache, time.time(), sys.stdout, sys.stderr)
    errors, _, files = count_stats(messages)
    if errors:
        print(f"Found {errors} errors in {files} files (checked {len(sources)} source files)")
        return 2 if blockers else 1
    print(f"Success: no issues found in {len(sources)} source files")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

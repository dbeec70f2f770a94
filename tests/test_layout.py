"""One import identity per module: the design's folders (spec/, codegen/, verify/, sim/) are mapped
into wallspec by pyproject.toml, not linked, and a second name for them is refused."""

from __future__ import annotations

import subprocess
import sys
import tomllib
from importlib import import_module
from pathlib import Path

import pytest

from tests.conftest import ROOT

SETUPTOOLS = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["setuptools"]
PACKAGE_DIRS: dict[str, str] = {"wallspec": "wallspec", **SETUPTOOLS["package-dir"]}
DATA = tuple(SETUPTOOLS["package-data"]["*"])


def folder_of(package: str) -> Path:
    """The folder a dotted package lives in, by the longest mapped prefix."""
    root = max((p for p in PACKAGE_DIRS if package == p or package.startswith(p + ".")), key=len)
    return ROOT / PACKAGE_DIRS[root] / Path(*package[len(root) :].split(".")[1:])


def shipped_folders() -> set[Path]:
    """Every folder under the mapped ones that holds a module or a package-data file."""
    found = set()
    for top in set(PACKAGE_DIRS.values()):
        for path in (ROOT / top).rglob("*"):
            if path.is_file() and "__pycache__" not in path.parts and (
                path.suffix == ".py" or any(path.match(glob) for glob in DATA)
            ):
                found.add(path.parent)
    return found


def test_the_tree_has_no_symlinks() -> None:
    staged = subprocess.run(["git", "ls-files", "-s"], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    assert [line for line in staged.splitlines() if line.startswith("120000")] == []


def test_every_folder_with_modules_or_data_is_a_listed_package() -> None:
    """A folder missing from [tool.setuptools] packages would be left out of the wheel."""
    listed = {folder_of(p) for p in SETUPTOOLS["packages"]}
    assert shipped_folders() - listed == set(), "add these to [tool.setuptools] packages in pyproject.toml"
    assert all(folder.is_dir() for folder in listed)


@pytest.mark.parametrize("package", sorted(SETUPTOOLS["package-dir"]))
def test_a_mapped_package_is_its_real_folder(package: str) -> None:
    module = import_module(package)
    assert module.__file__ is not None
    assert Path(module.__file__) == ROOT / SETUPTOOLS["package-dir"][package] / "__init__.py"


@pytest.mark.parametrize("folder", sorted(SETUPTOOLS["package-dir"].values()))
def test_a_folder_imported_under_a_second_name_is_refused(folder: str) -> None:
    """From the repo root (on sys.path), `import spec` finds the folder; it refuses to be a second
    package beside wallspec.spec, in one line that names the right import."""
    done = subprocess.run(
        [sys.executable, "-c", f"import {folder}"], cwd=ROOT, capture_output=True, text=True, check=False, timeout=120
    )
    assert done.returncode == 1
    assert done.stderr.splitlines()[-1] == (
        f"ImportError: {folder}: this folder is the package wallspec.{folder} — import wallspec.{folder} instead"
        " (install the checkout with `pip install -e .`, as `make` does)"
    )

"""One import identity per module: the design's folders (spec/, codegen/, verify/, sim/) are mapped
into wallspec by pyproject.toml, not linked, and a second name for them is refused. The import
graph follows the data: building and loading a target is codegen's, never verify's."""

from __future__ import annotations

import ast
import subprocess
import sys
import tomllib
from collections.abc import Iterator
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


# The layers that run targets: they build and load them through codegen, as the data flows.
RUNNERS = ("sim", "wallspec/tune", "wallspec/commands", "wallspec/ros", "wallspec/report", "wallspec/review")
# Where building and loading live: the cache and compiler, the protocols, load-by-name, and each
# language's target.py beside its emitter.
BUILD_AND_LOAD = ("codegen/build.py", "codegen/targets.py", "codegen/load.py", "codegen/*/target.py")


def module_of(path: Path) -> str:
    """The dotted import name of a file under a mapped folder."""
    relative = path.relative_to(ROOT)
    package = next(p for p, folder in PACKAGE_DIRS.items() if relative.parts[0] == folder)
    parts = relative.with_suffix("").parts[1:]
    return ".".join((package, *(parts[:-1] if parts[-1] == "__init__" else parts)))


def imported(path: Path) -> Iterator[tuple[str, str | None]]:
    """(module, name) of every import in a file, relative ones resolved; name is None for ``import m``."""
    here = module_of(path).split(".")
    if path.name != "__init__.py":
        here = here[:-1]
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            yield from ((alias.name, None) for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = here[: len(here) - node.level + 1] if node.level else []
            module = ".".join([*base, *([node.module] if node.module else [])])
            yield from ((module, alias.name) for alias in node.names)


def defined_names(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return {n.name for n in tree.body if isinstance(n, ast.FunctionDef | ast.ClassDef)}


def build_and_load_names() -> set[str]:
    return {name for glob in BUILD_AND_LOAD for path in ROOT.glob(glob) for name in defined_names(path)}


def test_the_build_and_load_modules_are_found() -> None:
    names = build_and_load_names()
    assert {"load_target", "build_c", "build_rust", "load_python", "NativeLibrary", "BuildError", "Target"} <= names


def test_verify_defines_no_build_or_load_code() -> None:
    """Building and loading sit beside the emitters; verify only checks what they give."""
    names = build_and_load_names()
    again = {f"{p.relative_to(ROOT)}: {n}" for p in (ROOT / "verify").rglob("*.py") for n in defined_names(p) & names}
    assert again == set()


def test_the_runners_build_and_load_targets_through_codegen_not_verify() -> None:
    names = build_and_load_names()
    through_verify = sorted(
        f"{path.relative_to(ROOT)}: from {module} import {name}"
        for layer in RUNNERS
        for path in (ROOT / layer).rglob("*.py")
        for module, name in imported(path)
        if module.startswith("wallspec.verify")
        and (module == "wallspec.verify.targets" or name in names)
    )
    assert through_verify == []
    assert {
        module
        for layer in RUNNERS
        for path in (ROOT / layer).rglob("*.py")
        for module, _name in imported(path)
        if module.startswith("wallspec.codegen.")
    } >= {"wallspec.codegen.load", "wallspec.codegen.targets", "wallspec.codegen.build"}

"""The one build cache (codegen/build.py): where every compiled library goes, overridable with
$WALLSPEC_CACHE_DIR, and keyed on everything that changes the library."""

from __future__ import annotations

import os
import shutil
import stat
from pathlib import Path

import pytest

from tests.conftest import PAPER, ROOT
from wallspec.codegen.build import BuildError, cache_dir, tool_identity
from wallspec.codegen.c.target import NativeLibrary, build_c
from wallspec.codegen.load import load_target
from wallspec.spec import Spec

GCC = shutil.which("gcc")
needs_gcc = pytest.mark.skipif(GCC is None, reason="gcc is not installed")
GENERATED = ROOT / "generated"


def compiler(path: Path, version: str) -> str:
    """A C compiler at ``path`` that says ``version`` and compiles with gcc."""
    path.write_text(f'#!/bin/sh\n[ "$1" = --version ] && {{ echo "{version}"; exit 0; }}\nexec {GCC} "$@"\n')
    path.chmod(path.stat().st_mode | stat.S_IXUSR)
    return str(path)


def test_the_cache_is_the_projects_build_folder_unless_the_variable_names_one(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("WALLSPEC_CACHE_DIR", raising=False)
    assert cache_dir(PAPER) == ROOT / "build"
    assert cache_dir() == ROOT / "build"  # no spec (the simulator's loops): the installed package's project
    assert cache_dir(tmp_path / "my_rules.yaml") == tmp_path / "build"
    monkeypatch.setenv("WALLSPEC_CACHE_DIR", str(tmp_path / "cache"))
    assert cache_dir(PAPER) == cache_dir() == tmp_path / "cache"


@needs_gcc
def test_a_target_is_built_in_the_cache_the_variable_names(
    paper: Spec, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("WALLSPEC_CACHE_DIR", str(tmp_path / "cache"))
    target = load_target("c", paper, GENERATED)
    assert isinstance(target, NativeLibrary)
    assert list((tmp_path / "cache").iterdir()) == [target.path]
    assert target.decide(1, 1, 0) == load_target("reference", paper).decide(1, 1, 0)


@needs_gcc
def test_the_same_inputs_reuse_the_library(paper: Spec, tmp_path: Path) -> None:
    first = build_c(paper, GENERATED, tmp_path)
    built = first.stat().st_mtime_ns
    assert build_c(paper, GENERATED, tmp_path) == first
    assert first.stat().st_mtime_ns == built


@needs_gcc
def test_each_input_of_a_build_is_in_its_key(paper: Spec, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The compiler's path, its version (also when upgraded in place), the sanitizer and the
    sources each give another library."""
    cc = tmp_path / "bin" / "cc"
    cc.parent.mkdir()
    monkeypatch.setenv("CC", compiler(cc, "cc 1.0"))
    build = tmp_path / "cache"
    libraries = [build_c(paper, GENERATED, build)]
    monkeypatch.setenv("CC", compiler(tmp_path / "bin" / "other-cc", "cc 1.0"))
    libraries.append(build_c(paper, GENERATED, build))
    monkeypatch.setenv("CC", str(cc))
    compiler(cc, "cc 2.0")
    os.utime(cc, ns=(cc.stat().st_atime_ns, cc.stat().st_mtime_ns + 10**9))  # upgraded in place: a new mtime
    libraries.append(build_c(paper, GENERATED, build))
    libraries.append(build_c(paper, GENERATED, build, sanitize=True))
    tree = tmp_path / "tree"
    shutil.copytree(GENERATED / "c", tree / "c")
    header = tree / "c" / "wallfollow.h"
    header.write_text(header.read_text(encoding="utf-8") + "\n/* edited */\n", encoding="utf-8")
    libraries.append(build_c(paper, tree, build))
    assert len(set(libraries)) == len(libraries)
    assert sorted(p.name for p in build.iterdir()) == sorted(p.name for p in libraries)


def test_a_missing_tool_is_a_build_error_with_its_fix(tmp_path: Path) -> None:
    with pytest.raises(BuildError) as caught:
        tool_identity(str(tmp_path / "no-cc"))
    assert (caught.value.what, caught.value.fix) == (
        f"{tmp_path / 'no-cc'}: cannot run it (No such file or directory)",
        "install it (scripts/setup-system), or set CC to a C compiler",
    )

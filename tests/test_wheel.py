"""The wheel installs one top-level import name, ``wallspec``, and works from any folder."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

from tests.conftest import ROOT


def tracked_copy(dest: Path) -> Path:
    """The committed files (symlinks kept), so the build never writes into the worktree."""
    names = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True).stdout
    for name in names.decode().split("\0"):
        source = ROOT / name
        if not name or not os.path.lexists(source):
            continue
        target = dest / name
        target.parent.mkdir(parents=True, exist_ok=True)
        if source.is_symlink():
            target.symlink_to(os.readlink(source))
        else:
            shutil.copy2(source, target)
    return dest


def built_wheel(tmp_path: Path) -> Path:
    """The wheel of the committed files, built in ``tmp_path``."""
    source = tracked_copy(tmp_path / "src")
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "-qq", "--no-deps", "--no-build-isolation", "-w", str(tmp_path), "."],
        cwd=source, check=True, capture_output=True, timeout=300,
    )
    (wheel,) = tmp_path.glob("wallspec-*.whl")
    return wheel


def test_the_wheel_has_only_the_wallspec_import_name(tmp_path: Path) -> None:
    wheel = built_wheel(tmp_path)
    names = zipfile.ZipFile(wheel).namelist()
    top = {n.split("/")[0] for n in names if not n.split("/")[0].endswith(".dist-info")}
    assert top == {"wallspec"}
    top_level = next(n for n in names if n.endswith(".dist-info/top_level.txt"))
    assert zipfile.ZipFile(wheel).read(top_level).decode().split() == ["wallspec"]
    for package in ("spec", "codegen", "verify", "sim", "commands", "report"):
        assert f"wallspec/{package}/__init__.py" in names
    assert {"wallspec/spec/schema.json", "wallspec/spec/output.schema.json"} <= set(names)
    # the C a loaded target is driven through, beside the emitter: built from the installed package
    assert "wallspec/codegen/c/native_tick.c" in names

    # Installed, it runs from a folder holding a spec/ package of its own, which it ignores.
    target = tmp_path / "site"
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "-qq", "--no-deps", "--target", str(target), str(wheel)],
        check=True, capture_output=True, timeout=300,
    )
    elsewhere = tmp_path / "elsewhere"
    (elsewhere / "spec").mkdir(parents=True)
    (elsewhere / "spec" / "__init__.py").write_text("raise ImportError('the wrong spec package')\n")
    env = {**os.environ, "PYTHONPATH": str(target)}
    result = subprocess.run(
        [sys.executable, "-m", "wallspec", "--version"], cwd=elsewhere, env=env, capture_output=True, text=True,
        check=False, timeout=120,
    )
    assert (result.returncode, result.stdout) == (0, "wallspec 0.1.0\n"), result.stderr
    where = subprocess.run(
        [sys.executable, "-c", "import wallspec.spec; print(wallspec.spec.__file__)"], cwd=elsewhere, env=env,
        capture_output=True, text=True, check=True, timeout=120,
    ).stdout.strip()
    assert Path(where) == target / "wallspec" / "spec" / "__init__.py"

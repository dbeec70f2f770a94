"""The one build cache: where every compiled library goes (generated C and Rust targets, the
per-scan tick, the simulator's hot loops) and the key each is stored under.

The cache is ``$WALLSPEC_CACHE_DIR`` when set, else the ``build/`` folder of the spec's project
(:func:`wallspec.spec.project.build_dir`; with no spec, the installed package's project). A
library's file name carries a key over everything that changes it: the sources' bytes, the
tool's path and its ``--version``, the flags and the target, so one cache serves any
number of specs, compilers and sanitizer settings side by side."""

from __future__ import annotations

import functools
import hashlib
import os
import shutil
import subprocess
from collections.abc import Sequence
from pathlib import Path

from wallspec.spec.errors import Refusal, first_error_line
from wallspec.spec.project import DEFAULT_SPEC, build_dir

C_FLAGS = ("-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic")
SANITIZE = ("-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-fno-omit-frame-pointer")
# A host library whose float arithmetic rounds as numpy's: no fused multiply-adds, so every
# product rounds (the per-scan tick and the simulator's loops).
NUMPY_EXACT_FLAGS = (*C_FLAGS, "-O2", "-ffp-contract=off", "-shared", "-fPIC")
CACHE_ENV = "WALLSPEC_CACHE_DIR"


class BuildError(Refusal):
    """A generated target (or a compiled helper) that does not build, or a tool that cannot run."""


def cache_dir(spec_path: str | Path | None = None) -> Path:
    """The build cache: ``$WALLSPEC_CACHE_DIR``, else the spec's project's build/ folder (the
    installed package's without a spec)."""
    explicit = os.environ.get(CACHE_ENV)
    if explicit:
        return Path(explicit).absolute()
    return build_dir(DEFAULT_SPEC if spec_path is None else spec_path)


def c_compiler() -> str:
    """The C compiler: ``$CC``, else gcc."""
    return os.environ.get("CC", "gcc")


def tool_identity(tool: str) -> str:
    """Where ``tool`` is found and what its ``--version`` prints: part of every cache key, so a
    library built by another compiler (or another release of it) is never reused. Run by the
    path found, not the link's target: rustup's cargo and rustc are links to one binary."""
    path = shutil.which(tool)
    if path is None:
        raise BuildError(f"{tool}: cannot run it (No such file or directory)", _install_fix(tool))
    return _identity(os.path.abspath(path), os.stat(path).st_mtime_ns)


@functools.cache
def _identity(path: str, _mtime_ns: int) -> str:  # the mtime: a tool upgraded in place is a new one
    try:
        done = subprocess.run([path, "--version"], capture_output=True, text=True, check=False, timeout=60)
    except (OSError, subprocess.TimeoutExpired) as e:
        raise BuildError(f"{path}: cannot run it ({e})", _install_fix(path)) from e
    return f"{path} ({os.path.realpath(path)})\n{done.stdout}"


def cache_key(sources: Sequence[Path], *settings: str) -> str:
    """16 hex digits over the sources' bytes and the settings (tool identities, flags, target)."""
    h = hashlib.sha256()
    for source in sources:
        data = source.read_bytes()
        h.update(f"{source.name}\0{len(data)}\0".encode())
        h.update(data)
    for setting in settings:
        h.update(f"{len(setting)}\0{setting}".encode())
    return h.hexdigest()[:16]


def _install_fix(tool: str) -> str:
    if Path(tool).name in ("cargo", "rustc"):
        return "install Rust 1.78 or newer (scripts/setup-system, or rustup)"
    return "install it (scripts/setup-system), or set CC to a C compiler"


def run_tool(cmd: Sequence[str], cwd: Path | None = None, env: dict[str, str] | None = None) -> None:
    """Run a build command; raises BuildError with its first diagnostic when it fails."""
    try:
        proc = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, check=False)
    except (FileNotFoundError, PermissionError) as e:  # no such tool: a build error, not a write error
        raise BuildError(f"{cmd[0]}: cannot run it ({e.strerror})", _install_fix(cmd[0])) from e
    if proc.returncode != 0:
        raise BuildError(
            f"{Path(cmd[0]).name} failed (exit {proc.returncode}): {first_error_line(proc.stdout + proc.stderr)}",
            "check the toolchain (scripts/setup-system); generated code must build, so report the spec if it is sound",
        )


def compile_library(sources: Sequence[Path], out: Path, flags: Sequence[str]) -> Path:
    """``$CC flags -o out sources -lm`` unless ``out`` exists; written whole, so parallel builds
    share it. Raises BuildError when the compiler fails or cannot be run."""
    if not out.exists():
        out.parent.mkdir(parents=True, exist_ok=True)
        tmp = out.with_suffix(f".{os.getpid()}.tmp")
        run_tool([c_compiler(), *flags, "-o", str(tmp), *map(str, sources), "-lm"])
        os.replace(tmp, out)
    return out


def c_library(
    name: str, sources: Sequence[Path], flags: Sequence[str], cache: Path, inputs: Sequence[Path] = ()
) -> Path:
    """``lib<name>-<key>.so`` in ``cache``, compiled from ``sources`` (``inputs``: headers they
    include), keyed on their bytes, the compiler and the flags."""
    key = cache_key([*sources, *inputs], tool_identity(c_compiler()), *flags)
    return compile_library(sources, cache / f"lib{name}-{key}.so", flags)

"""Build the generated Rust: ``cargo build --release`` of the cdylib crate, which exports the
C ABI, copied into the build cache and loaded as the C is (:class:`~wallspec.codegen.c.target.NativeLibrary`)."""

from __future__ import annotations

import hashlib
import os
import shutil
from pathlib import Path

from wallspec.spec.model import Spec

from ..build import BuildError, cache_key, run_tool, tool_identity
from ..c.target import NativeLibrary

CARGO_ARGS = ("build", "--release", "--quiet", "--offline")


def cargo_target_dir(generated: Path, build: Path) -> Path:
    """One cargo target directory per generated tree: two trees of the same crate name
    must never overwrite each other's library."""
    key = hashlib.sha256(str(generated.resolve()).encode()).hexdigest()[:12]
    return (build / "cargo" / key).absolute()


def build_rust(spec: Spec, generated: Path, build: Path) -> Path:
    """The cdylib in the cache ``build``, under a key over the crates' sources, cargo's and
    rustc's identity and the build's arguments: a process never dlopens a stale library."""
    crate = generated / "rust"
    if shutil.which("cargo") is None:
        raise BuildError("cargo is not installed", "install Rust 1.78 or newer (scripts/setup-system, or rustup)")
    folders = (crate, crate / "cdylib")
    sources = [p for folder in folders for p in sorted((*folder.glob("Cargo.*"), *folder.glob("src/*.rs")))]
    toolchain = (tool_identity("cargo"), tool_identity(os.environ.get("RUSTC", "rustc")))
    out = build / f"lib{spec.name}-rust-{cache_key(sources, *toolchain, *CARGO_ARGS)}.so"
    if not out.exists():
        target_dir = cargo_target_dir(generated, build)
        env = {**os.environ, "CARGO_TARGET_DIR": str(target_dir)}
        run_tool(["cargo", *CARGO_ARGS], cwd=crate / "cdylib", env=env)
        tmp = out.with_suffix(f".{os.getpid()}.tmp")
        shutil.copyfile(target_dir / "release" / f"lib{spec.name}_ffi.so", tmp)
        os.replace(tmp, out)
    return out


def load_rust(spec: Spec, generated: Path, build: Path) -> NativeLibrary:
    return NativeLibrary("rust", build_rust(spec, generated, build), spec)

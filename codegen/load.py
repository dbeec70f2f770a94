"""One implementation of a spec by name, built if need be: the reference semantics, or the
generated Python, C or Rust of the spec's generated tree (rendered into the build cache when the
tree was made from another spec)."""

from __future__ import annotations

from pathlib import Path

from wallspec.spec.model import Spec
from wallspec.spec.project import generated_dir

from .build import cache_dir
from .c.target import load_c
from .generate import render_all
from .python.target import PythonModule, load_python
from .rust.target import load_rust
from .targets import IMPLEMENTATIONS, Reference, Target
from .writer import write_tree


def generated_for(spec: Spec, generated: Path, build: Path) -> Path:
    """The generated tree for this spec: ``generated`` if it was made from it, else a
    fresh rendering under ``build`` (e.g. for spec/current_only.yaml)."""
    vectors = generated / "vectors.json"
    if vectors.exists() and f'"sha256": "{spec.sha256}"' in vectors.read_text(encoding="utf-8"):
        return generated
    tree = build / f"generated-{spec.name}-{spec.sha256[:12]}"
    write_tree(tree, render_all(spec))
    return tree


def load_target(
    impl: str, spec: Spec, generated: Path | None = None, build: Path | None = None, sanitize: bool = False
) -> Target:
    """One implementation of the spec by name: reference, python, c or rust. ``generated``
    defaults to the spec's project's tree, ``build`` to the build cache (see :mod:`.build`)."""
    if impl == "reference":
        return Reference(spec)
    generated = generated_dir(spec.path) if generated is None else generated
    build = cache_dir(spec.path) if build is None else build
    return load_built(impl, spec, generated_for(spec, generated, build), build, sanitize)


def load_built(impl: str, spec: Spec, tree: Path, build: Path, sanitize: bool = False) -> Target:
    """One implementation of the spec from ``tree``, a generated tree the caller knows was made
    from it (a simulation worker's copy of the files its job carried), built into ``build``."""
    if impl == "reference":
        return Reference(spec)
    if impl == "python":
        return PythonModule(load_python(spec, tree))
    if impl == "c":
        return load_c(spec, tree, build, sanitize)
    if impl == "rust":
        return load_rust(spec, tree, build)
    raise ValueError(f"unknown implementation '{impl}' — use one of {', '.join(IMPLEMENTATIONS)}")

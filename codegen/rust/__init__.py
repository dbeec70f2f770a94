"""The Rust emitter: a no_std crate, a cdylib crate beside it exporting the C ABI, and the conformance test."""

from __future__ import annotations

from pathlib import Path

from .. import motion_view, package_version
from ..render import environment
from ..view import View

_ENV = environment(Path(__file__).parent)
_FX_TYPES = {8: "i8", 16: "i16", 32: "i32"}


def emit(view: View) -> dict[str, str]:
    """Relative path -> text of every Rust file."""
    context = {
        "v": view,
        "m": motion_view.build(view.spec),
        "p": view.spec.c_prefix,
        "version": package_version(view.spec.sha256),
        "fx_type": _FX_TYPES[view.spec.counter.storage_bits],
        "full_width": view.spec.counter.width_bits == view.spec.counter.storage_bits,
    }
    name = view.spec.name
    lock = _ENV.get_template("Cargo.lock.j2")
    return {
        "rust/Cargo.toml": _ENV.get_template("Cargo.toml.j2").render(context),
        "rust/README.md": _ENV.get_template("README.md.j2").render(context),
        "rust/src/lib.rs": _ENV.get_template("lib.rs.j2").render(context),
        "rust/src/conformance.rs": _ENV.get_template("conformance.rs.j2").render(context),
        "rust/Cargo.lock": lock.render(context, packages=[(name, [])]),
        "rust/cdylib/Cargo.toml": _ENV.get_template("cdylib.Cargo.toml.j2").render(context),
        "rust/cdylib/Cargo.lock": lock.render(context, packages=[(name, []), (f"{name}-ffi", [name])]),
        "rust/cdylib/src/lib.rs": _ENV.get_template("cdylib.lib.rs.j2").render(context),
    }

"""The Rust emitter: a no_std crate with a cdylib exporting the C ABI, and its conformance test."""

from __future__ import annotations

from pathlib import Path

from .. import __version__
from ..render import environment
from ..view import View

_ENV = environment(Path(__file__).parent)
_FX_TYPES = {8: "i8", 16: "i16", 32: "i32"}


def emit(view: View) -> dict[str, str]:
    """Relative path -> text of every Rust file."""
    context = {
        "v": view,
        "p": view.spec.c_prefix,
        "version": __version__,
        "fx_type": _FX_TYPES[view.spec.counter.storage_bits],
        "full_width": view.spec.counter.width_bits == view.spec.counter.storage_bits,
    }
    return {
        "rust/Cargo.toml": _ENV.get_template("Cargo.toml.j2").render(context),
        "rust/src/lib.rs": _ENV.get_template("lib.rs.j2").render(context),
        "rust/src/conformance.rs": _ENV.get_template("conformance.rs.j2").render(context),
    }

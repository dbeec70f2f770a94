"""The C emitter: a header and a source file, C99, tables in flash on AVR."""

from __future__ import annotations

from pathlib import Path

from ..render import environment
from ..view import View

_ENV = environment(Path(__file__).parent)
_FX_TYPES = {8: ("int8_t", "uint8_t"), 16: ("int16_t", "uint16_t"), 32: ("int32_t", "uint32_t")}


def emit(view: View) -> dict[str, str]:
    """Relative path -> text of every C file."""
    counter = view.spec.counter
    width, bits = counter.width_bits, counter.storage_bits
    fx_type, ufx_type = _FX_TYPES[bits]
    full = width == bits  # the store cannot hold a value outside the counter's range
    context = {
        "v": view,
        "p": view.spec.c_prefix,
        "P": view.spec.c_prefix.upper(),
        "guard": f"{view.spec.name.upper()}_H",
        "fx_type": fx_type,
        "ufx_type": ufx_type,
        "full_width": full,
        # INT*_MIN spelled so it is an int-typed constant expression of the right width.
        "fx_min": f"INT{width}_MIN" if full else str(counter.min),
        "fx_max": f"INT{width}_MAX" if full else str(counter.max),
        # The flat table index fits a byte up to 16 states: cheaper on an 8-bit MCU.
        "index_type": "uint8_t" if len(view.spec.states) ** 2 <= 256 else "uint16_t",
    }
    name = view.spec.name
    return {
        f"c/{name}.h": _ENV.get_template("wallfollow.h.j2").render(context),
        f"c/{name}.c": _ENV.get_template("wallfollow.c.j2").render(context),
    }

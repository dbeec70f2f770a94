"""The simulator's compiled hot loops, built with the system C compiler into one library:
``lidar_cast.c``, the ray caster called once per scan through ctypes (cast + noise in one
call), and ``physics_hold.c``, the physics hold between two scans (:mod:`sim.physics`).

The library is compiled on first use into the build cache (:mod:`wallspec.codegen.build`:
``$WALLSPEC_CACHE_DIR``, else the installed package's project's ``build/``) under a key over
the sources, the compiler and the flags, written atomically so parallel processes share it.
Without a working compiler :func:`native_library` returns None and the simulator keeps the
numpy caster (:class:`sim.lidar.RayCaster`), which stays the reference the compiled one is
tested against.
"""

from __future__ import annotations

import ctypes
import functools
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from wallspec.codegen.build import NUMPY_EXACT_FLAGS, BuildError, c_library, cache_dir
from wallspec.sim.geometry import FloatArray

Float32Array = NDArray[np.float32]

if TYPE_CHECKING:
    from wallspec.sim.lidar import RayCaster

SOURCES = (Path(__file__).with_name("lidar_cast.c"), Path(__file__).with_name("physics_hold.c"))


class _Caster(ctypes.Structure):
    _fields_ = [
        ("beams", ctypes.c_int64),
        ("faces", ctypes.c_int64),
        ("prims", ctypes.c_int64),
        ("inv", ctypes.c_double),
        ("widen", ctypes.c_double),
        ("r2", ctypes.c_double),
        ("max_range", ctypes.c_double),
        ("pts", ctypes.c_void_p),
        ("rr", ctypes.c_void_p),
        ("nlc", ctypes.c_void_p),
        ("zb", ctypes.c_void_p),
        ("out", ctypes.c_void_p),
        ("normal", ctypes.c_void_p),
        ("uniform", ctypes.c_void_p),
        ("noise_std", ctypes.c_float),
        ("dropout", ctypes.c_float),
        ("third", ctypes.c_float),
        ("two_thirds", ctypes.c_float),
    ]


@functools.cache
def native_library() -> ctypes.CDLL | None:
    """The loaded library, or None when it cannot be built here."""
    try:
        lib = ctypes.CDLL(str(c_library("simnative", SOURCES, NUMPY_EXACT_FLAGS, cache_dir())))
    except (OSError, BuildError):
        return None
    fn = lib.ls_scan
    fn.restype = None
    fn.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_double, ctypes.c_int64]
    hold = lib.ph_advance
    hold.restype = None
    hold.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int64]
    return lib


class NativeCaster:
    """A :class:`sim.lidar.RayCaster`'s primitives handed to the compiled caster once; then one
    foreign call per scan, which writes into a buffer of this object (returned as a copy)."""

    def __init__(self, caster: RayCaster, lib: ctypes.CDLL) -> None:
        # Keep the arrays alive: the struct holds raw pointers into them.
        self._keep = {name: np.ascontiguousarray(a) for name, a in caster.primitives().items()}
        self._out = np.empty(caster.beams)
        self._block: list[Float32Array | None] = []
        self._rows = 0
        self._struct = _Caster(
            caster.beams,
            caster.faces,
            caster.prims,
            caster.beams / (2.0 * np.pi),
            caster.widen_rad,
            caster.radius * caster.radius,
            caster.max_range,
            *(self._keep[name].ctypes.data for name in ("pts", "rr", "nlc", "zb")),
            self._out.ctypes.data,
        )
        self._ptr = ctypes.addressof(self._struct)
        self._scan = lib.ls_scan
        self.beams = caster.beams
        self.max_range = caster.max_range

    def cast(self, x: float, y: float, heading: float) -> FloatArray:
        """As :meth:`sim.lidar.RayCaster.cast`."""
        self._scan(self._ptr, x, y, heading, -1)
        return self._out.copy()

    def set_noise(
        self, normal: Float32Array | None, uniform: Float32Array | None, noise_std: float, dropout: float
    ) -> None:
        """The block of draws :meth:`scan` reads, (rows, beams) float32 each, or None when not
        drawn (no noise / no dropouts), and the model's two parameters."""
        block = [None if a is None else np.ascontiguousarray(a, dtype=np.float32) for a in (normal, uniform)]
        rows = {a.shape[0] for a in block if a is not None}
        if len(rows) > 1 or any(a.shape[1:] != (self.beams,) for a in block if a is not None):
            raise ValueError("noise draws must all be (rows, beams)")
        self._rows = rows.pop() if rows else 0
        self._block = block  # kept alive while the struct points into it
        st = self._struct
        st.normal, st.uniform = (None if a is None else a.ctypes.data for a in block)
        third = dropout / 3.0
        st.noise_std, st.dropout, st.third, st.two_thirds = noise_std, dropout, third, 2.0 * third

    def scan(self, x: float, y: float, heading: float, row: int) -> FloatArray:
        """Cast, add the noise of row ``row`` of the block given to :meth:`set_noise`, replace
        the dropped beams (as :meth:`sim.lidar.Lidar.scan` does in numpy)."""
        if not 0 <= row < self._rows:
            raise IndexError("noise row out of range")
        self._scan(self._ptr, x, y, heading, row)
        return self._out.copy()

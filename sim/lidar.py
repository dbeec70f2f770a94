"""A 2-D lidar: a numpy ray caster over the world's wall segments, and sector perception.

Ray casting
    Every wall is a segment of radius ``wall_radius`` (a capsule), exactly as the pymunk shapes
    that do the collisions.  A beam's range is the distance from the lidar (the robot centre) to
    the first capsule surface along the beam: the face of the capsule that looks towards the
    lidar, or one of its round end caps.  All beams and all segments are handled at once in
    numpy (no Python work per beam), about 40x faster than 360 calls of pymunk's
    ``segment_query_first``, with which it agrees to ~1e-12 m (``tests/sim/test_sim_lidar.py``).
    :mod:`sim.lidar_native` runs the same algorithm on the same primitives in C, with the noise,
    in one foreign call per scan; the numpy caster stays the fallback and the reference.
    The one known difference is chipmunk's: from a point within the wall radius of a wall's
    extended centre line, beyond the wall's end, chipmunk may report a ray at the face line
    although it entered the capsule earlier through the end cap; we report the cap.

Perception is not here: the closed loop hands every scan to the generated perception of the
target under test (``wf_perceive_ex`` and its Python and Rust twins), whose invalid-beam policy
the spec declares (``sensing.beams``).  This module only makes the scan: the ray casting, and the
faults (noise, dropouts, a blinded sector).

Beam ``i`` of ``n`` points ``i * 360 / n`` degrees counter-clockwise from the heading: the scan's
``angle_min`` is 0 and its ``angle_increment`` ``2 pi / n`` (:func:`scan_angles`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
import pymunk
from numpy.typing import NDArray

from wallspec.sim.geometry import FloatArray, closed_edges, open_edges, signed_area
from wallspec.sim.lidar_native import NativeCaster, native_library
from wallspec.sim.robot import LIDAR_DROPOUT, LIDAR_NOISE_M, Sector
from wallspec.sim.world import World
from wallspec.spec import semantics

BoolArray = NDArray[np.bool_]


@dataclass(frozen=True)
class LidarConfig:
    """The simulated lidar.  Noise is Gaussian on finite readings; ``dropout`` is the probability
    that a beam returns garbage instead: a third each ``0``, ``NaN`` and ``inf``."""

    beams: int = 360
    range_m: float = 10.0
    rate_hz: float = 10.0
    noise_std_m: float = LIDAR_NOISE_M
    dropout: float = LIDAR_DROPOUT
    #: ``compiled``: the C caster of :mod:`sim.lidar_native` when it builds here, else numpy;
    #: ``numpy``: always :class:`RayCaster` (the reference).  Both give the same ranges.
    caster: Literal["compiled", "numpy"] = "compiled"

    def __post_init__(self) -> None:
        if self.beams < 1:
            raise ValueError("beams must be >= 1")
        if not self.range_m > 0:
            raise ValueError("range_m must be > 0")
        if not self.rate_hz > 0:
            raise ValueError("rate_hz must be > 0")
        if self.noise_std_m < 0 or not 0.0 <= self.dropout < 1.0:
            raise ValueError("noise_std_m must be >= 0 and dropout in [0, 1)")
        if self.caster not in ("compiled", "numpy"):
            raise ValueError("caster must be 'compiled' or 'numpy'")


_WIDEN_RAD = 1e-9


def beam_angles_deg(beams: int) -> FloatArray:
    """Beam angles, degrees counter-clockwise from the heading, beam 0 straight ahead."""
    return np.arange(beams, dtype=np.float64) * (360.0 / beams)


class RayCaster:
    """Casts all beams of one scan against a fixed set of capsule walls.

    The walls are described by their surface primitives: *faces* (a wall's long side, i.e. its
    centre line offset by the radius to its left) and round *caps* (discs of the wall radius at
    segment ends).  From the lidar's position every face turned towards it, and every cap,
    covers one contiguous, exactly computed range of beam indices; within that range every beam
    hits the primitive, so the hit distance needs no further test: a face at perpendicular
    distance h is hit at h / cos(angle to its normal), a cap at the near root of the ray/circle
    equation.  The (beam, primitive) pairs are expanded with ``np.repeat`` and reduced per beam
    with ``np.minimum.at``.  Points are complex numbers (x + iy), which keeps the number of numpy
    calls per scan small: that call count, not the arithmetic, is what costs.

    The first hit of a union of capsules is the nearest primitive hit, because a ray from
    outside must enter through a turned-towards face or a cap.  :meth:`from_segments` keeps both
    faces of every segment and every cap (valid anywhere outside the walls);
    :meth:`from_world` keeps only the faces towards free space and the caps that free space can
    see (valid for origins in the world's free space, about half the primitives).
    """

    def __init__(
        self,
        faces: FloatArray,
        caps: FloatArray,
        wall_radius: float,
        beams: int,
        max_range: float,
    ) -> None:
        seg = np.asarray(faces, dtype=np.float64).reshape(-1, 4)
        cap_xy = np.asarray(caps, dtype=np.float64).reshape(-1, 2)
        if beams < 1:
            raise ValueError("beams must be >= 1")
        r = float(wall_radius)
        if r < 0.0:
            raise ValueError("wall_radius must be >= 0")
        self.radius = r
        self.max_range = float(max_range)
        self._n = int(beams)
        self._inv = beams / (2.0 * math.pi)  # beam indices per radian
        self._zb = np.exp(1j * np.arange(beams) * (2.0 * math.pi / beams))
        a = seg[:, 0] + 1j * seg[:, 1]
        b = seg[:, 2] + 1j * seg[:, 3]
        e = b - a
        length = np.abs(e)
        if np.any(length <= 0.0):
            raise ValueError("zero-length wall segment")
        nl = 1j * e / length  # left unit normal of a -> b
        face_a = a + r * nl
        face_b = b + r * nl
        caps_c = (cap_xy[:, 0] + 1j * cap_xy[:, 1]) if r > 0.0 else np.zeros(0, complex)
        f, c = len(face_a), len(caps_c)
        k = f + c
        self._f, self._k = f, k
        # Layout: [face starts | caps | face ends | caps]; an interval is [first half, second half].
        self._pts = np.concatenate([face_a, caps_c, face_b, caps_c])
        self._rr = np.concatenate([np.zeros(f), np.full(c, r), np.zeros(f), np.full(c, r)])
        self._sgn = np.concatenate([-np.ones(k), np.ones(k)])
        self._nlc = np.conj(nl)
        self._arange_k = np.arange(k)
        self._arange_p = np.arange(beams * k + 1)
        self._inf = np.full(beams, np.inf)
        self._r2 = r * r

    @classmethod
    def from_segments(cls, segments: FloatArray, wall_radius: float, beams: int, max_range: float) -> RayCaster:
        """Both faces of every segment and a cap at every end point."""
        seg = np.asarray(segments, dtype=np.float64).reshape(-1, 4)
        faces = np.vstack([seg, seg[:, [2, 3, 0, 1]]])
        caps = np.unique(np.vstack([seg[:, 0:2], seg[:, 2:4]]), axis=0)
        return cls(faces, caps, wall_radius, beams, max_range)

    @classmethod
    def from_world(cls, world: World, wall_radius: float, beams: int, max_range: float) -> RayCaster:
        """Only what free space can see: polygon faces on the free side (inside the boundary,
        outside obstacles), caps only at polygon corners that point into free space, and both
        faces plus every vertex cap of thin walls."""
        faces: list[FloatArray] = []
        caps: list[FloatArray] = []
        for i, poly in enumerate(world.walls):
            p = np.asarray(poly, dtype=np.float64)
            ccw = signed_area(poly) > 0.0
            # Free space on the left of every edge: boundary counter-clockwise, obstacles
            # clockwise.
            if ccw != (i == 0):
                p = p[::-1]
            faces.append(closed_edges(p))
            prev_e = p - np.roll(p, 1, axis=0)
            next_e = np.roll(p, -1, axis=0) - p
            turn = prev_e[:, 0] * next_e[:, 1] - prev_e[:, 1] * next_e[:, 0]
            # A right turn (free side on the left) is a corner jutting into free space.
            caps.append(p[turn < 0.0])
        for line in world.segments:
            e = open_edges(line)
            faces += [e, e[:, [2, 3, 0, 1]]]
            caps.append(np.asarray(line, dtype=np.float64))
        return cls(
            np.vstack(faces) if faces else np.zeros((0, 4)),
            np.vstack(caps) if caps else np.zeros((0, 2)),
            wall_radius,
            beams,
            max_range,
        )

    @property
    def beams(self) -> int:
        return self._n

    @property
    def faces(self) -> int:
        return self._f

    @property
    def prims(self) -> int:
        """Faces plus caps."""
        return self._k

    widen_rad = _WIDEN_RAD

    def primitives(self) -> dict[str, NDArray[np.generic]]:
        """The precomputed arrays :meth:`cast` works on, for the compiled caster."""
        return {"pts": self._pts, "rr": self._rr, "nlc": self._nlc, "zb": self._zb}

    def cast(self, x: float, y: float, heading: float) -> FloatArray:
        """Ranges of all beams from (x, y) with the given heading (radians); ``inf`` where no
        wall is within ``max_range``.  The origin must be outside every wall."""
        f, k, n, inv = self._f, self._k, self._n, self._inv
        if k == 0:
            return self._inf.copy()
        rel = self._pts - complex(x, y)
        dist = np.abs(rel)
        # Beam-index interval of every primitive: [bearing of start, bearing of end] for
        # faces, bearing -/+ the half angle the disc subtends for caps.
        lohi = np.arctan2(rel.imag, rel.real)
        half = np.arcsin(np.fmin(self._rr / dist, 1.0))
        # Widen every interval by a hair so that a beam exactly through a face end point is
        # kept whatever the rounding (it then hits the face line at that point).
        half += _WIDEN_RAD
        half *= self._sgn
        lohi += half
        lohi *= inv
        lohi -= heading * inv
        lo = lohi[:k]
        span = lohi[k:] - lo
        span %= n
        ilo = np.ceil(lo)
        span += lo
        ihi = np.floor(span)
        cnt = np.empty(k, np.intp)
        np.subtract(ihi, ilo, out=cnt, casting="unsafe")
        cnt += 1
        # Minus the distance from the origin to each face line; faces turned away get no beams.
        hneg = (rel[:f] * self._nlc).real
        cnt[:f][hneg >= 0.0] = 0
        np.maximum(cnt, 0, out=cnt)
        csum = np.cumsum(cnt)
        pairs = int(csum[-1])
        face_pairs = int(csum[f - 1]) if f else 0
        prim = np.repeat(self._arange_k, cnt)
        off = ilo.astype(np.intp)
        off -= csum
        off += cnt
        beam = np.repeat(off, cnt)
        beam += self._arange_p[:pairs]
        beam %= n
        # cos of the angle between beam and face normal / projection of the cap centre.
        q = np.concatenate([self._nlc, np.conj(rel[f:k])])
        q *= complex(math.cos(heading), math.sin(heading))
        val = (self._zb.take(beam) * q.take(prim)).real
        t = np.empty(pairs)
        np.divide(hneg.take(prim[:face_pairs]), val[:face_pairs], out=t[:face_pairs])
        tc = val[face_pairs:]
        dk = dist[:k]
        qq = dk * dk
        qq -= self._r2
        disc = tc * tc
        disc -= qq.take(prim[face_pairs:])
        np.maximum(disc, 0.0, out=disc)
        np.sqrt(disc, out=disc)
        np.subtract(tc, disc, out=t[face_pairs:])
        best = self._inf.copy()
        np.minimum.at(best, beam, t)
        best[best > self.max_range] = np.inf
        return best


def scan_angles(beams: int) -> tuple[float, float]:
    """(angle_min, angle_increment) in radians, as a sensor_msgs/LaserScan would carry them."""
    return 0.0, 2.0 * math.pi / beams


def sector_beams(sector: Sector, beams: int) -> BoolArray:
    """The beams of a scan that the perception counts in ``sector`` (for blinding it): the
    spec's half-open arcs on the angles as the perception receives them; none for a sector
    narrower than the beam spacing."""
    start, span = semantics.arc(sector.from_deg, sector.to_deg)
    angle_min, increment = (semantics.angle_code(a) for a in scan_angles(beams))
    inside = np.array(
        [semantics.in_arc(semantics.wrap_mdeg(angle_min + i * increment), start, span) for i in range(beams)],
        dtype=bool,
    )
    return inside  # a sector between two beams holds none: the perception counts it blocked


class Lidar:
    """Caster + noise model; the same seed gives the same scans for the same poses.

    Noise and dropouts are drawn in blocks of scans ahead of time (the draws do not depend on
    the trajectory), which keeps the per-scan cost to a couple of array operations.  With the
    compiled caster (``LidarConfig.caster``, the default) the raw float32 draws go to C and one
    foreign call per scan casts and applies them; the numpy path applies them in numpy.  Both
    give the same scans."""

    _BLOCK = 256

    def __init__(
        self,
        config: LidarConfig,
        caster: RayCaster,
        rng: np.random.Generator,
    ) -> None:
        if caster.beams != config.beams or caster.max_range != config.range_m:
            raise ValueError("caster and lidar config disagree on beams or range")
        self.config = config
        self.caster = caster
        self._rng = rng
        self._row = self._BLOCK
        self._noise = np.zeros((0, config.beams))
        self._drop = np.zeros((0, config.beams), dtype=bool)
        self._drop_value = np.zeros((0, config.beams))
        lib = native_library() if config.caster == "compiled" else None
        self._native = NativeCaster(caster, lib) if lib is not None and caster.prims else None

    @property
    def compiled(self) -> bool:
        """True when scans go through the compiled caster."""
        return self._native is not None

    def _refill(self) -> None:
        cfg, b, n = self.config, self._BLOCK, self.config.beams
        z = self._rng.standard_normal((b, n), dtype=np.float32) if cfg.noise_std_m > 0 else None
        u = self._rng.random((b, n), dtype=np.float32) if cfg.dropout > 0 else None
        self._row = 0
        if self._native is not None:
            self._native.set_noise(z, u, cfg.noise_std_m, cfg.dropout)
            return
        if z is not None:
            z *= np.float32(cfg.noise_std_m)
            self._noise = z.astype(np.float64)
        else:
            self._noise = np.zeros((b, n))
        uu: NDArray[np.floating[Any]] = np.ones((b, n)) if u is None else u
        self._drop = uu < cfg.dropout
        # A third of the garbage readings each: 0, NaN, inf (a beam that "saw nothing").
        third = cfg.dropout / 3.0
        self._drop_value = np.where(uu < third, 0.0, np.where(uu < 2.0 * third, np.nan, np.inf))

    def scan(self, x: float, y: float, heading: float) -> FloatArray:
        cfg = self.config
        native = self._native
        if cfg.noise_std_m == 0.0 and cfg.dropout == 0.0:
            return self.caster.cast(x, y, heading) if native is None else native.cast(x, y, heading)
        if self._row >= self._BLOCK:
            self._refill()
        i = self._row
        self._row += 1
        if native is not None:
            return native.scan(x, y, heading, i)
        r = self.caster.cast(x, y, heading)
        r += self._noise[i]
        r[r > cfg.range_m] = np.inf
        np.copyto(r, self._drop_value[i], where=self._drop[i])
        return r


def pymunk_scan(space: pymunk.Space, x: float, y: float, heading: float, beams: int, range_m: float) -> FloatArray:
    """The same scan with one pymunk ``segment_query_first`` per beam: the reference the
    numpy caster is tested against, and the baseline of its benchmark."""
    out = np.full(beams, np.inf)
    everything = pymunk.ShapeFilter()
    for i, a in enumerate(np.radians(beam_angles_deg(beams)).tolist()):
        end = (x + range_m * math.cos(heading + a), y + range_m * math.sin(heading + a))
        hit = space.segment_query_first((x, y), end, 0.0, everything)
        if hit is not None:
            out[i] = hit.alpha * range_m
    return out

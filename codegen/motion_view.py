"""The language-neutral view of perception and motion: the sector arcs, the beam policy and
the wall-following law in the integers every target computes with (from spec/semantics.py,
so the templates only format)."""

from __future__ import annotations

from dataclasses import dataclass, replace

from wallspec.spec import semantics
from wallspec.spec.model import DIRECTIONS, Direction, Spec


@dataclass(frozen=True)
class Arc:
    """One sector as the half-open arc [start, start + span) in millidegrees."""

    name: str
    bit: int
    start: int
    span: int
    from_deg: float
    to_deg: float


@dataclass(frozen=True)
class SideView:
    """The wall followed when the counter says ``way``."""

    way: Direction
    sensor: str
    bit: int
    bearing_mdeg: int
    sign: int  # +1: the wall is on the left (omega grows with the distance error)
    mask: int  # the bits of every sector searched for the wall (``sensor`` and ``also``)
    searched: tuple[str, ...]  # their names, ``sensor`` first

    @property
    def sectors_text(self) -> str:
        """The sectors searched, for a comment: "left sector" or "left and front_left sectors"."""
        names = self.searched
        if len(names) == 1:
            return f"{names[0]} sector"
        return f"{', '.join(names[:-1])} and {names[-1]} sectors"

    @property
    def sector_bits(self) -> tuple[int, ...]:
        """The sectors searched for the wall, by bit, lowest first."""
        return tuple(bit for bit in range(self.mask.bit_length()) if self.mask >> bit & 1)


@dataclass(frozen=True)
class Command:
    """An action's declared motion in milli-units (int16)."""

    name: str
    code: int
    v_mmps: int
    omega_mradps: int
    origin: str


@dataclass(frozen=True)
class MotionView:
    arcs: tuple[Arc, ...]
    threshold_mm: int  # at most RANGE_NONE, so "no return" is never near
    empty_blocked: bool
    sensing_origin: str
    sides: tuple[SideView, ...]  # (cw, ccw), or () without a motion block
    gains: semantics.Gains | None
    follow: str | None
    commands: tuple[Command, ...]
    invalid: Command
    motion_origin: str
    guard: semantics.Guard | None  # the collision guard, None when the spec switches it off
    safety_origin: str  # where the safety block is written, or the defaults it takes (no parentheses: it goes in some)
    sin_table: tuple[int, ...] = semantics.SIN_TABLE

    @property
    def mask(self) -> int:
        return (1 << len(self.arcs)) - 1

    @property
    def code_min(self) -> int:
        return min(c.code for c in self.commands)

    @property
    def by_code(self) -> tuple[Command, ...]:
        """One entry per code from the lowest to the highest: a code no action has moves as
        the invalid action."""
        known = {c.code: c for c in self.commands}
        codes = range(self.code_min, max(known) + 1)
        return tuple(
            known.get(code, replace(self.invalid, name=f"no action, as {self.invalid.name}", code=code))
            for code in codes
        )


def build(spec: Spec) -> MotionView:
    sensing = spec.locations.get("sensing")
    arcs = tuple(Arc(s.name, s.index, *semantics.sensor_arc(s), s.from_deg, s.to_deg) for s in spec.sensors)
    bits = {a.name: a.bit for a in arcs}
    g = semantics.gains(spec)
    sides: tuple[SideView, ...] = ()
    if spec.motion is not None and g is not None:
        sides = tuple(
            SideView(
                way,
                spec.motion.sides[way].sensor,
                bits[spec.motion.sides[way].sensor],
                g.bearing_mdeg[way],
                1 if g.bearing_mdeg[way] >= 0 else -1,
                sum(1 << bits[name] for name in spec.motion.sides[way].sensors),
                tuple(spec.motion.sides[way].sensors),
            )
            for way in DIRECTIONS
        )
    commands = tuple(
        Command(
            a.name,
            a.code,
            semantics.milli16(a.v_mps),
            semantics.milli16(a.omega_radps),
            f"{spec.path}:{a.location.line}",
        )
        for a in spec.actions
    )
    return MotionView(
        arcs=arcs,
        threshold_mm=min(semantics.milli(spec.threshold_m), semantics.RANGE_NONE),
        empty_blocked=spec.beams.empty_sector_blocked,
        sensing_origin=f"{spec.path}:{sensing.line}" if sensing else spec.path,
        sides=sides,
        gains=g,
        follow=spec.motion.follow_action if spec.motion else None,
        commands=commands,
        invalid=next(c for c in commands if c.name == spec.invalid_action),
        motion_origin=f"{spec.path}:{spec.motion.location.line}" if spec.motion else "",
        guard=semantics.guard(spec),
        safety_origin=(
            f"{spec.path}:{spec.safety.location.line}"
            if spec.safety.location
            else f"{spec.path}, no safety block: the defaults"
        ),
    )

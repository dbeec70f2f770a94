"""A classic continuous wall follower: the baseline a rule base is measured against.

Not generated from the spec: it is the controller ROS and F1TENTH users write, given the spec's
follow distance, forward speed and turn-rate limit (:func:`follower_from_spec`).  Per scan:

* the followed side is chosen once, at the first scan: the side with the nearer return
  abeam (within 30 degrees of it: the wall the robot starts along, not an obstacle ahead);
* any return within the body's margin: turn in place away from the followed wall;
* an opening on the followed side -- a run of headings, at least ``opening_deg`` round towards
  the wall from the first heading that keeps the follow distance for ``follow_free_m``, along
  which the body (``opening_clearance_m``) fits for ``opening_m``: a corridor's mouth, the gap
  between an obstacle and the wall.  It steers to the heading in it with the most room, turning
  in place while that is more than 60 degrees off or something is just ahead.  None is looked
  for in a passage narrower than 2d (no heading keeps d there): the centring drives along it;
* ``omega = gain_distance * (d_side - target) + gain_bearing * psi``, mirrored for a wall on the
  right and capped at ``omega_max``, where ``d_side`` is the nearest return on the followed
  side, ``psi`` its bearing minus 90 degrees, and ``target`` the follow distance, or the middle
  of a passage narrower than ``centre_below_m``: ``d_side`` plus the other side's nearest
  return across the way (its lateral offset, abeam or up to ``look_ahead_m`` ahead);
* blocked (a return in the body's path within the stop distance ahead; in a passage narrower
  than 2d, only just ahead): turn in place away from the followed wall.  A turn in place goes
  on the way it started until the robot drives again;
* the nearest return on the followed side is behind (the wall ends at a convex corner): round
  the corner at ``corner_m``, slowing to the speed at which the turn-rate limit allows it;
* no return on the followed side within ``engage_m``: arc towards it.

Readings of 0, NaN or inf (dropouts, no return) are ignored.  Action codes in the run log:
1 follow (arc or straight), 2 turn in place; ``k`` is 0 (it has no discrete state).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wallspec.sim.geometry import FloatArray
from wallspec.sim.robot import DEFAULT_ROBOT_RADIUS_M
from wallspec.spec.model import Spec

FOLLOW, TURN = 1, 2
ACTIONS = {FOLLOW: "follow", TURN: "turn in place"}
IMPL = "follower"


@dataclass(frozen=True)
class FollowerConfig:
    follow_distance_m: float
    speed_mps: float
    omega_max_radps: float
    centre_below_m: float
    gain_distance: float = 1.25
    gain_bearing: float = 1.0
    radius_m: float = DEFAULT_ROBOT_RADIUS_M
    margin_m: float = 0.06  # body surface to wall the follower keeps in any case
    engage_m: float = 2.0
    #: distance kept round a corner where the followed wall ends (behind the robot), at the speed
    #: that allows: so the robot turns into a passage narrower than 2d instead of passing it
    corner_m: float = 0.4
    behind_deg: float = 110.0
    look_ahead_m: float = 1.5
    #: an opening on the followed side (a corridor's mouth, the gap between an obstacle and the
    #: wall) is a way at least this long where the body fits with ``opening_clearance_m`` ...
    opening_m: float = 1.5
    opening_clearance_m: float = DEFAULT_ROBOT_RADIUS_M + 0.05
    #: ... at least this far round towards the wall from the way that keeps the follow distance
    opening_deg: float = 30.0
    #: how far ahead the way that keeps the follow distance must be free
    follow_free_m: float = 0.5


def follower_from_spec(spec: Spec, radius_m: float = DEFAULT_ROBOT_RADIUS_M) -> FollowerConfig:
    """The spec's follow distance, forward speed and turn-rate limit (and its gains)."""
    speed = max(a.v_mps for a in spec.actions)
    omega = max(abs(a.omega_radps) for a in spec.actions)
    m = spec.motion
    if m is None:
        return FollowerConfig(spec.threshold_m, speed, omega, 2.0 * spec.threshold_m, radius_m=radius_m)
    return FollowerConfig(
        m.follow_distance_m, speed, m.omega_max_radps, m.centre_below_m, m.gain_distance, m.gain_bearing,
        radius_m=radius_m,
    )


#: The headings a way is looked for in, from the followed side (+, abeam and a little behind it)
#: round to the other; relative to the robot's heading, the followed side made the left.
WAYS_RAD = np.radians(np.arange(100.0, -100.5, -2.0))


def way_clearance(x: FloatArray, y: FloatArray, length_m: float) -> FloatArray:
    """Per heading of :data:`WAYS_RAD`: the largest radius of a disc that can travel
    ``length_m`` straight that way from the robot without touching a return at (x, y)."""
    c, s = np.cos(WAYS_RAD)[:, None], np.sin(WAYS_RAD)[:, None]
    along = c * x + s * y
    across = np.abs(c * y - s * x)
    beyond = np.hypot(along - length_m, across)
    reach = np.where(along > length_m, beyond, np.where(along > 0.0, across, np.inf))
    found: FloatArray = reach.min(axis=1, initial=np.inf)
    return found


class WallFollower:
    """The follower as the simulator drives it (:class:`sim.robot.Ticker`)."""

    def __init__(self, config: FollowerConfig) -> None:
        self.config = config
        self.side: float | None = None  # +1 the wall on the left, -1 on the right
        self.fx = 0
        self._turning = 0.0  # the sign of the turn in place it is in, or 0

    def tick(self, ranges_m: FloatArray, angle_min: float, angle_increment: float) -> tuple[int, int, float, float]:
        k, action, v, omega = self._decide(ranges_m, angle_min, angle_increment)
        # A turn in place goes on the way it started until it drives again: two reasons to turn
        # (the way in front, an opening behind) that want opposite ways must not trade scans.
        if action == TURN:
            if self._turning and omega * self._turning < 0.0:
                omega = -omega
            self._turning = math.copysign(1.0, omega)
        else:
            self._turning = 0.0
        return k, action, v, omega

    def _decide(self, ranges_m: FloatArray, angle_min: float, angle_increment: float) -> tuple[int, int, float, float]:
        c = self.config
        r = np.asarray(ranges_m, dtype=np.float64)
        a = angle_min + angle_increment * np.arange(len(r))
        a = (a + math.pi) % (2.0 * math.pi) - math.pi
        ok = np.isfinite(r) & (r > 0.0)
        r, a = r[ok], a[ok]
        left, right = (a > 0.0) & (a < math.pi), (a < 0.0) & (a > -math.pi)
        if self.side is None:
            # The wall it starts along is abeam (an obstacle nearer ahead or behind is not it).
            abeam = np.abs(np.abs(a) - 0.5 * math.pi) < math.radians(30.0)
            nearest_left = r[left & abeam].min(initial=math.inf)
            nearest_right = r[right & abeam].min(initial=math.inf)
            self.side = 1.0 if nearest_left <= nearest_right else -1.0
        s = self.side
        mine, other = (left, right) if s > 0 else (right, left)
        x, y = r * np.cos(a), r * np.sin(a)
        ahead = (x > 0.0) & (np.abs(y) < c.radius_m + c.margin_m)
        stop = c.follow_distance_m if c.follow_distance_m > c.radius_m + c.margin_m else c.radius_m + 2 * c.margin_m
        front = x[ahead].min(initial=math.inf)
        nearest = r.min(initial=math.inf)
        if not r[mine].size:
            return 0, FOLLOW, c.speed_mps, s * c.omega_max_radps
        i = int(np.argmin(r[mine]))
        d_side, bearing = float(r[mine][i]), float(a[mine][i])
        # The other side's nearest wall across the way: abeam, or ahead within the look-ahead
        # (an obstacle ahead that narrows the way is centred on before it blocks).
        across = other & (x > -c.radius_m) & (x < c.look_ahead_m)
        d_other = float(np.abs(y[across]).min(initial=math.inf))
        narrow = d_side + d_other < c.centre_below_m
        rounding = s * bearing > math.radians(c.behind_deg)
        target = 0.5 * (d_side + d_other) if narrow else c.follow_distance_m
        if rounding:
            target = min(target, c.corner_m)
        # In a passage narrower than 2d the centring turns it along the passage: only what is
        # in the body's way just ahead blocks it there.
        blocked_at = c.radius_m + 2 * c.margin_m if narrow else stop
        if nearest < c.radius_m + c.margin_m:
            return 0, TURN, 0.0, -s * c.omega_max_radps
        opening = self._opening(x, s * y) if d_side <= c.engage_m else None
        if opening is not None:
            # The way into it is free, so turning in place towards it is safe; it drives on
            # once it faces it, and the way just ahead is clear.
            omega = s * max(-c.omega_max_radps, min(c.omega_max_radps, c.gain_bearing * opening))
            slow = min(1.0, max(0.0, (math.radians(60.0) - abs(opening)) / math.radians(40.0)))
            if front < c.radius_m + 2 * c.margin_m:
                slow = 0.0
            return 0, FOLLOW if slow > 0.0 else TURN, c.speed_mps * slow, omega
        if front < blocked_at:
            return 0, TURN, 0.0, -s * c.omega_max_radps
        if d_side > c.engage_m:
            return 0, FOLLOW, c.speed_mps, s * c.omega_max_radps
        psi = s * bearing - 0.5 * math.pi
        omega = s * (c.gain_distance * (d_side - target) + c.gain_bearing * psi)
        omega = max(-c.omega_max_radps, min(c.omega_max_radps, omega))
        speed = min(c.speed_mps, c.omega_max_radps * target) if rounding else c.speed_mps
        return 0, FOLLOW, speed, omega

    def _opening(self, x: FloatArray, y: FloatArray) -> float | None:
        """The heading (radians, the followed side +) into an opening on the followed side, or
        None: the followed side's first run of headings where the body fits for
        ``opening_m``, beyond ``opening_deg`` from the first heading that keeps the follow
        distance for ``follow_free_m`` (none in a passage narrower than 2d); the heading in it
        with the most room up to d (the middle of those)."""
        c = self.config
        # Returns farther than the way plus d cannot narrow it below d: leave them out.
        near = np.hypot(x, y) < c.opening_m + c.follow_distance_m
        x, y = x[near], y[near]
        keeps = np.flatnonzero(way_clearance(x, y, c.follow_free_m) >= c.follow_distance_m)
        if not len(keeps):  # in a passage: the centring drives along it
            return None
        room = np.minimum(way_clearance(x, y, c.opening_m), c.follow_distance_m)
        fits = (room >= c.opening_clearance_m) & (WAYS_RAD - WAYS_RAD[keeps[0]] >= math.radians(c.opening_deg))
        if not fits.any():
            return None
        first = int(np.argmax(fits))
        last = first + int(np.argmin(fits[first:])) if not fits[first:].all() else len(fits)
        run = room[first:last]
        best = np.flatnonzero(run >= run.max() - 1e-9)
        return float(WAYS_RAD[first + int(best[len(best) // 2])])

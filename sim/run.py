"""The closed loop: lidar scan -> controller.perceive -> controller.step -> controller.command.

All three controller calls are the generated code of the target under test (perception,
decision and velocity command), so a lap exercises what the firmware runs.

Timing: physics runs at a fixed ``physics_hz`` (default 50 Hz); the lidar scans at
``lidar.rate_hz`` (10 Hz).  At every scan the controller is stepped exactly once and its action
is held for the ``physics_hz / rate_hz`` physics steps until the next scan.  Everything the loop
does is determined by (world, robot, controller, config, seed): the seed drives the lidar noise
and dropouts, pymunk is deterministic, so the same inputs give the same ``actions_sha256``.

A run stops at the strict lap (see :mod:`sim.laps`), when it is stuck (no new ground and no
progress round the wall for ``SimConfig.stuck_after_s``, :class:`sim.laps.StuckWatch`; never
after the lap), or at ``max_time_s``.
"""

from __future__ import annotations

import hashlib
import math
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from wallspec.sim.geometry import FloatArray, point_segment_distances
from wallspec.sim.laps import (
    DEFAULT_CRITERIA,
    STUCK_AFTER_S,
    LapCriteria,
    LapDetector,
    StuckWatch,
    paper_lap_index,
    path_length,
    repeated_path,
    wall_coverage,
)
from wallspec.sim.lidar import Lidar, LidarConfig, RayCaster, scan_angles, sector_beams
from wallspec.sim.physics import PhysicsWorld
from wallspec.sim.robot import Controller, RobotConfig, Ticker, composed_tick
from wallspec.sim.world import WALL_RADIUS_M, World

IntArray = NDArray[np.int64]

#: Extra reach beyond the obstacle threshold for :func:`sim.laps.wall_coverage`.
COVERAGE_MARGIN_M = 0.3


def coverage_reach(robot: RobotConfig) -> float:
    """How near (robot centre to wall line) a run passes the outer wall to cover it."""
    return robot.threshold_m + COVERAGE_MARGIN_M + WALL_RADIUS_M


ProgressFn = Callable[[float, float], None]
"""``progress(sim_time_s, max_time_s)``, called every ``SimConfig.progress_every_s``."""


@dataclass(frozen=True)
class ScanSample:
    """What the loop saw and did at one scan, for recorders: ``simulate(on_scan=...)``."""

    index: int
    t_s: float
    pose: tuple[float, float, float]  # x, y, unwrapped heading (rad)
    ranges: FloatArray  # the scan as the lidar returned it (noise, dropouts, blinding)
    k: int
    k1: int
    action: int
    v_mps: float
    omega_radps: float


ScanHook = Callable[[ScanSample], None]


@dataclass(frozen=True)
class Blind:
    """A sensor fault: every beam of one sector reads NaN for ``duration_s`` from ``at_s``."""

    sector: str
    at_s: float
    duration_s: float = 1.0

    def active(self, t: float) -> bool:
        return self.at_s <= t < self.at_s + self.duration_s


@dataclass(frozen=True)
class SimConfig:
    physics_hz: float = 50.0
    lidar: LidarConfig = field(default_factory=LidarConfig)
    criteria: LapCriteria = DEFAULT_CRITERIA
    stop_at_lap: bool = True
    progress_every_s: float = 10.0
    blind: Blind | None = None
    latency_scans: int = 0  # the controller sees the scan this many scans late
    #: end the run as stuck after this long without new ground or progress round the wall (None: never)
    stuck_after_s: float | None = STUCK_AFTER_S
    #: ``compiled``: the physics hold in C (physics_hold.c) when it builds here; ``python``:
    #: the same chipmunk calls from Python (the benchmark's baseline). Both give the same run.
    physics: Literal["compiled", "python"] = "compiled"

    def __post_init__(self) -> None:
        if self.physics_hz < 50.0:
            raise ValueError("physics_hz must be at least 50")
        ratio = self.physics_hz / self.lidar.rate_hz
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise ValueError("physics_hz must be a whole multiple of lidar.rate_hz")
        if self.latency_scans < 0:
            raise ValueError("latency_scans must be >= 0")
        if self.stuck_after_s is not None and not self.stuck_after_s > 0:
            raise ValueError("stuck_after_s must be positive (or None)")
        if self.physics not in ("compiled", "python"):
            raise ValueError("physics must be 'compiled' or 'python'")

    @property
    def steps_per_scan(self) -> int:
        return round(self.physics_hz / self.lidar.rate_hz)


@dataclass
class RunResult:
    """One closed-loop run.  Scalars first; then per-scan logs (index i = scan i)."""

    world: str
    impl: str
    seed: int
    lap_completed: bool
    paper_lap_completed: bool
    lap_time_s: float | None  # when the strict lap closed (even if there were collisions)
    paper_lap_time_s: float | None
    collisions: int
    guard_scans: int  # scans whose forward speed the collision guard lowered (below the action's)
    path_length_m: float
    min_clearance_m: float  # robot surface to wall surface, over the scan samples
    wall_coverage: float
    repeated_path: float
    sim_time_s: float
    wall_time_s: float
    real_time_factor: float
    steps: int  # physics steps
    scans: int
    actions_sha256: str
    time_physics_s: float
    time_lidar_s: float  # ray casting and noise
    time_controller_s: float  # perceive + step + command
    time_metrics_s: float  # post-run metrics (not part of wall_time_s)
    t: FloatArray = field(repr=False)  # scan times, s
    pose: FloatArray = field(repr=False)  # (scans, 3): x, y, unwrapped heading (rad) at scan
    k: IntArray = field(repr=False)
    k1: IntArray = field(repr=False)  # previous k (1 before the first scan)
    action: IntArray = field(repr=False)
    fx: IntArray = field(repr=False, default_factory=lambda: np.zeros(0, dtype=np.int64))  # counter read at scan
    contacts: IntArray = field(repr=False, default_factory=lambda: np.zeros(0, dtype=np.int64))  # collisions so far
    lap_index: int | None = None
    paper_lap_index: int | None = None
    lap_coverage: float = 0.0  # share of the outer wall passed when the lap closed (or in the run)
    coverage_threshold: float = DEFAULT_CRITERIA.coverage_threshold
    return_index: int | None = None  # first scan back at the start pose with one winding, lap or not
    stuck_at_s: float | None = None  # when the run ended as stuck (sim.laps.StuckWatch), or None

    def summary(self) -> dict[str, Any]:
        """The scalar fields, JSON-ready."""
        keys = (
            "world",
            "impl",
            "seed",
            "lap_completed",
            "paper_lap_completed",
            "lap_time_s",
            "paper_lap_time_s",
            "collisions",
            "guard_scans",
            "path_length_m",
            "min_clearance_m",
            "wall_coverage",
            "repeated_path",
            "sim_time_s",
            "wall_time_s",
            "real_time_factor",
            "steps",
            "scans",
            "actions_sha256",
            "time_physics_s",
            "time_lidar_s",
            "time_controller_s",
            "time_metrics_s",
            "lap_coverage",
            "coverage_threshold",
            "stuck_at_s",
        )
        return {k: getattr(self, k) for k in keys}


def actions_digest(actions: NDArray[np.integer[Any]] | list[int]) -> str:
    """sha256 hex of the action codes as a sequence of int8 bytes."""
    return hashlib.sha256(np.asarray(actions, dtype=np.int8).tobytes()).hexdigest()


def simulate(
    world: World,
    robot: RobotConfig,
    controller: Controller | Ticker,
    *,
    impl: str,
    seed: int,
    max_time_s: float,
    progress: ProgressFn | None = None,
    config: SimConfig | None = None,
    on_scan: ScanHook | None = None,
) -> RunResult:
    """Run ``controller`` in ``world`` until the strict lap or ``max_time_s``; ``on_scan`` is
    called once per scan, after the controller stepped. A ``Ticker`` alone (one call a scan)
    is controller enough."""
    cfg = config or SimConfig()
    segments = world.wall_segments()
    start = (world.start.x, world.start.y, world.start.heading_rad)
    phys = PhysicsWorld(
        segments, WALL_RADIUS_M, robot.radius_m, start, cfg.physics_hz, compiled=cfg.physics == "compiled"
    )
    caster = RayCaster.from_world(world, WALL_RADIUS_M, cfg.lidar.beams, cfg.lidar.range_m)
    lidar = Lidar(cfg.lidar, caster, np.random.default_rng(seed))
    angle_min, angle_increment = scan_angles(cfg.lidar.beams)
    n_hold = cfg.steps_per_scan
    scan_dt = 1.0 / cfg.lidar.rate_hz
    max_scans = max(1, math.ceil(max_time_s * cfg.lidar.rate_hz - 1e-9))
    progress_every = max(1, round(cfg.progress_every_s * cfg.lidar.rate_hz))
    criteria = cfg.criteria
    blind_mask = None
    if cfg.blind is not None:
        names = [s.name for s in robot.sectors]
        if cfg.blind.sector not in names:
            raise ValueError(f"cannot blind sector {cfg.blind.sector!r}: the robot has {', '.join(names)}")
        blind_mask = sector_beams(robot.sectors[names.index(cfg.blind.sector)], cfg.lidar.beams)
    late: deque[FloatArray] = deque(maxlen=cfg.latency_scans + 1)
    reach = coverage_reach(robot)
    detector = LapDetector(start, world.boundary, reach, criteria)
    watch = StuckWatch(detector, cfg.stuck_after_s) if cfg.stuck_after_s is not None else None
    stuck_at: float | None = None

    ts: list[float] = []
    xs: list[float] = []
    ys: list[float] = []
    hs: list[float] = []
    ks: list[int] = []
    k1s: list[int] = []
    acts: list[int] = []
    fxs: list[int] = []
    contacts: list[int] = []
    forward = dict(robot.forward_mps)
    guard_scans = 0
    t_phys = t_lidar = t_ctrl = 0.0
    prev_k = 1
    lap_idx: int | None = None
    tick = controller.tick if isinstance(controller, Ticker) else composed_tick(controller)
    clock = time.perf_counter
    wall0 = clock()
    for i in range(max_scans):
        x, y, h = phys.pose()
        ts.append(i * scan_dt)
        xs.append(x)
        ys.append(y)
        hs.append(h)
        c0 = clock()
        ranges = lidar.scan(x, y, h)
        if blind_mask is not None and cfg.blind is not None and cfg.blind.active(i * scan_dt):
            ranges[blind_mask] = np.nan
        late.append(ranges)
        scan = late[0]  # with latency, the oldest scan kept; the first scans see the first
        c1 = clock()
        fxs.append(getattr(controller, "fx", 0))  # the counter this step decides with
        contacts.append(phys.collisions)
        k, action, v, omega = tick(scan, angle_min, angle_increment)
        c2 = clock()
        ks.append(k)
        k1s.append(prev_k)
        acts.append(action)
        guard_scans += action in forward and v < forward[action]
        if on_scan is not None:
            on_scan(ScanSample(i, i * scan_dt, (x, y, h), ranges, k, prev_k, action, v, omega))
        prev_k = k
        t_lidar += c1 - c0
        t_ctrl += c2 - c1
        if detector.update(x, y, h) and lap_idx is None:
            lap_idx = i
            if cfg.stop_at_lap:
                break
        if watch is not None and lap_idx is None and watch.stuck(x, y, i * scan_dt):
            stuck_at = i * scan_dt
            break
        c3 = clock()
        phys.advance(v, omega, n_hold)
        t_phys += clock() - c3
        if progress is not None and (i + 1) % progress_every == 0:
            progress((i + 1) * scan_dt, max_time_s)
    wall = clock() - wall0
    sim_time = phys.steps * phys.dt

    m0 = clock()
    t = np.asarray(ts)
    pose = np.column_stack([xs, ys, hs]) if xs else np.zeros((0, 3))
    xy = pose[:, :2]
    paper_idx = paper_lap_index(xy, criteria)
    clearance = (
        float(point_segment_distances(xy, segments).min()) - WALL_RADIUS_M - robot.radius_m
        if len(segments) and len(xy)
        else math.inf
    )
    coverage = wall_coverage(xy, world.boundary, reach)
    repeated = repeated_path(t, xy)
    metrics_time = clock() - m0
    if progress is not None:
        progress(sim_time, max_time_s)
    return RunResult(
        world=world.name,
        impl=impl,
        seed=seed,
        lap_completed=lap_idx is not None and phys.collisions == 0,
        paper_lap_completed=paper_idx is not None,
        lap_time_s=float(t[lap_idx]) if lap_idx is not None else None,
        paper_lap_time_s=float(t[paper_idx]) if paper_idx is not None else None,
        collisions=phys.collisions,
        guard_scans=guard_scans,
        path_length_m=path_length(xy),
        min_clearance_m=clearance,
        wall_coverage=coverage,
        repeated_path=repeated,
        sim_time_s=sim_time,
        wall_time_s=wall,
        real_time_factor=sim_time / wall if wall > 0 else math.inf,
        steps=phys.steps,
        scans=len(ts),
        actions_sha256=actions_digest(acts),
        time_physics_s=t_phys,
        time_lidar_s=t_lidar,
        time_controller_s=t_ctrl,
        time_metrics_s=metrics_time,
        t=t,
        pose=pose,
        k=np.asarray(ks, dtype=np.int64),
        k1=np.asarray(k1s, dtype=np.int64),
        action=np.asarray(acts, dtype=np.int64),
        fx=np.asarray(fxs, dtype=np.int64),
        contacts=np.asarray(contacts, dtype=np.int64),
        lap_index=lap_idx,
        paper_lap_index=paper_idx,
        lap_coverage=detector.lap_coverage,
        coverage_threshold=criteria.coverage_threshold,
        return_index=detector.return_index,
        stuck_at_s=stuck_at,
    )

"""Figures in the style of the paper: trajectory over the walls (Figs. 15-17), k(t)
(Figs. 18-20) and k, k1 and the action over a window of scans (Figs. 21-23).

Every function writes a PNG and an SVG next to each other and returns both paths.  Figures are
built on ``matplotlib.figure.Figure`` directly, rendered by the Agg (PNG) and SVG backends, so
importing this module neither needs a display nor changes pyplot's global backend.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Protocol

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Polygon as PolygonPatch

from wallspec.sim.geometry import FloatArray
from wallspec.sim.run import IntArray, RunResult
from wallspec.sim.world import World

if TYPE_CHECKING:
    from wallspec.sim.oracle import Lappability

FORMATS = ("png", "svg")


class Decisions(Protocol):
    """What the k(t) and decision plots read: a simulated run or a replayed bag."""

    @property
    def world(self) -> str: ...
    @property
    def impl(self) -> str: ...
    @property
    def t(self) -> FloatArray: ...
    @property
    def k(self) -> IntArray: ...
    @property
    def k1(self) -> IntArray: ...
    @property
    def action(self) -> IntArray: ...


def _save(fig: Figure, stem: Path) -> list[Path]:
    stem.parent.mkdir(parents=True, exist_ok=True)
    out = []
    for fmt in FORMATS:
        path = stem.with_suffix(f".{fmt}")
        fig.savefig(path, format=fmt, dpi=150, bbox_inches="tight")
        out.append(path)
    return out


def draw_world(ax: Axes, world: World) -> None:
    """Walls: the outer boundary as a thick line, obstacles filled, thin walls as lines."""
    b = np.asarray((*world.boundary, world.boundary[0]))
    ax.plot(b[:, 0], b[:, 1], color="black", lw=2.0)
    for poly in world.obstacles:
        ax.add_patch(PolygonPatch(np.asarray(poly), closed=True, fc="0.6", ec="black", lw=1.2))
    for seg in world.segments:
        s = np.asarray(seg)
        ax.plot(s[:, 0], s[:, 1], color="black", lw=2.0)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def plot_trajectory(result: RunResult, world: World, stem: str | Path) -> list[Path]:
    """The driven path over the walls, with the start pose and where each lap criterion fired."""
    fig = Figure(figsize=(7, 6))
    ax = fig.add_subplot()
    draw_world(ax, world)
    xy = result.pose[:, :2]
    if len(xy):
        ax.plot(xy[:, 0], xy[:, 1], color="tab:blue", lw=1.2, label="trajectory")
    s = world.start
    ax.plot([s.x], [s.y], "o", color="tab:green", ms=8, label="start")
    ax.annotate(
        "",
        xy=(s.x + 0.5 * math.cos(s.heading_rad), s.y + 0.5 * math.sin(s.heading_rad)),
        xytext=(s.x, s.y),
        arrowprops={"arrowstyle": "->", "color": "tab:green", "lw": 1.5},
    )
    if result.lap_index is not None:
        p = xy[result.lap_index]
        ax.plot([p[0]], [p[1]], "*", color="tab:red", ms=14, label=f"strict lap ({result.lap_time_s:.1f} s)")
    if result.paper_lap_index is not None:
        p = xy[result.paper_lap_index]
        ax.plot([p[0]], [p[1]], "X", color="tab:orange", ms=10, label=f"paper lap ({result.paper_lap_time_s:.1f} s)")
    status = "lap" if result.lap_completed else "no strict lap"
    ax.set_title(f"{result.world} / {result.impl}: {status}, {result.collisions} collisions")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, borderaxespad=0.0)
    return _save(fig, Path(stem))


def plot_k(result: Decisions, stem: str | Path) -> list[Path]:
    """The state k over time, one value per scan (the paper plots it per sample)."""
    fig = Figure(figsize=(9, 3))
    ax = fig.add_subplot()
    ax.step(result.t, result.k, where="post", lw=0.8)
    ax.set_yticks(range(1, 9))
    ax.set_ylim(0.5, 8.5)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("k")
    ax.set_title(f"{result.world} / {result.impl}: current state k")
    ax.grid(alpha=0.3)
    return _save(fig, Path(stem))


def plot_fx(result: RunResult, stem: str | Path) -> list[Path]:
    """The rotation counter f_x the controller decided with, per scan."""
    fig = Figure(figsize=(9, 3))
    ax = fig.add_subplot()
    ax.step(result.t, result.fx, where="post", lw=0.8, color="tab:purple")
    ax.axhline(0, color="0.5", lw=0.6)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("f_x")
    ax.set_title(f"{result.world} / {result.impl}: rotation counter f_x")
    ax.grid(alpha=0.3)
    return _save(fig, Path(stem))


def plot_decisions(
    result: Decisions,
    stem: str | Path,
    start: int | None = None,
    count: int = 100,
    action_names: Mapping[int, str] | None = None,
) -> list[Path]:
    """k, k1 and the action code over ``count`` scans from ``start`` (default: the window
    with the most action changes, as a stand-in for the paper's hand-picked windows)."""
    n = len(result.k)
    count = max(1, min(count, n))
    if start is None:
        changes = np.concatenate([[0], (np.diff(result.action) != 0).astype(np.int64)])
        window = np.convolve(changes, np.ones(count, dtype=np.int64), mode="valid")
        start = int(np.argmax(window)) if len(window) else 0
    start = max(0, min(start, n - count))
    idx = np.arange(start, start + count)
    names = dict(action_names or {int(a): str(a) for a in np.unique(result.action)})
    fig = Figure(figsize=(9, 6))
    axes = fig.subplots(3, 1, sharex=True)
    series = [
        (result.k, "k", range(1, 9)),
        (result.k1, "k1", range(1, 9)),
        (result.action, "action", sorted(names)),
    ]
    for ax, (data, label, ticks) in zip(axes, series, strict=True):
        ax.step(idx, data[idx], where="post", marker=".", ms=3, lw=0.9)
        ax.set_ylabel(label)
        ax.set_yticks(list(ticks))
        ax.grid(alpha=0.3)
    axes[2].set_yticklabels([f"{a} {names[a]}" for a in sorted(names)])
    axes[2].set_xlabel("scan")
    axes[0].set_title(f"{result.world} / {result.impl}: decisions, scans {start}-{start + count - 1}")
    return _save(fig, Path(stem))


def plot_run(
    result: RunResult, world: World, out_dir: str | Path, action_names: Mapping[int, str] | None = None
) -> list[Path]:
    """All three figures as ``<world>_<impl>_{trajectory,k,decisions}.{png,svg}``."""
    base = Path(out_dir) / f"{result.world}_{result.impl}"
    paths = plot_trajectory(result, world, f"{base}_trajectory")
    paths += plot_k(result, f"{base}_k")
    paths += plot_decisions(result, f"{base}_decisions", action_names=action_names)
    return paths


def plot_ideal_paths(world: World, lap: Lappability, out_dir: str | Path) -> list[Path]:
    """The oracle's two ideal paths side by side, the outer wall each leaves uncovered in red,
    as ``<world>_ideal_<distance in cm>cm.{png,svg}``."""
    fig = Figure(figsize=(12, 5.5))
    panels = (("strict: d from every wall", lap.strict), ("with the motion law: centred in passages", lap.motion))
    for i, (title, path) in enumerate(panels):
        ax = fig.add_subplot(1, 2, i + 1)
        draw_world(ax, world)
        if len(path.xy):
            ax.plot(path.xy[:, 0], path.xy[:, 1], color="tab:blue", lw=1.2, label="ideal path")
        if len(path.uncovered_xy):
            u = path.uncovered_xy
            ax.plot(u[:, 0], u[:, 1], ".", color="tab:red", ms=3, label="wall not passed")
        s = world.start
        ax.plot([s.x], [s.y], "o", color="tab:green", ms=7, label="start")
        causes = ", ".join(f"{c} {m:.1f} m" for c, m in sorted(path.causes().items())) or "none"
        verdict = "lappable" if path.laps else "not lappable"
        ax.set_title(f"{title}\n{verdict}, coverage {path.coverage:.0%}; uncovered: {causes}", fontsize=9)
        ax.legend(loc="lower right", fontsize=7)
    fig.suptitle(f"{world.name} at d = {lap.distance_m:g} m")
    return _save(fig, Path(out_dir) / f"{world.name}_ideal_{round(100 * lap.distance_m)}cm")

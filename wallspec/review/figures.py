"""The figures of a flipped world: OLD's and NEW's trajectories over the walls, with start and
end markers and where the changed cells fired; and k, k1, the action and f_x over time for both
(the paper's Figs. 18-23)."""

from __future__ import annotations

import io
from collections.abc import Mapping
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from wallspec.sim.plots import draw_world
from wallspec.sim.world import World
from wallspec.spec.model import Spec

from .cells import Cell

SIDES = (("old", "tab:blue"), ("new", "tab:red"))


def _png(fig: Figure) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90, bbox_inches="tight")
    return buf.getvalue()


def _changed_mask(tr: Mapping[str, Any], spec: Spec, changed: set[Cell]) -> np.ndarray[Any, Any]:
    cw = tr["fx"] >= spec.counter.clockwise_when_at_least
    ways = np.where(cw, "cw", "ccw")
    return np.array([(int(k), int(k1), str(w)) in changed for k, k1, w in zip(tr["k"], tr["k1"], ways, strict=True)])


def trajectories(
    world: World, traces: list[Mapping[str, Any]], specs: tuple[Spec, Spec], changed: set[Cell], title: str
) -> bytes:
    fig = Figure(figsize=(7, 6))
    ax = fig.add_subplot()
    draw_world(ax, world)
    for (side, colour), tr, spec in zip(SIDES, traces, specs, strict=True):
        xy = tr["pose"][:, :2]
        ax.plot(xy[:, 0], xy[:, 1], color=colour, lw=1.0, alpha=0.8, label=f"{side.upper()}")
        ax.plot(xy[-1:, 0], xy[-1:, 1], "s", color=colour, ms=8, label=f"{side.upper()} end")
        fired = _changed_mask(tr, spec, changed)
        hits = fired & ~np.concatenate([[False], fired[:-1]])  # where a stretch of changed-cell decisions starts
        if hits.any():
            ax.plot(
                xy[hits, 0], xy[hits, 1], "D", color=colour, mfc="none", ms=7, label=f"changed cell ({side.upper()})"
            )
    s = world.start
    ax.plot([s.x], [s.y], "o", color="tab:green", ms=9, label="start")
    ax.set_title(title)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, borderaxespad=0.0)
    return _png(fig)


def signals(traces: list[Mapping[str, Any]], action_names: Mapping[int, str], title: str) -> bytes:
    """k(t), k1(t), the action and f_x(t) of OLD and NEW, one panel each."""
    fig = Figure(figsize=(9, 7))
    axes = fig.subplots(4, 1, sharex=True)
    for ax, key in zip(axes, ("k", "k1", "action", "fx"), strict=True):
        for (side, colour), tr in zip(SIDES, traces, strict=True):
            ax.step(tr["t"], tr[key], where="post", color=colour, lw=0.8, alpha=0.8, label=side.upper())
        ax.set_ylabel("f_x" if key == "fx" else key)
        ax.grid(alpha=0.3)
    codes = sorted(action_names)
    axes[2].set_yticks(codes)
    axes[2].set_yticklabels([f"{c} {action_names[c]}" for c in codes])
    axes[0].set_yticks(range(1, 9))
    axes[1].set_yticks(range(1, 9))
    axes[0].legend(loc="upper right", fontsize=8)
    axes[0].set_title(title)
    axes[3].set_xlabel("time (s)")
    return _png(fig)

"""DIR/progress.png: the best training score over the evaluations."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def plot_progress(curve: list[tuple[int, int]], rooms: int, path: Path) -> None:
    xs = [n for n, _ in curve]
    ys = [laps / rooms for _, laps in curve]
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.step(xs, ys, where="post")
    ax.set_xlabel("candidates evaluated")
    ax.set_ylabel("best training score (strict laps, 0 collisions)")
    ax.set_ylim(0, 1)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    tmp = path.with_name(path.stem + ".tmp.png")
    fig.savefig(tmp)
    plt.close(fig)
    tmp.replace(path)

"""The figures are written as PNG and SVG."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from tests.sim.conftest import paper_robot
from wallspec.sim.plots import plot_decisions, plot_k, plot_run, plot_trajectory
from wallspec.sim.robot import Controller
from wallspec.sim.run import simulate
from wallspec.sim.world import builtin_world


def test_plots(tmp_path: Path, rule_controller: Callable[[], Controller]) -> None:
    world = builtin_world("complex_room")
    r = simulate(world, paper_robot(), rule_controller(), impl="py", seed=0, max_time_s=60.0)
    paths = plot_run(r, world, tmp_path)
    assert sorted(p.name for p in paths) == sorted(
        f"complex_room_py_{kind}.{ext}" for kind in ("trajectory", "k", "decisions") for ext in ("png", "svg")
    )
    for p in paths:
        head = p.read_bytes()[:200]
        assert head.startswith(b"\x89PNG") if p.suffix == ".png" else b"<svg" in head or b"<?xml" in head
    assert plot_trajectory(r, world, tmp_path / "t")[0].exists()
    assert plot_k(r, tmp_path / "k")[1].suffix == ".svg"
    assert plot_decisions(r, tmp_path / "d", start=10, count=50)[0].exists()

"""`make bench`: speed and size figures, each against a baseline measured in the same run.

- checker: `wallspec check` wall time on the paper spec (target < 2 s with start-up), and
  how the check cost grows with synthetic specs of 3 to 6 sensors (ratio to 3 sensors);
- firmware: wf_step cycles, flash and RAM on an ATmega2560 in simavr, against the
  hand-written nested-if version (targets: <= 60 cycles, <= 320 B flash, <= 5 B state);
- host: wf_decide calls per second for C and Rust against nested-if C (target >= 200 M/s),
  and the generated Python decide against the reference semantics (target >= 2 M/s).

Figures are the median of several runs; the machine is noisy, so compare the ratios.
Results also go to build/bench.json.
"""

from __future__ import annotations

import json
import random
import statistics
import subprocess
import sys
import tempfile
import time
import timeit
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.table import Table

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from tests.support.specgen import synthetic, write  # noqa: E402
from wallspec.spec import load  # noqa: E402
from wallspec.verify.checks import run_checks  # noqa: E402
from wallspec.verify.firmware import run_firmware, toolchain_missing  # noqa: E402
from wallspec.verify.targets import build_rust, load_python  # noqa: E402

GENERATED = ROOT / "generated"
BUILD = ROOT / "build"
NESTED_IF = ROOT / "verify" / "firmware" / "nested_if.c"
console = Console(width=120)
rows: list[dict[str, Any]] = []


def record(area: str, figure: str, value: float, unit: str, baseline: float | None = None,
           target: str = "", met: bool | None = None) -> None:
    ratio = value / baseline if baseline else None
    rows.append({"area": area, "figure": figure, "value": value, "unit": unit, "baseline": baseline,
                 "ratio": ratio, "target": target, "met": met})


def median_time(fn: Callable[[], object], runs: int = 5) -> float:
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def bench_checker() -> None:
    wallspec = str(Path(sys.executable).with_name("wallspec"))
    python_start = median_time(lambda: subprocess.run([sys.executable, "-c", "import z3"], check=True))
    check = median_time(lambda: subprocess.run([wallspec, "check"], cwd=ROOT, check=True, capture_output=True))
    record("checker", "wallspec check, paper spec, with start-up", check, "s", python_start,
           "< 2 s", check < 2.0)
    with tempfile.TemporaryDirectory() as tmp:
        base = None
        for n in range(3, 7):
            spec = load(write(synthetic(n), Path(tmp) / f"s{n}.yaml"))
            seconds = median_time(partial(run_checks, spec), runs=3 if n < 6 else 1)
            base = base or seconds
            record("checker", f"all checks, {n} sensors / {2 ** n} states", seconds, "s", base)


def bench_firmware() -> None:
    missing = toolchain_missing()
    if missing:
        console.print(f"[yellow]firmware skipped: {missing}[/]")
        return
    rng = random.Random(2020)
    uniform = [[rng.randint(1, 8) for _ in range(3000)] for _ in range(2)]
    wall = [([2] * 14 + [5] * 3 + [2] * 3 + [1] + [2] * 2 + [7, 7, 8, 7]) * 100]
    with tempfile.TemporaryDirectory() as tmp:
        for label, seqs in (("uniform random k", uniform), ("wall-following mix", wall)):
            gen = run_firmware(GENERATED / "c" / "wallfollow.c", GENERATED / "c", seqs, Path(tmp) / "g")
            base = run_firmware(NESTED_IF, GENERATED / "c", seqs, Path(tmp) / "b")
            record("firmware", f"wf_step cycles mean ({label})", gen.cycles_mean, "cycles", base.cycles_mean,
                   "<= 60", gen.cycles_mean <= 60)
            record("firmware", f"wf_step cycles max ({label})", gen.cycles_max, "cycles", base.cycles_max)
        record("firmware", "controller flash (code + tables)", gen.flash_bytes, "B", base.flash_bytes,
               "<= 320", gen.flash_bytes <= 320)
        record("firmware", "controller RAM (state + static)", gen.ram_bytes, "B", base.ram_bytes,
               "<= 5", gen.ram_bytes <= 5)


def _native_rate(objects: list[str], tmp: Path, name: str, extra: list[str] | None = None) -> float:
    exe = tmp / name
    subprocess.run(["gcc", "-O2", "-std=c99", f"-I{GENERATED / 'c'}", str(ROOT / "tests" / "bench" / "decide_bench.c"),
                    *objects, "-o", str(exe), *(extra or [])], check=True)
    rates = []
    for _ in range(5):
        out = subprocess.run([str(exe), "200000000"], check=True, capture_output=True, text=True).stdout.split()
        rates.append(int(out[1]) / float(out[0]))
    return statistics.median(rates)


def bench_host() -> None:
    spec = load(ROOT / "spec" / "wall_following.yaml")
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        baseline = _native_rate([str(NESTED_IF)], tmp, "nested_if")
        c_rate = _native_rate([str(GENERATED / "c" / "wallfollow.c")], tmp, "generated_c")
        record("host", "C wf_decide", c_rate / 1e6, "M calls/s", baseline / 1e6, ">= 200", c_rate >= 200e6)
        lib = build_rust(spec, GENERATED, BUILD)
        rust_rate = _native_rate([str(lib.absolute())], tmp, "rust")  # no soname: linked by its full path
        record("host", "Rust wf_decide (cdylib)", rust_rate / 1e6, "M calls/s", baseline / 1e6, ">= 200",
               rust_rate >= 200e6)
    module = load_python(spec, GENERATED)
    from wallspec.spec.semantics import decide as reference_decide

    rng = random.Random(2020)
    inputs = [(rng.randint(1, 8), rng.randint(1, 8), rng.randint(-128, 127)) for _ in range(1000)]
    n = 200

    def rate(fn: Callable[[int, int, int], int]) -> float:
        seconds = min(timeit.repeat(lambda: [fn(k, k1, fx) for k, k1, fx in inputs], number=n, repeat=5))
        return len(inputs) * n / seconds

    python_rate = rate(module.decide)
    reference_rate = rate(lambda k, k1, fx: reference_decide(spec, k, k1, fx))
    record("host", "Python decide", python_rate / 1e6, "M calls/s", reference_rate / 1e6, ">= 2",
           python_rate >= 2e6)


def bench_sim() -> None:
    """Real-time factor of a full lap per world (one process), where the time goes, and the
    numpy lidar against pymunk's segment_query_first."""
    import numpy as np
    import pymunk

    from wallspec.sim.controllers import controller, robot_from_spec
    from wallspec.sim.lidar import RayCaster, pymunk_scan
    from wallspec.sim.run import simulate
    from wallspec.sim.world import WALL_RADIUS_M, builtin_world, builtin_world_names

    spec = load(ROOT / "spec" / "wall_following.yaml")
    robot = robot_from_spec(spec)
    factors = []
    for name in builtin_world_names():
        world = builtin_world(name)
        best = None
        for _ in range(3):
            r = simulate(world, robot, controller("c", spec, GENERATED, BUILD), impl="c", seed=0, max_time_s=900.0)
            best = r if best is None or r.real_time_factor > best.real_time_factor else best
        assert best is not None
        factors.append(best.real_time_factor)
        total = best.time_physics_s + best.time_lidar_s + best.time_controller_s
        record("sim", f"{name}: real-time factor of a lap (C)", best.real_time_factor, "x")
        for part in ("physics", "lidar", "controller"):
            share = 100 * getattr(best, f"time_{part}_s") / total
            record("sim", f"{name}: share of loop time in {part}", share, "%")
    median = float(np.median(factors))
    record("sim", "median real-time factor over the worlds", median, "x", target=">= 1000", met=median >= 1000)
    world = builtin_world("complex_room")
    caster = RayCaster.from_world(world, WALL_RADIUS_M, 360, 10.0)
    space = pymunk.Space()
    for ax, ay, bx, by in world.wall_segments().tolist():
        space.add(pymunk.Segment(space.static_body, (ax, ay), (bx, by), WALL_RADIUS_M))
    x, y, h = world.start.x, world.start.y, world.start.heading_rad
    numpy_s = min(timeit.repeat(lambda: caster.cast(x, y, h), number=200, repeat=5)) / 200
    pymunk_s = min(timeit.repeat(lambda: pymunk_scan(space, x, y, h, 360, 10.0), number=20, repeat=5)) / 20
    record("sim", "lidar scan, numpy caster (360 beams)", numpy_s * 1e3, "ms", pymunk_s * 1e3)


TUNE_ROOMS, TUNE_BUDGET = 16, 20


def _tune(method: str, **evaluator: bool) -> dict[str, Any]:
    """One small tune of the paper spec in a fresh directory; adds its candidates per minute."""
    from wallspec.sim.executor import LocalExecutor
    from wallspec.tune.run import Settings, tune
    from wallspec.tune.search import Method

    spec = ROOT / "spec" / "wall_following.yaml"
    way: Method = "random" if method == "random" else "local"
    settings = Settings(str(spec), TUNE_ROOMS, 0, 5, 1_000_005, 200.0, way, 0.01, 0.01)
    with tempfile.TemporaryDirectory() as tmp, LocalExecutor() as pool:
        start = time.perf_counter()
        result = tune(spec, Path(tmp) / "t", settings, pool, budget=TUNE_BUDGET, time_s=None,
                      evaluator_options=evaluator)
        minutes = (time.perf_counter() - start) / 60
    c = result["candidates"]
    return {**c, "per_minute": c["evaluated"] / minutes, "laps": result["train"]["best"]["laps"],
            "paper_laps": result["train"]["paper"]["laps"],
            "rooms_per_candidate": c["rooms_simulated"] / c["evaluated"]}


def bench_tune() -> None:
    """`wallspec tune`: candidates per minute with reuse and racing against naive full
    re-simulation of every candidate (the same search, the same rooms, in the same run);
    local search against random search at the same budget."""
    fast = _tune("local")
    naive = _tune("local", reuse=False, racing=False)
    rand = _tune("random")
    n = f"{TUNE_ROOMS} rooms, {TUNE_BUDGET} candidates"
    record("tune", f"candidates per minute, reuse + racing ({n})", fast["per_minute"], "/min", naive["per_minute"])
    record("tune", "rooms simulated per candidate, reuse + racing", fast["rooms_per_candidate"], "rooms",
           naive["rooms_per_candidate"])
    record("tune", "share of room runs reused", 100 * fast["reused_share"], "%")
    record("tune", f"best training laps, local search (spec: {fast['paper_laps']})", fast["laps"], "laps",
           rand["laps"])
    record("tune", "best training laps, naive evaluation (must equal local search)", naive["laps"], "laps",
           fast["laps"], target="= local search", met=naive["laps"] == fast["laps"])


def main() -> int:
    for section in (bench_checker, bench_firmware, bench_host, bench_sim, bench_tune):
        console.print(f"[bold]{section.__name__.removeprefix('bench_')}[/] ...")
        section()
    table = Table(title="wallspec bench (baseline measured in the same run)")
    for column in ("area", "figure", "value", "baseline", "ratio", "target", "met"):
        table.add_column(column)
    for r in rows:
        table.add_row(r["area"], r["figure"], f"{r['value']:.4g} {r['unit']}",
                      "" if r["baseline"] is None else f"{r['baseline']:.4g}",
                      "" if r["ratio"] is None else f"{r['ratio']:.2f}x", r["target"],
                      {True: "[green]yes[/]", False: "[red]NO[/]", None: ""}[r["met"]])
    console.print(table)
    BUILD.mkdir(exist_ok=True)
    (BUILD / "bench.json").write_text(json.dumps(rows, indent=2) + "\n")
    return 0 if all(r["met"] is not False for r in rows) else 1


if __name__ == "__main__":
    raise SystemExit(main())

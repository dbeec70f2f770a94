"""`make bench`: speed and size figures, each against a baseline measured in the same run.

- checker: `wallspec check` wall time on the paper spec (target < 2 s with start-up),
  `wallspec check` end to end on a 7-sensor spec in CPU seconds against the paper spec's
  (target < 5 s), and how the check cost grows with synthetic specs of 3 to 6 sensors (ratio
  to 3 sensors);
- firmware: wf_step cycles, flash and RAM on an ATmega2560 in simavr, against the
  hand-written nested-if version (targets: <= 60 cycles, <= 320 B flash, <= 5 B state);
- loader: the worst flood spec under the 1 MB cap (unknown keys, invariants, a `when` list,
  examples) is loaded or refused in < 3 s of CPU, against the paper spec's load;
- review: `wallspec review` of two specs over 200 rooms plus the built-in worlds (one
  implementation) against a single-spec campaign of the same rooms (target <= 2.2x);
- host: wf_decide calls per second for C and Rust against nested-if C (target >= 200 M/s),
  and the generated Python decide against the reference semantics (target >= 2 M/s); the batch
  call wf_run in C and Rust against wf_decide (target >= 600 M steps/s), Python Controller.run
  and step against a naive dict-lookup controller (targets >= 6 M/s, step faster than the dict),
  and Python perceive_ex against coding every reading and perceive_mm;
- sim: real-time factor of a full lap against the loop before (numpy lidar, the physics hold in
  Python, three controller calls a scan), and `wallspec sim` start-up;
- record: a lap recorded with `sim --record` (MCAP) against the same lap without (target <= 3x);
- campaign: rooms x targets per CPU-minute against the campaign as it ran when issue 13 was
  measured (that loop, the spec read for every job, failed rooms plotted; target >= 4x), and
  against the same without its plots;
- checker CPU time at 3..7 sensors (target < 5 s at 7) and on the paper spec (< 0.5 s);
- ros (with the ros extra): `wallspec ros` scan-to-command latency over DDS on localhost, p50
  and p99, against the same decisions in-process; the real-time factor of a lockstep lap
  (`sim --ros` with `wallspec ros --impl c`) against `wallspec sim` in-process.
- tune: candidates per minute with reuse and racing against naive re-simulation, local against
  random search, and candidates per CPU-minute under the robust score (two fault settings)
  against the one-setting tune of before;
- ceiling: the lappability oracle's CPU time a room against simulating that room with the C
  target (target <= 0.25x: cheap enough for every room of a campaign), its determinism, and
  laps of the rule base (C) and of the built-in wall follower beside it on the same rooms,
  against the rooms the oracle calls lappable.

Figures are the median of several runs; the machine is noisy, so compare the ratios.
Results also go to build/bench.json.
"""

from __future__ import annotations

import contextlib
import json
import math
import random
import resource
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

from tests.support.floods import FLOODS  # noqa: E402
from tests.support.specgen import synthetic, write  # noqa: E402
from wallspec.codegen.python.target import load_python  # noqa: E402
from wallspec.codegen.rust.target import build_rust  # noqa: E402
from wallspec.spec import SpecError, load  # noqa: E402
from wallspec.verify.checks import run_checks  # noqa: E402
from wallspec.verify.firmware import run_firmware, toolchain_missing  # noqa: E402

GENERATED = ROOT / "generated"
BUILD = ROOT / "build"
NESTED_IF = ROOT / "verify" / "firmware" / "nested_if.c"
console = Console(width=120)
rows: list[dict[str, Any]] = []


def record(
    area: str,
    figure: str,
    value: float,
    unit: str,
    baseline: float | None = None,
    target: str = "",
    met: bool | None = None,
) -> None:
    ratio = value / baseline if baseline else None
    rows.append(
        {
            "area": area,
            "figure": figure,
            "value": value,
            "unit": unit,
            "baseline": baseline,
            "ratio": ratio,
            "target": target,
            "met": met,
        }
    )


def median_time(fn: Callable[[], object], runs: int = 5, clock: Callable[[], float] = time.perf_counter) -> float:
    times = []
    for _ in range(runs):
        start = clock()
        fn()
        times.append(clock() - start)
    return statistics.median(times)


def bench_checker() -> None:
    wallspec = str(Path(sys.executable).with_name("wallspec"))
    python_start = median_time(lambda: subprocess.run([sys.executable, "-c", "import z3"], check=True))
    check = median_time(lambda: subprocess.run([wallspec, "check"], cwd=ROOT, check=True, capture_output=True))
    record("checker", "wallspec check, paper spec, with start-up", check, "s", python_start,
           "< 2 s", check < 2.0)
    paper = load(ROOT / "spec" / "wall_following.yaml")
    paper_cpu = median_time(partial(run_checks, paper), clock=time.process_time)
    record("checker", "all checks, paper spec, CPU without start-up", paper_cpu, "s", target="< 0.5",
           met=paper_cpu < 0.5)
    with tempfile.TemporaryDirectory() as tmp:
        # End to end (start-up, loading, proofs, findings, output) in CPU seconds of the child:
        # the machine is shared, so wall time measures the neighbours.
        seven = write(synthetic(7), Path(tmp) / "s7.yaml")
        paper_e2e, seven_e2e = (
            median_time(partial(subprocess.run, [wallspec, "check", str(spec)], cwd=ROOT, capture_output=True),
                        runs=3, clock=_children_cpu)
            for spec in (ROOT / "spec" / "wall_following.yaml", seven)
        )
        record("checker", "wallspec check end to end CPU, 7 sensors / 128 states", seven_e2e, "s", paper_e2e,
               "< 5 s", seven_e2e < 5.0)
        base = None
        for n in range(3, 8):
            spec = load(write(synthetic(n), Path(tmp) / f"s{n}.yaml"))
            seconds = median_time(partial(run_checks, spec), runs=3 if n < 6 else 1, clock=time.process_time)
            base = base or seconds
            record("checker", f"all checks CPU, {n} sensors / {2 ** n} states", seconds, "s", base,
                   "< 5" if n == 7 else "", seconds < 5.0 if n == 7 else None)


def _children_cpu() -> float:
    """CPU seconds of every finished child process, a clock for median_time."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _load_cpu_seconds(path: Path) -> float:
    """CPU seconds to load or refuse a spec (the machine is shared: wall time is not its cost)."""
    start = time.process_time()
    with contextlib.suppress(SpecError):
        load(path)
    return time.process_time() - start


def bench_loader() -> None:
    paper = min(_load_cpu_seconds(ROOT / "spec" / "wall_following.yaml") for _ in range(5))
    with tempfile.TemporaryDirectory() as tmp:
        worst = 0.0
        for name, make in FLOODS.items():
            path = Path(tmp) / f"flood_{name}.yaml"
            path.write_bytes(make())
            seconds = statistics.median(_load_cpu_seconds(path) for _ in range(3))
            worst = max(worst, seconds)
            record("loader", f"flood under the 1 MB cap: {name.replace('_', ' ')}", seconds, "s CPU", paper)
        record("loader", "worst flood spec, loaded or refused", worst, "s CPU", paper, "< 3 s", worst < 3.0)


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
            record(
                "firmware",
                f"wf_step cycles mean ({label})",
                gen.cycles_mean,
                "cycles",
                base.cycles_mean,
                "<= 60",
                gen.cycles_mean <= 60,
            )
            record("firmware", f"wf_step cycles max ({label})", gen.cycles_max, "cycles", base.cycles_max)
        record(
            "firmware",
            "controller flash (code + tables)",
            gen.flash_bytes,
            "B",
            base.flash_bytes,
            "<= 320",
            gen.flash_bytes <= 320,
        )
        record(
            "firmware",
            "controller RAM (state + static)",
            gen.ram_bytes,
            "B",
            base.ram_bytes,
            "<= 5",
            gen.ram_bytes <= 5,
        )


def bench_guard() -> None:
    """The guard's AVR cost in simavr: wf_perceive_ex and wf_command cycles and the perception and
    motion flash of the paper spec, against the same spec with `safety: {guard: false}`, both on
    the unguarded spec's scans and commands (the guarded commands see the full lookahead clear)."""
    missing = toolchain_missing()
    if missing:
        console.print(f"[yellow]guard skipped: {missing}[/]")
        return
    from wallspec.codegen.generate import render_all
    from wallspec.codegen.vectors import vectors as make_vectors
    from wallspec.verify.firmware.motion import run_motion_firmware

    paper = (ROOT / "spec" / "wall_following.yaml").read_text(encoding="utf-8")
    with tempfile.TemporaryDirectory() as tmp:
        results = {}
        off_vectors: dict[str, Any] = {}
        for label, text in (("off", paper + "\nsafety:\n  guard: false\n"), ("on", paper)):
            work = Path(tmp) / label
            (work / "c").mkdir(parents=True)
            (work / "guard.yaml").write_text(text, encoding="utf-8")
            spec = load(work / "guard.yaml")
            for name, data in render_all(spec).items():
                if name.startswith("c/wallfollow."):
                    (work / name).write_bytes(data)
            vec = make_vectors(spec)
            if label == "off":
                off_vectors = vec
            else:
                lookahead = round(spec.safety.lookahead_m * 1000)
                commands = [{**c, "percept": [*c["percept"], lookahead]} for c in off_vectors["command"]]
                perceive = [{**c, "percept": [*c["percept"], lookahead]} for c in off_vectors["perceive"]]
                vec = {**vec, "perceive": perceive, "command": commands}
            results[label] = run_motion_firmware(work / "c" / "wallfollow.c", work / "c", vec, work / "build")
    on, off = results["on"], results["off"]

    def mean(xs: list[int]) -> float:
        return sum(xs) / len(xs)

    record("guard", "wf_perceive_ex cycles mean (vector scans)", mean(on.perceive_cycles), "cycles",
           mean(off.perceive_cycles))
    record("guard", "wf_perceive_ex cycles max (vector scans)", max(on.perceive_cycles), "cycles",
           max(off.perceive_cycles))
    record("guard", "wf_command cycles mean", mean(on.command_cycles), "cycles", mean(off.command_cycles))
    record("guard", "wf_command cycles max", max(on.command_cycles), "cycles", max(off.command_cycles))
    record("guard", "perception + motion flash", on.motion_flash_bytes, "B", off.motion_flash_bytes)


def _native_rate(objects: list[str], tmp: Path, name: str, driver: str = "decide_bench.c") -> float:
    exe = tmp / name
    subprocess.run(["gcc", "-O2", "-std=c99", f"-I{GENERATED / 'c'}", str(ROOT / "tests" / "bench" / driver),
                    *objects, "-o", str(exe)], check=True)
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
        drivers = (("C", [str(GENERATED / "c" / "wallfollow.c")]), ("Rust (cdylib)", [str(lib.absolute())]))
        for label, objects in drivers:
            run_rate = _native_rate(objects, tmp, f"run_{label[0]}", "run_bench.c")
            record("host", f"{label} wf_run, uniform random k", run_rate / 1e6, "M steps/s", c_rate / 1e6,
                   ">= 600", run_rate >= 600e6)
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
    bench_python_steps(module)
    bench_python_perception(module)


def bench_python_perception(module: Any) -> None:
    """perceive_ex of the generated module on 360-beam scans of a lap in a built-in world
    (lidar faults on) against the plain way: every reading's range code, then perceive_mm."""
    import numpy as np

    from wallspec.sim.lidar import Lidar, LidarConfig, RayCaster, scan_angles
    from wallspec.sim.world import WALL_RADIUS_M, builtin_world

    world = builtin_world("complex_room")
    lidar = Lidar(LidarConfig(), RayCaster.from_world(world, WALL_RADIUS_M, 360, 10.0), np.random.default_rng(0))
    s = world.start
    scans = [lidar.scan(s.x + 0.01 * i, s.y, s.heading_rad + 0.05 * i).tolist() for i in range(50)]
    angle_min, angle_increment = scan_angles(360)
    code, perceive_mm = module.range_code, module.perceive_mm
    amin, ainc = module.angle_code(angle_min), module.angle_code(angle_increment)

    def plain() -> list[Any]:
        return [perceive_mm([code(r) for r in scan], amin, ainc) for scan in scans]

    def fast() -> list[Any]:
        return [module.perceive_ex(scan, angle_min, angle_increment) for scan in scans]

    assert plain() == fast()
    seconds = {name: min(timeit.repeat(fn, number=20, repeat=7)) / (20 * len(scans)) for name, fn in
               (("plain", plain), ("fast", fast))}
    record("host", "Python perceive_ex, one 360-beam scan", seconds["fast"] * 1e6, "us", seconds["plain"] * 1e6)


def bench_python_steps(module: Any) -> None:
    """Controller.run and .step of the generated module against a naive controller that looks
    every action up in a dict; best of many interleaved rounds (the machine is shared)."""
    rng = random.Random(2020)
    ks = [rng.randint(1, 8) for _ in range(10000)]
    table = {(k, k1, cw): module.decide(k, k1, 0 if cw else -1)
             for k in range(1, 9) for k1 in range(1, 9) for cw in (True, False)}

    def naive(ks: list[int]) -> list[int]:
        k1, fx, out = 1, 0, []
        for k in ks:
            out.append(table[(k, k1, fx >= 0)])
            if k1 == 2:
                fx = min(fx + 1, 127)
            elif k1 == 4:
                fx = max(fx - 1, -128)
            k1 = k
        return out

    def stepped(ks: list[int]) -> list[int]:
        step = module.Controller().step
        return [step(k) for k in ks]

    def batch(ks: list[int]) -> list[int]:
        actions: list[int] = module.Controller().run(ks)
        return actions

    assert naive(ks) == stepped(ks) == batch(ks)
    best: dict[str, float] = {}
    for _ in range(20):
        for name, fn in (("naive", naive), ("step", stepped), ("run", batch)):
            best[name] = min(best.get(name, math.inf), timeit.timeit(partial(fn, ks), number=3) / 3)
    rates = {name: len(ks) / seconds / 1e6 for name, seconds in best.items()}
    record("host", "Python Controller.run", rates["run"], "M steps/s", rates["naive"], ">= 6", rates["run"] >= 6)
    record("host", "Python Controller.step", rates["step"], "M steps/s", rates["naive"], "> dict loop",
           rates["step"] > rates["naive"])


class _ThreeCalls:
    """A controller seen only through perceive, step and command: the loop before the one-call
    tick (the benchmark's baseline)."""

    def __init__(self, inner: Any) -> None:
        self.perceive, self.step, self.command = inner.perceive, inner.step, inner.command
        self._inner = inner

    @property
    def fx(self) -> int:
        return int(self._inner.fx)


def bench_sim() -> None:
    """Real-time factor of a full lap per world (one process, C controller) against the loop of
    before (numpy lidar, the physics hold in Python, three controller calls a scan) measured in
    the same run; where the time goes; one scan of each caster against pymunk's
    segment_query_first; `wallspec sim` start-up."""
    import numpy as np
    import pymunk

    from wallspec.sim.controllers import controller, robot_from_spec
    from wallspec.sim.lidar import LidarConfig, RayCaster, pymunk_scan
    from wallspec.sim.lidar_native import NativeCaster, native_library
    from wallspec.sim.run import SimConfig, simulate
    from wallspec.sim.world import WALL_RADIUS_M, builtin_world, builtin_world_names

    spec = load(ROOT / "spec" / "wall_following.yaml")
    robot = robot_from_spec(spec)
    factors: dict[str, list[float]] = {"compiled": [], "before": []}
    configs = {
        "before": SimConfig(lidar=LidarConfig(caster="numpy"), physics="python"),
        "compiled": SimConfig(),
    }
    for name in builtin_world_names():
        world = builtin_world(name)
        best: dict[str, Any] = {}
        for _ in range(3):
            for kind, config in configs.items():
                ctl = controller("c", spec, GENERATED, BUILD)
                r = simulate(world, robot, _ThreeCalls(ctl) if kind == "before" else ctl, impl="c", seed=0,
                             max_time_s=900.0, config=config)
                if kind not in best or r.real_time_factor > best[kind].real_time_factor:
                    best[kind] = r
        assert best["compiled"].actions_sha256 == best["before"].actions_sha256, name
        for kind in factors:
            factors[kind].append(best[kind].real_time_factor)
        fast = best["compiled"]
        record("sim", f"{name}: real-time factor of a lap (C)", fast.real_time_factor, "x",
               best["before"].real_time_factor)
        total = fast.time_physics_s + fast.time_lidar_s + fast.time_controller_s
        for part in ("physics", "lidar", "controller"):
            record("sim", f"{name}: share of loop time in {part}", 100 * getattr(fast, f"time_{part}_s") / total, "%")
    median = float(np.median(factors["compiled"]))
    record("sim", "median real-time factor over the worlds", median, "x",
           float(np.median(factors["before"])), ">= 4000", median >= 4000)
    world = builtin_world("complex_room")
    caster = RayCaster.from_world(world, WALL_RADIUS_M, 360, 10.0)
    lib = native_library()
    assert lib is not None, "the compiled caster does not build"
    native = NativeCaster(caster, lib)
    space = pymunk.Space()
    for ax, ay, bx, by in world.wall_segments().tolist():
        space.add(pymunk.Segment(space.static_body, (ax, ay), (bx, by), WALL_RADIUS_M))
    x, y, h = world.start.x, world.start.y, world.start.heading_rad
    numpy_s = min(timeit.repeat(lambda: caster.cast(x, y, h), number=200, repeat=5)) / 200
    native_s = min(timeit.repeat(lambda: native.cast(x, y, h), number=2000, repeat=5)) / 2000
    pymunk_s = min(timeit.repeat(lambda: pymunk_scan(space, x, y, h, 360, 10.0), number=20, repeat=5)) / 20
    record("sim", "lidar scan, numpy caster (360 beams)", numpy_s * 1e3, "ms", pymunk_s * 1e3)
    record("sim", "lidar scan, compiled caster (360 beams)", native_s * 1e3, "ms", numpy_s * 1e3)
    wallspec = str(Path(sys.executable).with_name("wallspec"))
    imports = median_time(lambda: subprocess.run([sys.executable, "-c", "import wallspec.cli"], check=True))
    startup = median_time(lambda: subprocess.run(
        [wallspec, "sim", "--world", "simple_room", "--impl", "c", "--max-time", "0.1", "--json"],
        cwd=ROOT, check=False, capture_output=True))
    record("sim", "wallspec sim start-up (0.1 s run, C)", startup, "s", imports)


def bench_record() -> None:
    """`wallspec sim --record`: a full lap of simple_room with the C controller, written as MCAP
    into a file, against the same lap without recording; runs interleaved, medians compared."""
    from wallspec.sim.controllers import controller, robot_from_spec
    from wallspec.sim.record import McapRecorder
    from wallspec.sim.run import SimConfig, simulate
    from wallspec.sim.world import builtin_world

    spec = load(ROOT / "spec" / "wall_following.yaml")
    robot, world, config = robot_from_spec(spec), builtin_world("simple_room"), SimConfig()
    names = {a.code: a.name for a in spec.actions}

    def lap(path: Path | None) -> float:
        ctl = controller("c", spec, GENERATED, BUILD)
        start = time.perf_counter()
        with contextlib.ExitStack() as stack:
            hook = None
            if path is not None:  # the recording opened and finished inside the timing, as --record does
                hook = stack.enter_context(McapRecorder(stack.enter_context(path.open("wb")), world, ctl,
                                                        config.lidar, names))
            simulate(world, robot, ctl, impl="c", seed=0, max_time_s=900.0, config=config, on_scan=hook)
        return time.perf_counter() - start

    times: dict[str, list[float]] = {"plain": [], "recorded": []}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(9):
            times["plain"].append(lap(None))
            times["recorded"].append(lap(Path(tmp) / "run.mcap"))
    plain, recorded = statistics.median(times["plain"]), statistics.median(times["recorded"])
    record("record", "a lap with --record (simple_room, C) against the same lap without", recorded, "s", plain,
           "<= 3x", recorded <= 3 * plain)


def _simulate_before(world: Any, robot: Any, ctl: Any, **kwargs: Any) -> Any:
    """simulate() as the loop ran when issue 13 was measured: the physics hold in Python and
    three controller calls a scan (the caster is the job's)."""
    from dataclasses import replace

    from wallspec.sim.run import simulate

    config = kwargs.pop("config")
    return simulate(world, robot, _ThreeCalls(ctl), config=replace(config, physics="python"), **kwargs)


def _job_before(job: Any, plots: Any) -> dict[str, Any]:
    """One room x target of the campaign as it ran when issue 13 was measured (in a worker):
    the spec read again for every job, then the loop above, with the job's numpy lidar and
    failed-room plots."""
    from unittest import mock

    from wallspec.sim import campaign, jobs

    load(job.spec.path)
    with mock.patch.object(jobs, "simulate", _simulate_before):
        return campaign.run_job(job, keep_failures=True, plots=plots)


def bench_campaign() -> None:
    """Rooms x targets per CPU-minute (this process and its workers) of a campaign as it runs now
    against the campaign as it ran when issue 13 was measured: the spec read for every job, the
    numpy lidar, the physics hold in Python, three controller calls a scan, every failed room
    plotted. Both run today's generated targets, whose perception is their own since issue 11,
    and today's grid path metrics; the same rooms and targets, in one run, on the same pool.
    BENCH_CAMPAIGN_ROOMS sets the rooms (default 10)."""
    import os
    from functools import partial

    from wallspec.sim.campaign import Faults, Plots, campaign_jobs, run_campaign
    from wallspec.sim.executor import open_executor

    def cpu() -> float:
        own, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
        return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime

    impls, rooms = ("python", "c", "rust"), int(os.environ.get("BENCH_CAMPAIGN_ROOMS", "10"))
    spec = str(ROOT / "spec" / "wall_following.yaml")
    rates: dict[str, float] = {}
    drove: dict[str, list[tuple[str, int, str]]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        before: tuple[tuple[str, Plots], ...] = (("before", "failed"), ("before, no plots", "none"))
        for label, plots in before:
            start = cpu()
            jobs = campaign_jobs(load(spec), impls, rooms, 0, Faults(), 1200.0, generated=GENERATED, build=BUILD,
                                 caster="numpy")
            with open_executor(None) as pool:
                rows = list(pool.map(partial(_job_before, plots=plots), jobs))
            rates[label] = len(rows) / ((cpu() - start) / 60.0)
            drove[label] = [(r["impl"], r["seed"], r["actions_sha256"]) for r in rows]
        start = cpu()
        with open_executor(None) as pool:
            result = run_campaign(spec, impls, rooms, 0, Faults(), executor=pool, out_dir=Path(tmp) / "now",
                                  generated=GENERATED, build=BUILD)
        rates["now"] = len(result["runs"]) / ((cpu() - start) / 60.0)
        drove["now"] = [(r["impl"], r["seed"], r["actions_sha256"]) for r in result["runs"]]
    assert drove["now"] == drove["before"] == drove["before, no plots"], "the loops drove differently"
    record("campaign", f"rooms x targets per CPU-minute ({rooms} rooms x {len(impls)})", rates["now"], "runs/min",
           rates["before"], ">= 4x", rates["now"] >= 4 * rates["before"])
    record("campaign", "the same against the loop before without its plots (the simulation alone)", rates["now"],
           "runs/min", rates["before, no plots"])


def bench_review() -> None:
    """A review of two specs (the paper and the edit of docs/spec.md, "Editing a rule") against a one-spec campaign of
    the same rooms, both through the CLI on both cores. BENCH_REVIEW_ROOMS sets the rooms."""
    import os

    rooms = os.environ.get("BENCH_REVIEW_ROOMS", "200")
    paper = ROOT / "spec" / "wall_following.yaml"
    exe = str(Path(sys.executable).with_name("wallspec"))
    with tempfile.TemporaryDirectory() as tmp:
        edit = Path(tmp) / "edit.yaml"
        row = "    1: [forward, left, fx, right, left, right, fx, fx]"
        edit.write_text(paper.read_text().replace(row, "    1: [forward, left, fx, right, forward, forward, fx, fx]"))

        def run(*args: str) -> float:
            start = time.perf_counter()
            subprocess.run([exe, *args], cwd=ROOT, capture_output=True, check=False)
            return time.perf_counter() - start

        common = ("--seed", "0", "--max-time", "900")
        campaign = run("sim", "--campaign", rooms, "--impl", "c", *common, "--out", f"{tmp}/campaign")
        review = run("review", str(paper), str(edit), "--rooms", rooms, *common, "--out", f"{tmp}/review")
    ratio = review / campaign
    record(
        "review",
        f"review, {rooms} rooms + built-in worlds, 2 specs, C (vs one-spec campaign)",
        review,
        "s",
        campaign,
        target="<= 2.2x",
        met=ratio <= 2.2,
    )


TUNE_ROOMS, TUNE_BUDGET = 16, 20


def _tune(
    method: str, settings: tuple[Any, ...] | None = None, *, stuck_stop: bool = True, **evaluator: bool
) -> dict[str, Any]:
    """One small tune of the paper spec in a fresh directory, in ``settings`` (default: the one
    setting of the tune before the robust score, the simulator's 1 cm noise + 1 % dropouts); adds its
    candidates per minute and per CPU-minute (this process and its workers, the pool closed
    inside). ``stuck_stop=False``: runs go on when stuck, as before (the forked workers inherit
    the patch)."""
    from dataclasses import replace
    from unittest import mock

    from wallspec.sim.campaign import Faults
    from wallspec.sim.executor import LocalExecutor
    from wallspec.tune.run import Settings, tune
    from wallspec.tune.search import Method

    def cpu() -> float:
        own, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
        return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime

    spec = ROOT / "spec" / "wall_following.yaml"
    way: Method = "random" if method == "random" else "local"
    faults = settings or (Faults(0.01, 0.01),)
    tune_settings = Settings(str(spec), TUNE_ROOMS, 0, 5, 1_000_005, 200.0, way, faults)
    config = Faults.config
    unwatched = mock.patch.object(Faults, "config", lambda f, seed: replace(config(f, seed), stuck_after_s=None))
    with tempfile.TemporaryDirectory() as tmp, contextlib.nullcontext() if stuck_stop else unwatched:
        cpu0 = cpu()
        with LocalExecutor() as pool:
            start = time.perf_counter()
            result = tune(spec, Path(tmp) / "t", tune_settings, pool, budget=TUNE_BUDGET, time_s=None,
                          evaluator_options=evaluator)
            minutes = (time.perf_counter() - start) / 60
        cpu_minutes = (cpu() - cpu0) / 60
    c = result["candidates"]
    return {**c, "per_minute": c["evaluated"] / minutes, "per_cpu_minute": c["evaluated"] / cpu_minutes,
            "laps": result["train"]["best"]["laps"], "paper_laps": result["train"]["paper"]["laps"],
            "rooms_per_candidate": c["rooms_simulated"] / c["evaluated"]}


def bench_tune() -> None:
    """`wallspec tune`: candidates per minute with reuse and racing against naive full
    re-simulation of every candidate (the same search, the same rooms, in the same run);
    local search against random search at the same budget; candidates per CPU-minute under
    the robust score (the default two settings, stuck runs ended early) against the tune of
    before the robust score (one setting, no stuck stop), and without the stuck stop."""
    from wallspec.tune.evaluate import DEFAULT_SETTINGS

    fast = _tune("local")
    naive = _tune("local", reuse=False, racing=False)
    rand = _tune("random")
    before = _tune("local", stuck_stop=False)
    robust = _tune("local", DEFAULT_SETTINGS)
    robust_unstopped = _tune("local", DEFAULT_SETTINGS, stuck_stop=False)
    n = f"{TUNE_ROOMS} rooms, {TUNE_BUDGET} candidates"
    record("tune", f"candidates per minute, reuse + racing ({n})", fast["per_minute"], "/min", naive["per_minute"])
    record("tune", "rooms simulated per candidate, reuse + racing", fast["rooms_per_candidate"], "rooms",
           naive["rooms_per_candidate"])
    record("tune", "share of room runs reused", 100 * fast["reused_share"], "%")
    record("tune", f"best training laps, local search (spec: {fast['paper_laps']})", fast["laps"], "laps",
           rand["laps"])
    record("tune", "best training laps, naive evaluation (must equal local search)", naive["laps"], "laps",
           fast["laps"], target="= local search", met=naive["laps"] == fast["laps"])
    two = f"robust score in {len(DEFAULT_SETTINGS)} settings"
    record("tune", f"candidates per CPU-minute, {two} (vs one setting, no stuck stop)", robust["per_cpu_minute"],
           "/CPU-min", before["per_cpu_minute"])
    record("tune", f"candidates per CPU-minute, {two} (vs the same without the stuck stop)",
           robust["per_cpu_minute"], "/CPU-min", robust_unstopped["per_cpu_minute"])
    record("tune", f"room runs simulated per candidate, {two} (vs one setting)", robust["rooms_per_candidate"],
           "runs", before["rooms_per_candidate"])
    record("tune", f"share of room runs reused, {two}", 100 * robust["reused_share"], "%")


def bench_ros() -> None:
    """Scan-to-command latency of `wallspec ros` and a lockstep lap over DDS, each process on
    a fresh domain on localhost; the baselines in-process, in the same run."""
    import importlib.util

    if importlib.util.find_spec("rclpy") is None:
        console.print("ros: skipped — install the extra: pip install 'wallspec[ros]'", markup=False)
        return
    import numpy as np

    from tests.ros.test_ros_node import recorded_scans
    from tests.support.ros_graph import Probe, fresh_domain, wallspec_process
    from wallspec.sim.controllers import controller
    from wallspec.sim.replay import SectorStepper

    spec = load(ROOT / "spec" / "wall_following.yaml")
    scans = recorded_scans()[:60] * 5
    stepper = SectorStepper(controller("c", spec, GENERATED, BUILD))
    local = []
    for s in scans:
        t0 = time.perf_counter()
        stepper.step(s.ranges, s.angle_min, s.angle_increment)
        local.append(time.perf_counter() - t0)
    latency = []
    with fresh_domain() as env, wallspec_process(env, "ros", "--impl", "c"):
        probe = Probe(env)
        try:
            probe.wait_for_node()
            for s in scans:
                sent = time.monotonic()
                probe.ask(s)
                latency.append(probe.commands[-1][0] - sent)
        finally:
            probe.close()
    for q in (50, 99):
        record("ros", f"wallspec ros scan-to-command latency p{q} over DDS (C, {len(scans)} scans)",
               float(np.percentile(latency, q)) * 1e3, "ms", float(np.percentile(local, q)) * 1e3)
    wallspec = str(Path(sys.executable).with_name("wallspec"))
    in_process = subprocess.run([wallspec, "sim", "--world", "simple_room", "--impl", "c", "--json"], cwd=ROOT,
                                capture_output=True, text=True, check=True)
    with fresh_domain() as env, wallspec_process(env, "ros", "--impl", "c", "--ros-args", "-p",
                                                 "use_sim_time:=true"), \
            wallspec_process(env, "sim", "--ros", "--world", "simple_room", "--json") as sim:
        stdout, _ = sim.communicate(timeout=600)
    over_dds, alone = json.loads(stdout)["runs"][0], json.loads(in_process.stdout)["runs"][0]
    assert over_dds["actions_sha256"] == alone["actions_sha256"], "the lap over DDS is not the in-process lap"
    record("ros", "simple_room: real-time factor of a lockstep lap over DDS (C node)", over_dds["real_time_factor"],
           "x", alone["real_time_factor"])


def bench_ceiling() -> None:
    """The oracle a room against one C run of the room (CPU time, the same rooms), and laps of
    the rule base and the follower beside it. BENCH_CEILING_ROOMS sets the rooms (default 20)."""
    import os

    from wallspec.codegen.load import load_target
    from wallspec.sim.campaign import Faults, run_campaign
    from wallspec.sim.controllers import TargetController, follow_distance, robot_from_spec
    from wallspec.sim.executor import LocalExecutor
    from wallspec.sim.follower import IMPL as FOLLOWER
    from wallspec.sim.oracle import lappability
    from wallspec.sim.rooms import random_room
    from wallspec.sim.run import coverage_reach, simulate

    rooms, seed = int(os.environ.get("BENCH_CEILING_ROOMS", "20")), 3_000_000
    spec_path = str(ROOT / "spec" / "wall_following.yaml")
    spec = load(spec_path)
    robot = robot_from_spec(spec)
    worlds = [random_room(seed + i) for i in range(rooms)]
    distance, reach = follow_distance(spec), coverage_reach(robot)
    start = time.process_time()
    ceilings = [lappability(w, distance, reach, robot_radius_m=robot.radius_m) for w in worlds]
    oracle_s = (time.process_time() - start) / rooms
    again = [lappability(w, distance, reach, robot_radius_m=robot.radius_m).summary() for w in worlds]
    target = load_target("c", spec, GENERATED, BUILD)  # once, as a worker does
    start = time.process_time()
    for i, world in enumerate(worlds):
        ctl = TargetController(target, target.controller())
        simulate(world, robot, ctl, impl="c", seed=seed + i, max_time_s=600.0, config=Faults(0.0, 0.0).config(seed + i))
    run_s = (time.process_time() - start) / rooms
    record("ceiling", "oracle CPU a room (strict and motion-law paths, judged)", oracle_s, "s", run_s,
           "<= 0.25x of a C run of the room", oracle_s <= 0.25 * run_s)
    record("ceiling", "oracle deterministic (the same verdicts twice)", float(again == [c.summary() for c in ceilings]),
           "", target="1", met=again == [c.summary() for c in ceilings])
    lappable = sum(c.lappable for c in ceilings)
    with tempfile.TemporaryDirectory() as tmp, LocalExecutor() as pool:
        result = run_campaign(spec_path, ("c", FOLLOWER), rooms, seed, Faults(0.0, 0.0), executor=pool,
                              max_time_s=600.0, out_dir=Path(tmp) / "ceiling", generated=GENERATED, build=BUILD)
    t = result["targets"]
    record("ceiling", f"rooms lappable at 0.7 m with the motion law (of {rooms}; strictly: "
           f"{sum(c.strict.laps for c in ceilings)})", lappable, "rooms")
    for impl in ("c", FOLLOWER):
        record("ceiling", f"{impl}: strict laps in lappable rooms, noise-free", t[impl]["laps_in_lappable_rooms"],
               "laps", lappable)


SECTIONS = (
    bench_checker, bench_loader, bench_firmware, bench_guard, bench_host, bench_sim, bench_record, bench_campaign,
    bench_review, bench_tune, bench_ros, bench_ceiling,
)


def main(argv: list[str] | None = None) -> int:
    """``make bench`` runs every section; ``make bench ONLY=sim,host`` (or arguments here) some."""
    names = {s.__name__.removeprefix("bench_"): s for s in SECTIONS}
    chosen = [a for arg in (sys.argv[1:] if argv is None else argv) for a in arg.split(",") if a]
    unknown = sorted(set(chosen) - set(names))
    if unknown:
        console.print(f"bench: unknown section {', '.join(unknown)} — use {', '.join(names)}", markup=False)
        return 2
    for section in [names[n] for n in chosen] or SECTIONS:
        console.print(f"[bold]{section.__name__.removeprefix('bench_')}[/] ...")
        section()
    table = Table(title="wallspec bench (baseline measured in the same run)")
    for column in ("area", "figure", "value", "baseline", "ratio", "target", "met"):
        table.add_column(column)
    for r in rows:
        table.add_row(
            r["area"],
            r["figure"],
            f"{r['value']:.4g} {r['unit']}",
            "" if r["baseline"] is None else f"{r['baseline']:.4g}",
            "" if r["ratio"] is None else f"{r['ratio']:.2f}x",
            r["target"],
            {True: "[green]yes[/]", False: "[red]NO[/]", None: ""}[r["met"]],
        )
    console.print(table)
    BUILD.mkdir(exist_ok=True)
    (BUILD / "bench.json").write_text(json.dumps(rows, indent=2) + "\n")
    return 0 if all(r["met"] is not False for r in rows) else 1


if __name__ == "__main__":
    raise SystemExit(main())

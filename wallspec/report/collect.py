"""Run every stage of the verification report and gather plain, JSON-ready results.

Stages: the z3 checks, generated/ drift, conformance per target, firmware in the loop
(flash, RAM, cycles), simulator laps for every built-in world x target, and the
current-only baseline comparison. Each stage has a verdict; the report passes when all do.
"""

from __future__ import annotations

import base64
import contextlib
import re
import tempfile
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import Any

from wallspec.codegen import GENERATOR
from wallspec.codegen.build import BuildError
from wallspec.codegen.generate import render_all
from wallspec.codegen.load import generated_for, load_target
from wallspec.codegen.vectors import expand, vectors
from wallspec.codegen.writer import stale
from wallspec.review.cells import Cell, from_rows, grid, lcov
from wallspec.review.stats import mcnemar_exact
from wallspec.sim.executor import Executor
from wallspec.sim.jobs import Place, RoomJob, prepared, run_room, target_code
from wallspec.sim.robot import MAX_LAP_TIME_S
from wallspec.spec import Spec, load
from wallspec.spec.jsonable import finite
from wallspec.spec.loader import display_path
from wallspec.spec.project import DEFAULT_SPEC, name_in_project
from wallspec.verify.checks import PASSING, run_checks
from wallspec.verify.conformance import run_vectors

LAP_IMPLS = ("python", "c", "rust")
CONFORMANCE_IMPLS = ("reference", "python", "c", "rust")
FIRMWARE_TARGETS = {"cycles_mean": 60.0, "flash_bytes": 320, "ram_bytes": 5}
BASELINE_SPEC = DEFAULT_SPEC.with_name("current_only.yaml")  # the installed one: from any directory
# The packages that bring avr-gcc, avr-size and simavr (scripts/setup-system installs them all).
FIRMWARE_INSTALL = "sudo apt-get install gcc-avr binutils-avr avr-libc simavr (or run scripts/setup-system as root)"

Progress = Callable[[str], None]


@dataclass
class Report:
    spec: str
    sha256: str
    generator: str = GENERATOR
    sections: dict[str, dict[str, Any]] = field(default_factory=dict)
    plots: dict[str, str] = field(default_factory=dict)  # name -> PNG as base64, for the HTML
    grid: dict[str, Any] = field(default_factory=dict)  # the rule grid with the laps' firing counts
    lcov: str = ""  # per-cell coverage of the laps against the spec's lines (report.lcov)

    @property
    def passed(self) -> bool:
        return all(s["verdict"] == "pass" for s in self.sections.values())

    @property
    def skipped(self) -> list[str]:
        """Why each skipped item did not run (``report --strict`` fails on any)."""
        return [
            f"{i['target']}: {i['error']}"
            for s in self.sections.values()
            for i in s.get("items", [])
            if i.get("verdict") == "skip"
        ]

    def as_json(self) -> dict[str, Any]:
        data: dict[str, Any] = finite(
            {
                "generator": self.generator,
                "spec": self.spec,
                "sha256": self.sha256,
                "verdict": "pass" if self.passed else "fail",
                "sections": self.sections,
                "junit": junit_counts(self),
            }
        )
        return data


def testcases(report: Report) -> list[dict[str, Any]]:
    """One JUnit testcase per proof, per conformance target and per world x target lap."""
    cases: list[dict[str, Any]] = []
    for c in report.sections.get("checks", {}).get("items", []):
        failure = None if c["status"] in PASSING else f"{c['message']}\ncounterexample: {c['counterexample']}"
        cases.append({"suite": "proofs", "name": c["name"], "seconds": c["seconds"], "failure": failure})
    for t in report.sections.get("conformance", {}).get("items", []):
        failure = None if t["verdict"] in ("pass", "skip") else "\n".join(t["mismatches"]) or t.get("error", "")
        cases.append({"suite": "conformance", "name": t["target"], "seconds": t["seconds"], "failure": failure,
                      "skipped": t["error"] if t["verdict"] == "skip" else None})
    for lap in report.sections.get("laps", {}).get("items", []):
        failure = None if lap["verdict"] == "pass" else lap_failure(lap)
        cases.append(
            {
                "suite": "laps",
                "name": f"{lap['world']} x {lap['impl']}",
                "seconds": lap.get("wall_time_s", 0.0),
                "failure": failure,
            }
        )
    return cases


def lap_failure(lap: dict[str, Any]) -> str:
    if "error" in lap:
        return str(lap["error"])
    keys = (
        "lap_completed",
        "paper_lap_completed",
        "collisions",
        "lap_time_s",
        "sim_time_s",
        "wall_coverage",
        "min_clearance_m",
        "actions_sha256",
    )
    return "no strict lap: " + ", ".join(f"{k}={lap.get(k)}" for k in keys)


def junit_counts(report: Report) -> dict[str, int]:
    cases = testcases(report)
    return {"tests": len(cases), "failures": sum(c["failure"] is not None for c in cases)}


# -- stages ----------------------------------------------------------------------------------


def check_stage(spec: Spec) -> dict[str, Any]:
    results = run_checks(spec)
    notes = [n for r in results if r.name == "examples" for n in r.notes]
    ok = all(r.passed for r in results)
    return {"verdict": "pass" if ok else "fail", "items": [r.as_json() for r in results], "contradicted": notes}


def generated_from(generated: Path) -> tuple[str, str] | None:
    """(spec path, sha256) named in generated/MANIFEST's header, or None without one."""
    manifest = generated / "MANIFEST"
    head = manifest.read_text(encoding="utf-8").split("\n", 1)[0] if manifest.is_file() else ""
    match = re.search(r" from (.+) \(sha256 ([0-9a-f]{64})\)", head)
    return (match.group(1), match.group(2)) if match else None


def drift_stage(spec: Spec, generated: Path) -> dict[str, Any]:
    """Is generated/ made from this spec? A candidate spec (another file) is reported as
    such and its targets are built under build/; the spec generated/ names must match it."""
    files = render_all(spec)
    origin = generated_from(generated)
    same_file = origin is not None and origin[0] == name_in_project(spec.path)  # as render_all names it
    wrong = stale(generated, files) if same_file or origin is None else []
    return {
        "verdict": "pass" if not wrong else "fail",
        "directory": str(generated),
        "stale": wrong,
        "files": len(files),
        "made_from_this_spec": origin is not None and origin[1] == spec.sha256 and not wrong,
        "generated_from": f"{origin[0]} (sha256 {origin[1][:12]})" if origin else None,
    }


def conformance_stage(spec: Spec, generated: Path, build: Path) -> dict[str, Any]:
    data = vectors(spec)
    items = []
    for impl in CONFORMANCE_IMPLS:
        start = time.perf_counter()
        try:
            mismatches = [str(m) for m in run_vectors(load_target(impl, spec, generated, build), data)]
            item: dict[str, Any] = {
                "target": impl,
                "verdict": "pass" if not mismatches else "fail",
                "mismatches": mismatches[:20],
                "mismatch_count": len(mismatches),
            }
        except (BuildError, OSError) as e:
            item = {"target": impl, "verdict": "fail", "mismatches": [], "mismatch_count": 0, "error": str(e)}
        item["seconds"] = round(time.perf_counter() - start, 3)
        items.append(item)
    items.append(firmware_conformance(spec, generated, build, data))
    return {
        "verdict": "pass" if all(i["verdict"] in ("pass", "skip") for i in items) else "fail",
        "items": items,
        "cases": len(data["decide"]) + len(data["examples"]) + len(data["classify"]) + len(data["sequences"]),
    }


def firmware_conformance(spec: Spec, generated: Path, build: Path, data: dict[str, Any]) -> dict[str, Any]:
    from wallspec.verify.firmware import FirmwareError, run_firmware, toolchain_missing

    start = time.perf_counter()
    item: dict[str, Any] = {"target": "firmware (atmega2560, simavr)", "mismatches": [], "mismatch_count": 0}
    missing = toolchain_missing()
    if missing:
        item.update(verdict="skip", error=f"skipped: {missing} — {FIRMWARE_INSTALL}")
    else:
        tree = generated_for(spec, generated, build)
        sequences = [expand(s["steps"]) for s in data["sequences"]]
        try:
            with tempfile.TemporaryDirectory() as tmp:
                fw = run_firmware(tree / "c" / f"{spec.name}.c", tree / "c", sequences, Path(tmp))
            wrong = [
                f"sequence {s['name']}"
                for s, got, final in zip(data["sequences"], fw.actions, fw.final_states, strict=True)
                if got != expand(s["actions"]) or final != (s["final"]["k1"], s["final"]["fx"])
            ]
            figures = {
                "cycles_mean": round(fw.cycles_mean, 2),
                "cycles_min": fw.cycles_min,
                "cycles_max": fw.cycles_max,
                "flash_bytes": fw.flash_bytes,
                "ram_bytes": fw.ram_bytes,
                "state_bytes": fw.state_bytes,
            }
            over = [f"{k} {figures[k]} > {limit}" for k, limit in FIRMWARE_TARGETS.items() if figures[k] > limit]
            item.update(
                verdict="pass" if not (wrong or over) else "fail",
                mismatches=wrong + over,
                mismatch_count=len(wrong),
                figures=figures,
                targets=FIRMWARE_TARGETS,
            )
        except (FirmwareError, ValueError) as e:
            item.update(verdict="fail", error=str(e).splitlines()[0])
    item["seconds"] = round(time.perf_counter() - start, 3)
    return item


def _lap_job(job: RoomJob, *, plotted: str | None = None) -> tuple[dict[str, Any], dict[str, str]]:
    """One closed-loop run (in a worker process): its summary with the failure reason and the
    cells that fired, and for the ``plotted`` target its trajectory, k(t), decision and f_x
    plots as PNG."""
    from wallspec.review.cells import as_rows, fired
    from wallspec.sim.controllers import declared_motions
    from wallspec.sim.diagnose import diagnose
    from wallspec.sim.plots import plot_decisions, plot_fx, plot_k, plot_trajectory

    spec, name, impl = job.spec, job.place.label, job.target.impl
    try:
        ran = run_room(job)
    except (BuildError, OSError, ValueError) as e:
        return {"world": name, "impl": impl, "verdict": "fail", "error": str(e)}, {}
    result, world = ran.result, ran.world
    summary = {**result.summary(), "spec_sha256": spec.sha256, "spec": spec.path}
    summary["verdict"] = "pass" if result.lap_completed else "fail"
    why = diagnose(result, world, declared_motions(spec))
    summary["failure"] = why.as_json() if why else None
    summary["cells"] = as_rows(fired(result, spec))
    pngs = {}
    if impl == plotted:
        names = {a.code: a.name for a in spec.actions}
        with tempfile.TemporaryDirectory() as tmp:
            figures = {
                "trajectory": plot_trajectory(result, world, Path(tmp) / "trajectory"),
                "k(t)": plot_k(result, Path(tmp) / "k"),
                "decisions": plot_decisions(result, Path(tmp) / "decisions", action_names=names),
                "f_x(t)": plot_fx(result, Path(tmp) / "fx"),
            }
            for figure, paths in figures.items():
                png = next(p for p in paths if p.suffix == ".png")
                pngs[f"{figure} {name}"] = base64.b64encode(png.read_bytes()).decode()
    return summary, pngs


def _lap_jobs(spec: Spec, impls: tuple[str, ...], options: Options) -> list[RoomJob]:
    """Every built-in world x target, seed 0, the simulator's default faults; each target built
    here once (one that does not build fails in its lap jobs)."""
    codes = [target_code(impl, spec, options.generated, options.build) for impl in impls]
    jobs = [RoomJob(spec, code, Place(world=w), 0, options.max_time_s) for w in options.worlds for code in codes]
    for job in jobs[: len(codes)]:
        with contextlib.suppress(BuildError):
            prepared([job])
    return jobs


def lap_stage(spec: Spec, options: Options, report: Report, progress: Progress, executor: Executor) -> dict[str, Any]:
    items = []
    counts: Counter[Cell] = Counter()
    work = partial(_lap_job, plotted=LAP_IMPLS[0])
    for summary, pngs in executor.map(work, _lap_jobs(spec, LAP_IMPLS, options)):
        progress(f"lap {summary['world']} x {summary['impl']}: {summary['verdict']}")
        cells = summary.pop("cells", [])
        if summary["impl"] == LAP_IMPLS[0]:  # the targets act alike: count one target's laps
            counts.update(from_rows(cells))
        items.append(summary)
        report.plots.update(pngs)
    report.grid = grid(spec, spec, counts, counts, set())
    report.lcov = lcov(spec, counts, spec.path, "report")
    hashes = {
        w: {i["actions_sha256"] for i in items if i["world"] == w and "actions_sha256" in i} for w in options.worlds
    }
    identical = all(len(h) == 1 for h in hashes.values())
    ok = identical and all(i["verdict"] == "pass" for i in items)
    return {"verdict": "pass" if ok else "fail", "items": items, "identical_actions": identical}


def baseline_stage(spec: Spec, options: Options, progress: Progress, executor: Executor) -> dict[str, Any]:
    keys = ("lap_completed", "lap_time_s", "path_length_m", "wall_coverage", "repeated_path", "collisions")
    jobs = [job for s in (spec, load(BASELINE_SPEC)) for job in _lap_jobs(s, ("reference",), options)]
    items = []
    for job, (summary, _) in zip(jobs, executor.map(_lap_job, jobs), strict=True):
        label = "history (this spec)" if job.spec is spec else "current only"
        progress(f"baseline {summary['world']} with {label}")
        items.append({"world": summary["world"], "rule_base": label, **{k: summary.get(k) for k in keys}})
    items.sort(key=lambda i: i["world"])  # each world's two rule bases side by side
    errors = [i for i in items if i.get("error")]
    return {
        "verdict": "fail" if errors else "pass",
        "items": items,
        "baseline_spec": display_path(BASELINE_SPEC),
        "statement": history_statement(items),
    }


def history_statement(items: list[dict[str, Any]]) -> str:
    """Did history beat current-only in these worlds, by how much, and by which test."""
    by_world: dict[str, dict[str, dict[str, Any]]] = {}
    for i in items:
        by_world.setdefault(i["world"], {})["history" if i["rule_base"].startswith("history") else "current"] = i
    pairs = [w for w in by_world.values() if len(w) == 2]
    n = len(pairs)
    h = sum(bool(w["history"]["lap_completed"]) for w in pairs)
    c = sum(bool(w["current"]["lap_completed"]) for w in pairs)
    only_h = sum(bool(w["history"]["lap_completed"]) and not w["current"]["lap_completed"] for w in pairs)
    only_c = sum(bool(w["current"]["lap_completed"]) and not w["history"]["lap_completed"] for w in pairs)
    p = mcnemar_exact(only_h, only_c)
    both = [w for w in pairs if w["history"]["lap_completed"] and w["current"]["lap_completed"]]
    where = "this world" if n == 1 else f"these {n} worlds"
    text = (
        f"History {'beat' if h > c else 'did not beat'} current-only in {where}: strict laps "
        f"{h}/{n} against {c}/{n} ({only_h} lapped only with history, {only_c} only without); "
        f"McNemar's exact test p = {p:.3g}, "
        + ("significant at 5 %" if p < 0.05 else "not significant at 5 % over this few worlds")
    )
    if both:
        gain = sum(w["current"]["lap_time_s"] - w["history"]["lap_time_s"] for w in both) / len(both)
        sense = "shorter" if gain >= 0 else "longer"
        text += f"; where both lapped, history's lap was {abs(gain):.1f} s {sense} on average"
    return f"{text}."


@dataclass(frozen=True)
class Options:
    generated: Path
    build: Path
    worlds: tuple[str, ...]
    max_time_s: float = MAX_LAP_TIME_S
    laps: bool = True


def collect(spec: Spec, options: Options, progress: Progress, executor: Executor) -> Report:
    """Every stage, in order, the laps on ``executor``; a stage that cannot run on this spec
    says why and fails."""
    generated, build, laps = options.generated, options.build, options.laps
    report = Report(spec.path, spec.sha256)
    progress("checks")
    report.sections["checks"] = check_stage(spec)
    wellformed = not any(c["wellformedness"] and c["status"] not in PASSING for c in report.sections["checks"]["items"])
    later = ("drift", "conformance", "laps", "baseline") if laps else ("drift", "conformance")
    if not wellformed:
        for name in later:
            report.sections[name] = {
                "verdict": "fail",
                "items": [],
                "error": "not run: the tables are not well-formed (see checks)",
            }
        return report
    progress("generated/ drift")
    report.sections["drift"] = drift_stage(spec, generated)
    progress("conformance and firmware in the loop")
    report.sections["conformance"] = conformance_stage(spec, generated, build)
    if laps:
        report.sections["laps"] = lap_stage(spec, options, report, progress, executor)
        report.sections["baseline"] = baseline_stage(spec, options, progress, executor)
    return report

"""Conformance: run the shared vectors (generated/vectors.json) against any target,
and translate them for native drivers (as Kaitai Struct translates its test specs)."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from wallspec.codegen.targets import Target
from wallspec.codegen.vectors import expand


@dataclass(frozen=True)
class Mismatch:
    case: str
    expected: Any
    got: Any

    def __str__(self) -> str:
        return f"{self.case}: expected {self.expected}, got {self.got}"


def read_vectors(path: Path) -> dict[str, Any]:
    data: dict[str, Any] = json.loads(path.read_text(encoding="utf-8"))
    return data


def run_vectors(target: Target, vectors: dict[str, Any]) -> list[Mismatch]:
    """Every disagreement between the target and the vectors (empty when it conforms)."""
    bad: list[Mismatch] = []
    for case in vectors["classify"]:
        got = target.classify([bool(f) for f in case["flags"]])
        if got != case["k"]:
            bad.append(Mismatch(f"classify{tuple(case['flags'])}", case["k"], got))
    for case in [*vectors["decide"], *vectors["examples"]]:
        got = target.decide(case["k"], case["k1"], case["fx"])
        if got != case["action"]:
            bad.append(Mismatch(f"decide({case['k']}, {case['k1']}, {case['fx']})", case["action"], got))
    limit = target.fx_bits
    for seq in [*vectors["sequences"], *vectors.get("from_state", [])]:
        if "start" in seq and limit is not None and seq["start_bits"] > limit:
            continue  # its stored counter cannot be set to this value
        steps, expected = expand(seq["steps"]), expand(seq["actions"])
        stepped = target.controller()
        batch = target.controller()  # the batch call must give exactly the per-step results
        for ctl in (stepped, batch):
            if "start" in seq:
                ctl.k1, ctl.fx = seq["start"]["k1"], seq["start"]["fx"]
        for label, ctl, actions in (
            ("", stepped, [stepped.step(k) for k in steps]),
            (" batch run", batch, batch.run(steps)),
        ):
            if actions != expected:
                at = next(
                    (i for i, (a, b) in enumerate(zip(actions, expected, strict=False)) if a != b),
                    min(len(actions), len(expected)),
                )
                end = None  # one list ended early
                bad.append(
                    Mismatch(
                        f"sequence {seq['name']}{label} step {at}",
                        expected[at] if at < len(expected) else end,
                        actions[at] if at < len(actions) else end,
                    )
                )
            final = {"k1": ctl.k1, "fx": ctl.fx}
            if final != seq["final"]:
                bad.append(Mismatch(f"sequence {seq['name']}{label} final state", seq["final"], final))
    bad += _run_motion(target, vectors)
    return bad


def _run_motion(target: Target, vectors: dict[str, Any]) -> list[Mismatch]:
    """The perception and command vectors (integer units, as the C ABI)."""
    bad: list[Mismatch] = []
    for case in vectors["perceive"]:
        got = list(target.perceive(case["ranges_mm"], case["angle_min_mdeg"], case["angle_increment_mdeg"]))
        if got != case["percept"]:
            bad.append(Mismatch(f"perceive {case['name']}", case["percept"], got))
    for i, case in enumerate(vectors["command"]):
        ctl = target.controller()
        for k in expand(case["steps"]):
            ctl.step(k)
        got_cmd = list(ctl.command(case["action"], tuple(case["percept"])))
        if got_cmd != [case["v"], case["omega"]]:
            bad.append(
                Mismatch(
                    f"command {i} (fx={case['fx']}, action={case['action']}, percept={case['percept']})",
                    [case["v"], case["omega"]],
                    got_cmd,
                )
            )
    return bad


def _c_array(name: str, ctype: str, rows: list[str]) -> list[str]:
    return [f"static const {ctype} {name}[] = {{", *[f"    {r}," for r in rows], "};"]


def _int32(value: int) -> str:
    return "INT32_MIN" if value == -(2**31) else f"{value}L"


def c_header(vectors: dict[str, Any], name: str, prefix: str) -> str:
    """The vectors as C arrays plus ABI aliases, for the generic driver conformance.c."""
    n_sensors = len(vectors["sensors"])
    flags = ", ".join(f"f[{i}]" for i in range(n_sensors))
    lines = [
        "/* Conformance vectors translated from generated/vectors.json. Test input, do not edit. */",
        f'#include "{name}.h"',
        f"typedef {prefix}_state_t state_t;",
        f"#define INIT {prefix}_init",
        f"#define DECIDE {prefix}_decide",
        f"#define STEP {prefix}_step",
        f"#define RUN {prefix}_run",
        f"static uint8_t classify_flags(const uint8_t *f) {{ return {prefix}_classify({flags}); }}",
        f"#define N_SENSORS {n_sensors}",
        "typedef struct { uint8_t k, k1; int32_t fx; int8_t action; } decide_case_t;",
        "typedef struct { uint8_t value; uint32_t repeat; } step_run_t;",
        "typedef struct { int8_t value; uint32_t repeat; } action_run_t;",
        "typedef struct { const char *name; uint32_t first_step, n_steps, first_action, n_actions;"
        " uint8_t final_k1; int32_t final_fx; uint8_t start_k1; int32_t start_fx; uint8_t start_bits; } sequence_t;",
    ]
    lines += _c_array(
        "classify_cases", "uint8_t", [", ".join(map(str, c["flags"])) + f", {c['k']}" for c in vectors["classify"]]
    )
    lines += _c_array(
        "decide_cases",
        "decide_case_t",
        [
            f"{{{c['k']}u, {c['k1']}u, {_int32(c['fx'])}, {c['action']}}}"
            for c in [*vectors["decide"], *vectors["examples"]]
        ],
    )
    steps: list[str] = []
    actions: list[str] = []
    seqs: list[str] = []
    for seq in [*vectors["sequences"], *vectors.get("from_state", [])]:
        # start_bits 0: from wf_init; a start past 32 bits is for Python only.
        start = seq.get("start", {"k1": 0, "fx": 0})
        bits = seq.get("start_bits", 0)
        if bits > 32:
            continue
        seqs.append(
            f'{{"{seq["name"]}", {len(steps)}u, {len(seq["steps"])}u, {len(actions)}u, '
            f"{len(seq['actions'])}u, {seq['final']['k1']}u, {_int32(seq['final']['fx'])}, "
            f"{start['k1']}u, {_int32(start['fx'])}, {bits}u}}"
        )
        steps += [f"{{{v}u, {n}u}}" for v, n in seq["steps"]]
        actions += [f"{{{v}, {n}u}}" for v, n in seq["actions"]]
    lines += _c_array("step_runs", "step_run_t", steps)
    lines += _c_array("action_runs", "action_run_t", actions)
    lines += _c_array("sequences", "sequence_t", seqs)
    lines += _c_motion(vectors, prefix)
    return "\n".join(lines) + "\n"


def _c_motion(vectors: dict[str, Any], prefix: str) -> list[str]:
    """Perception and command vectors, and the percept <-> values glue for the spec's sides."""
    fields = [name for name, _ in vectors["percept_fields"]]
    ctypes = [ctype for _, ctype in vectors["percept_fields"]]
    lines = [
        f"typedef {prefix}_percept_t percept_t;",
        f"#define PERCEIVE {prefix}_perceive",
        f"#define PERCEIVE_EX {prefix}_perceive_ex",
        f"#define COMMAND {prefix}_command",
        f"#define PERCEPT_LEN {len(fields)}",
        "static void percept_values(const percept_t *p, int32_t *v) { "
        + " ".join(f"v[{i}] = (int32_t)p->{f};" for i, f in enumerate(fields))
        + " }",
        "static void percept_set(percept_t *p, const int32_t *v) { "
        + " ".join(f"p->{f} = ({t})v[{i}];" for i, (f, t) in enumerate(zip(fields, ctypes, strict=True)))
        + " }",
        "typedef struct { const char *name; uint32_t first; uint16_t n; int32_t angle_min, angle_increment;"
        " int32_t percept[PERCEPT_LEN]; } perceive_case_t;",
        "typedef struct { uint32_t first_step, n_steps; int8_t action; int32_t percept[PERCEPT_LEN];"
        " int16_t v, omega; } command_case_t;",
    ]
    ranges: list[str] = []
    cases: list[str] = []
    for c in vectors["perceive"]:
        cases.append(
            f'{{"{c["name"]}", {len(ranges)}u, {len(c["ranges_mm"])}u, {_int32(c["angle_min_mdeg"])}, '
            f"{_int32(c['angle_increment_mdeg'])}, {{{', '.join(_int32(x) for x in c['percept'])}}}}}"
        )
        ranges += [f"{r}u" for r in c["ranges_mm"]]
    steps: list[str] = []
    commands: list[str] = []
    for c in vectors["command"]:
        commands.append(
            f"{{{len(steps)}u, {len(c['steps'])}u, {c['action']}, {{{', '.join(_int32(x) for x in c['percept'])}}}, "
            f"{c['v']}, {c['omega']}}}"
        )
        steps += [f"{{{v}u, {n}u}}" for v, n in c["steps"]]
    lines += _c_array("scan_ranges", "uint16_t", ranges or ["0u"])
    lines += _c_array("perceive_cases", "perceive_case_t", cases)
    lines += _c_array("command_steps", "step_run_t", steps or ["{0u, 0u}"])
    lines += _c_array("command_cases", "command_case_t", commands)
    return lines

"""Firmware-in-the-loop: run a controller C file on a simulated ATmega2560 (simavr).

The step sequences are compiled into the firmware as a PROGMEM header; the
harness (``harness.c``) reports actions, final states and Timer1 cycle counts
over UART0, which simavr prints on its standard error.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from wallspec.spec.errors import Refusal, first_error_line

__all__ = ["FirmwareError", "FirmwareResult", "run_firmware", "toolchain_missing"]

HARNESS_C = Path(__file__).with_name("harness.c")
UART_H = Path(__file__).with_name("uart.h")

MCU = "atmega2560"
F_CPU = 16_000_000
CFLAGS = (
    f"-mmcu={MCU}",
    "-Os",
    "-std=c99",
    "-Wall",
    "-Wextra",
    "-Werror",
    "-pedantic",
    f"-DF_CPU={F_CPU}UL",
)
# pgm_read_byte reaches the first 64 KiB of flash only; leave room for the code.
MAX_VECTOR_BYTES = 60_000
STEP_CHUNK = 16_384
COMPILE_TIMEOUT_S = 60.0

SECTIONS = ("-ffunction-sections", "-fdata-sections")
# Sections of an AVR object: what occupies flash, and what occupies RAM.
# .rodata counts for both: avr-gcc's linker script copies it into RAM with .data.
FLASH_SECTIONS = (".text", ".progmem", ".rodata", ".data")
RAM_SECTIONS = (".data", ".bss", ".rodata", ".noinit")

# The perception and motion functions of the generated C (and the helpers they alone call).
MOTION_FUNCTIONS = ("perceive", "perceive_ex", "command", "in_arc", "wrap", "sin", "isqrt", "beam_clearance")
MOTION_DATA = ("motion", "sin_q14")

_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")
_RECORD = re.compile(r"@([A-Z])((?:[ \t]+-?\d+)*)[ \t]*;")


class FirmwareError(Refusal):
    """A compile, simulation or protocol failure, with the tool's first error line when it gave one."""


HARNESS_FIX = "run the firmware in simavr by hand and read what it printed: it crashed, or the harness is stale"
INSTALL_AVR = "install the AVR toolchain: sudo apt-get install gcc-avr binutils-avr avr-libc simavr"


@dataclass(frozen=True)
class FirmwareResult:
    actions: list[list[int]]
    final_states: list[tuple[int, int]]  # (k1, fx) per sequence
    cycles_min: int
    cycles_mean: float
    cycles_max: int
    flash_bytes: int  # controller object: .text + .progmem* + .rodata* + .data
    ram_bytes: int  # controller object: .data + .bss + .rodata*, plus state_bytes
    state_bytes: int  # sizeof(wf_state_t)


def _simavr() -> str | None:
    return shutil.which("simavr") or shutil.which("run_avr")


def toolchain_missing() -> str | None:
    """None if avr-gcc, avr-size and simavr are on PATH, else why not (for pytest.skip)."""
    missing = [tool for tool in ("avr-gcc", "avr-size") if shutil.which(tool) is None]
    if _simavr() is None:
        missing.append("simavr (or run_avr)")
    if missing:
        return "firmware toolchain missing: " + ", ".join(missing)
    return None


def _run(cmd: Sequence[str | Path], timeout_s: float, what: str) -> subprocess.CompletedProcess[str]:
    argv = [str(c) for c in cmd]
    try:
        proc = subprocess.run(argv, capture_output=True, text=True, errors="replace", timeout=timeout_s, check=False)
    except subprocess.TimeoutExpired as exc:
        raise FirmwareError(f"{what} timed out after {timeout_s:g} s ({argv[0]})",
                            "fix the firmware's endless loop, or give it more time") from exc
    except OSError as exc:
        raise FirmwareError(f"{what} could not start: {argv[0]} ({exc.strerror})", INSTALL_AVR) from exc
    if proc.returncode != 0:
        said = first_error_line(_ANSI.sub("", proc.stderr + proc.stdout))
        raise FirmwareError(f"{what} failed (exit {proc.returncode}): {said}", f"fix what {argv[0]} names") from None
    return proc


def _vectors_header(sequences: Sequence[Sequence[int]]) -> str:
    steps = [k for seq in sequences for k in seq]
    if any(len(seq) > 0xFFFF for seq in sequences):
        raise ValueError("a sequence may have at most 65535 steps")
    if 2 * len(sequences) + len(steps) > MAX_VECTOR_BYTES:
        raise ValueError(f"sequences too large for the firmware (> {MAX_VECTOR_BYTES} bytes)")
    if any(not isinstance(k, int) or not 0 <= k <= 0xFF for k in steps):
        raise ValueError("every step must be an int in 0..255 (uint8_t)")

    def body(values: Sequence[int]) -> str:
        # C forbids empty arrays: pad with one unused element.
        vals = [str(v) for v in values] or ["0"]
        return ",\n".join(", ".join(vals[i : i + 32]) for i in range(0, len(vals), 32))

    # avr-gcc caps one object at 32 KiB, so the steps come in chunks.
    chunks = [steps[i : i + STEP_CHUNK] for i in range(0, len(steps), STEP_CHUNK)] or [[]]
    arrays = "".join(
        f"static const uint8_t wf_steps_{i}[] PROGMEM = {{\n{body(c)}\n}};\n" for i, c in enumerate(chunks)
    )
    names = ", ".join(f"wf_steps_{i}" for i in range(len(chunks)))
    return (
        "/* Generated by verify/firmware/runner.py: step sequences for harness.c. */\n"
        "#ifndef VECTORS_FW_H\n#define VECTORS_FW_H\n"
        "#include <stdint.h>\n#include <avr/pgmspace.h>\n"
        f"#define WF_NSEQ {len(sequences)}u\n#define WF_STEP_CHUNK {STEP_CHUNK}u\n"
        "static const uint16_t wf_seq_len[] PROGMEM = {\n"
        f"{body([len(seq) for seq in sequences])}\n}};\n"
        f"{arrays}"
        f"static const uint8_t *const wf_step_chunk[] PROGMEM = {{{names}}};\n"
        "#endif\n"
    )


def section_table(obj: Path) -> dict[str, int]:
    """Section name -> bytes of one object file, from `avr-size -A`."""
    out = _run(["avr-size", "-A", obj], COMPILE_TIMEOUT_S, "avr-size").stdout
    table: dict[str, int] = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[0].startswith(".") and parts[1].isdigit():
            table[parts[0]] = table.get(parts[0], 0) + int(parts[1])
    return table


def motion_section(name: str) -> bool:
    """Whether a -ffunction-sections section holds perception or motion code (wf_perceive,
    wf_perceive_ex, wf_command and their helpers), which the decision figures leave out."""
    return name in {f".text.wf_{f}" for f in MOTION_FUNCTIONS} | {f".progmem.data.wf_{d}" for d in MOTION_DATA}


def _section_sizes(obj: Path) -> tuple[int, int]:
    """(flash, static RAM) bytes of the decision controller in one object file."""
    flash = ram = 0
    for name, size in section_table(obj).items():
        if motion_section(name):
            continue
        flash += size if _in_sections(name, FLASH_SECTIONS) else 0
        ram += size if _in_sections(name, RAM_SECTIONS) else 0
    return flash, ram


def _in_sections(name: str, prefixes: tuple[str, ...]) -> bool:
    # ".rodata.str1.1" is a ".rodata" section, ".database" would not be ".data".
    return any(name == p or name.startswith(p + ".") for p in prefixes)


def _parse(output: str, n_seq: int) -> tuple[dict[str, list[int]], list[list[int]], list[tuple[int, int]]]:
    """Check the harness protocol and return (scalar records, actions, final states)."""
    text = _ANSI.sub("", output)
    scalars: dict[str, list[int]] = {}
    actions: list[list[int]] = []
    finals: list[tuple[int, int]] = []
    expected = -1  # steps expected in the open sequence, -1 when none is open

    def fail(why: str) -> FirmwareError:
        return FirmwareError(f"unexpected harness output: {why}", HARNESS_FIX)

    for m in _RECORD.finditer(text):
        tag, fields = m.group(1), [int(f) for f in m.group(2).split()]
        if tag == "Q":
            if expected >= 0 or fields[:1] != [len(actions)] or len(fields) != 2:
                raise fail(f"sequence header {fields} out of order")
            actions.append([])
            expected = fields[1]
        elif tag == "A":
            if expected < 0 or len(actions[-1]) + len(fields) > expected:
                raise fail("actions outside a sequence or too many")
            actions[-1].extend(fields)
        elif tag == "E":
            if expected != len(actions[-1]) or len(fields) != 2:
                raise fail(f"sequence {len(actions) - 1} ended after {len(actions[-1])} actions")
            finals.append((fields[0], fields[1]))
            expected = -1
        else:
            scalars[tag] = fields
    if "D" not in scalars:
        raise fail("no end record (the firmware crashed or stopped early)")
    if len(finals) != n_seq or len(scalars.get("Z", [])) != 1 or len(scalars.get("C", [])) != 4:
        raise fail(f"{len(finals)} of {n_seq} sequences, or a missing size/cycle record")
    return scalars, actions, finals


def run_firmware(
    controller_c: Path,
    include_dir: Path,
    sequences: Sequence[Sequence[int]],
    workdir: Path,
    *,
    timeout_s: float = 30.0,
) -> FirmwareResult:
    """Build harness + controller for the ATmega2560, run it in simavr, parse the report.

    Each sequence starts from wf_init; every k is passed to wf_step. Raises
    FirmwareError on any compile, simulation or parse failure, ValueError on
    sequences that do not fit the firmware.
    """
    simavr = _simavr()
    if (reason := toolchain_missing()) is not None or simavr is None:
        raise FirmwareError(reason or "simavr missing", INSTALL_AVR)
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "vectors_fw.h").write_text(_vectors_header(sequences))
    # A copy of the harness in workdir: its quoted includes then resolve only to
    # workdir (vectors) and include_dir (the ABI header under test).
    harness = workdir / "harness.c"
    shutil.copyfile(HARNESS_C, harness)
    shutil.copyfile(UART_H, workdir / "uart.h")

    inc = f"-I{include_dir}"
    ctrl_o, harness_o, elf = workdir / "controller.o", workdir / "harness.o", workdir / "fw.elf"
    # -fno-common puts uninitialised globals into .bss, where avr-size sees them;
    # -ffunction-sections -fdata-sections let the decision figures leave perception out.
    _run(
        ["avr-gcc", *CFLAGS, "-fno-common", *SECTIONS, inc, "-c", controller_c, "-o", ctrl_o],
        COMPILE_TIMEOUT_S,
        "compiling the controller",
    )
    _run(
        ["avr-gcc", *CFLAGS, inc, f"-I{workdir}", "-c", harness, "-o", harness_o],
        COMPILE_TIMEOUT_S,
        "compiling the harness",
    )
    _run(["avr-gcc", f"-mmcu={MCU}", harness_o, ctrl_o, "-o", elf], COMPILE_TIMEOUT_S, "linking the firmware")
    flash, ram = _section_sizes(ctrl_o)

    proc = _run([simavr, "-m", MCU, "-f", str(F_CPU), elf], timeout_s, "simavr")
    scalars, actions, finals = _parse(proc.stderr + "\n" + proc.stdout, len(sequences))

    state_bytes = scalars["Z"][0]
    c_min, c_max, c_sum, count = scalars["C"]
    return FirmwareResult(
        actions=actions,
        final_states=finals,
        cycles_min=c_min,
        cycles_mean=c_sum / count if count else 0.0,
        cycles_max=c_max,
        flash_bytes=flash,
        ram_bytes=ram + state_bytes,
        state_bytes=state_bytes,
    )

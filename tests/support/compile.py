"""The C dialects every generated tree must compile in: C99 and GNU C, as C++ (the header
invites inclusion from C++ through `extern "C"`, and PlatformIO and some Arduino set-ups
compile the source itself as C++), and for the ATmega2560, as C and as C++."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

from wallspec.codegen.build import C_FLAGS  # -std=c99 -Wall -Wextra -Werror -pedantic

WARNINGS = [f for f in C_FLAGS if not f.startswith("-std=")]
DIALECTS: dict[str, list[str]] = {
    "c99": ["gcc", *C_FLAGS],
    "gnu99": ["gcc", "-std=gnu99", *WARNINGS],
    "c++": ["g++", "-x", "c++", "-std=c++17", *WARNINGS],
    "c++11": ["g++", "-x", "c++", "-std=c++11", *WARNINGS],
    "avr": ["avr-gcc", *C_FLAGS, "-mmcu=atmega2560", "-Os"],
    # avr-gcc 5.4's default C++ (gnu++98): avr-libc's <stdint.h> then leaves INT8_MAX and the
    # other limit macros out unless __STDC_LIMIT_MACROS is defined first.
    "avr-c++": ["avr-g++", "-x", "c++", "-std=gnu++98", *WARNINGS, "-mmcu=atmega2560", "-Os"],
}


def compile_errors(source: Path, out_dir: Path) -> dict[str, str]:
    """Dialect -> compiler output, for every dialect that fails or warns (avr-gcc skipped,
    with the reason, when it is not installed)."""
    failed: dict[str, str] = {}
    for dialect, command in DIALECTS.items():
        if shutil.which(command[0]) is None:
            continue
        result = subprocess.run(
            [*command, "-c", str(source), "-o", str(out_dir / f"{source.stem}-{dialect}.o")],
            capture_output=True,
            text=True,
            check=False,
        )
        if result.returncode != 0 or result.stderr:
            failed[dialect] = result.stderr
    return failed


def missing_compilers() -> list[str]:
    return [command[0] for command in DIALECTS.values() if shutil.which(command[0]) is None]

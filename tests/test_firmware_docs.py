"""docs/firmware.md: every shell block runs as shown, from a copy of the project root (the
generated library linked in), and the Arduino recipe gives a Mega 2560 image that fits."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from tests.conftest import ROOT

DOC = ROOT / "docs" / "firmware.md"
BLOCKS = re.findall(r"(?ms)^```sh\n(.*?)^```$", DOC.read_text(encoding="utf-8"))
CORE = Path("/usr/share/arduino/hardware/arduino/avr")  # the recipe's CORE: Debian's arduino-core-avr
MEGA_FLASH = 253952  # boards.txt: mega.menu.cpu.atmega2560.upload.maximum_size

pytestmark = pytest.mark.skipif(
    any(shutil.which(tool) is None for tool in ("avr-g++", "avr-gcc", "g++")) or not CORE.is_dir(),
    reason="needs avr-g++ (gcc-avr), g++ and the Arduino AVR core (arduino-core-avr); .ci/run installs them",
)


def run_block(block: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    (cwd / "generated").symlink_to(ROOT / "generated")
    return subprocess.run(
        ["bash", "-euo", "pipefail", "-c", block], cwd=cwd, capture_output=True, text=True, check=False, timeout=600
    )


def test_the_page_shows_the_cpp_builds_and_the_recipe() -> None:
    assert len(BLOCKS) == 2
    assert "-DDECIMAL_DIG=__DECIMAL_DIG__" in BLOCKS[1] and "arduino-cli" not in BLOCKS[1]


def test_the_library_compiles_as_cpp_as_shown(tmp_path: Path) -> None:
    done = run_block(BLOCKS[0], tmp_path)
    assert done.returncode == 0 and done.stderr == "", done.stderr


def test_the_arduino_recipe_builds_the_sketch_for_the_mega(tmp_path: Path) -> None:
    done = run_block(BLOCKS[1], tmp_path)
    assert done.returncode == 0 and "warning" not in done.stderr, done.stderr
    out = tmp_path / "build" / "arduino"
    assert (out / "WallFollow.hex").stat().st_size > 0
    text = int(re.search(r"(?m)^\.text\s+(\d+)", done.stdout).group(1))  # type: ignore[union-attr]
    assert 0 < text < MEGA_FLASH
    objects = {p.name for p in (out / "core").glob("*.o")}
    assert {"WString.cpp.o", "main.cpp.o", "wiring.c.o"} <= objects  # the whole core, WString.cpp included

"""generated/c/ as an Arduino and a PlatformIO library, and its example sketch built the way the
Arduino IDE builds it for an Arduino Mega 2560: the .ino becomes C++ behind `#include
<Arduino.h>`, compiled with avr-g++ against the Arduino AVR core and avr-libc, linked with
the library and the core; here with every warning an error in the sketch and the library."""

from __future__ import annotations

import hashlib
import json
import shutil
import subprocess
from pathlib import Path

import pytest

from tests.conftest import PAPER, ROOT
from wallspec.spec import load

LIBRARY = ROOT / "generated" / "c"
SKETCH = LIBRARY / "examples" / "WallFollow" / "WallFollow.ino"
CORE = Path("/usr/share/arduino/hardware/arduino/avr")  # Debian's arduino-core-avr
SPEC_VERSION = f"0.2.0+spec.{hashlib.sha256(PAPER.read_bytes()).hexdigest()[:12]}"
# The AVR core's platform.txt and boards.txt (mega, cpu atmega2560), as the IDE expands them.
BOARD = ["-mmcu=atmega2560", "-DF_CPU=16000000L", "-DARDUINO=10807", "-DARDUINO_AVR_MEGA2560", "-DARDUINO_ARCH_AVR"]
CPP_FLAGS = ["-c", "-g", "-Os", "-std=gnu++11", "-fpermissive", "-fno-exceptions", "-ffunction-sections"]
CPP_FLAGS += ["-fdata-sections", "-fno-threadsafe-statics", "-Wno-error=narrowing", "-flto"]
C_FLAGS = ["-c", "-g", "-Os", "-std=gnu11", "-ffunction-sections", "-fdata-sections", "-flto", "-fno-fat-lto-objects"]
STRICT = ["-Wall", "-Wextra", "-Werror"]
INCLUDES = ["-I", str(CORE / "cores" / "arduino"), "-I", str(CORE / "variants" / "mega"), "-I", str(LIBRARY)]


def properties(path: Path) -> dict[str, str]:
    lines = [line for line in path.read_text().splitlines() if line and not line.startswith("#")]
    return dict(line.split("=", 1) for line in lines)


def test_library_properties_has_every_required_field() -> None:
    props = properties(LIBRARY / "library.properties")
    required = {"name", "version", "author", "maintainer", "sentence", "paragraph", "category", "url", "architectures"}
    assert required <= set(props) and all(props[k] for k in required)
    assert props["name"] == "wallfollow" and props["version"] == SPEC_VERSION
    assert props["includes"] == "wallfollow.h" and (LIBRARY / "wallfollow.h").is_file()
    assert props["url"] == "https://doi.org/10.16383/j.aas.c190365"  # the paper
    assert not (LIBRARY / "src").exists()  # flat layout: the sources sit beside library.properties


def test_library_json_is_a_platformio_manifest_of_the_same_library() -> None:
    manifest = json.loads((LIBRARY / "library.json").read_text())
    assert manifest["name"] == "wallfollow" and manifest["version"] == SPEC_VERSION
    assert manifest["headers"] == "wallfollow.h" and manifest["frameworks"] == "*"
    build = manifest["build"]
    assert (LIBRARY / build["srcDir"] / "wallfollow.c").is_file() and build["srcFilter"] == ["+<wallfollow.c>"]
    (example,) = manifest["examples"]
    assert [LIBRARY / example["base"] / f for f in example["files"]] == [SKETCH]


def test_the_sketch_runs_scan_perceive_step_command_motor() -> None:
    text = SKETCH.read_text()
    loop = text.split("void loop()")[1]
    calls = ("read_scan()", "wf_perceive_ex(", "wf_step(", "wf_command(", "drive(v_mmps")
    order = [loop.index(call) for call in calls]
    assert order == sorted(order)
    assert "_V_MMPS" not in text and "switch" not in text  # the motion is wf_command's, not a table of its own


def run(cmd: list[str]) -> None:
    done = subprocess.run(cmd, capture_output=True, text=True, check=False, timeout=300)
    assert done.returncode == 0 and "warning" not in done.stderr, f"{' '.join(cmd)}\n{done.stderr}"


@pytest.mark.skipif(
    shutil.which("avr-g++") is None or not (CORE / "cores" / "arduino" / "Arduino.h").is_file(),
    reason="needs avr-g++ (gcc-avr) and the Arduino AVR core (arduino-core-avr); .ci/run installs both",
)
def test_the_example_sketch_builds_for_the_mega_2560(tmp_path: Path) -> None:
    sketch = tmp_path / "WallFollow.ino.cpp"
    sketch.write_text(f'#include <Arduino.h>\n#line 1 "{SKETCH}"\n{SKETCH.read_text()}')
    objects = [tmp_path / "sketch.o", tmp_path / "wallfollow.o"]
    run(["avr-g++", *CPP_FLAGS, *STRICT, *BOARD, *INCLUDES, str(sketch), "-o", str(objects[0])])
    run(["avr-gcc", *C_FLAGS, *STRICT, *BOARD, *INCLUDES, str(LIBRARY / "wallfollow.c"), "-o", str(objects[1])])
    core = tmp_path / "core"
    core.mkdir()
    for source in sorted((CORE / "cores" / "arduino").iterdir()):  # the core, with the IDE's default warnings
        obj = core / f"{source.name}.o"
        if source.suffix == ".cpp":
            # Debian's avr-gcc 5.4 <float.h> leaves DECIMAL_DIG out of C++11, which the core's
            # WString.cpp needs (the IDE's own avr-gcc 7.3 defines it): give it the compiler's value.
            cmd = ["avr-g++", *CPP_FLAGS, "-w", "-DDECIMAL_DIG=__DECIMAL_DIG__", *BOARD, *INCLUDES]
        elif source.suffix == ".c":
            cmd = ["avr-gcc", *C_FLAGS, "-w", *BOARD, *INCLUDES]
        elif source.suffix == ".S":
            cmd = ["avr-gcc", *C_FLAGS, "-w", "-x", "assembler-with-cpp", *BOARD, *INCLUDES]
        else:
            continue
        run([*cmd, str(source), "-o", str(obj)])
    elf = tmp_path / "WallFollow.elf"
    link = ["avr-gcc", "-w", "-Os", "-g", "-flto", "-fuse-linker-plugin", "-Wl,--gc-sections", "-mmcu=atmega2560"]
    run([*link, "-o", str(elf), *map(str, objects), *sorted(map(str, core.glob("*.o"))), "-lm"])
    size = subprocess.run(["avr-size", "-A", str(elf)], capture_output=True, text=True, check=True).stdout
    text = int(next(line.split()[1] for line in size.splitlines() if line.startswith(".text")))
    assert 0 < text < 253952  # fits the Mega's flash beside its bootloader (boards.txt maximum_size)


# The library's source compiled as C++, as PlatformIO and some Arduino set-ups do, in the
# dialects a firmware build meets: avr-gcc 5.4's default C++ (gnu++98), the IDE's gnu++11,
# and a host C++11 build; pedantic, every warning an error.
CXX_BUILDS = {
    "avr-gnu++98": ["avr-g++", "-std=gnu++98", "-mmcu=atmega2560", "-Os"],
    "avr-gnu++11": ["avr-g++", "-std=gnu++11", "-mmcu=atmega2560", "-Os"],
    "host-c++11": ["g++", "-std=c++11"],
}


@pytest.mark.parametrize("build", CXX_BUILDS, ids=list(CXX_BUILDS))
def test_the_library_compiles_as_cpp(build: str, tmp_path: Path) -> None:
    compiler = CXX_BUILDS[build]
    if shutil.which(compiler[0]) is None:
        pytest.skip(f"needs {compiler[0]}")
    counter = load(PAPER).counter
    # A sketch that includes <stdint.h> itself first (as <Arduino.h> does) still gets the counter's limits.
    user = tmp_path / "user.cpp"
    user.write_text(
        "#include <stdint.h>\n"
        '#include "wallfollow.h"\n'
        f"typedef char fx_min_holds[(WF_FX_MIN == {counter.min}) ? 1 : -1];\n"
        f"typedef char fx_max_holds[(WF_FX_MAX == {counter.max}) ? 1 : -1];\n"
        "int8_t wf_test_fx_span(void) { return (int8_t)(WF_FX_MAX + WF_FX_MIN); }\n"
    )
    strict = [*compiler, "-Wall", "-Wextra", "-Werror", "-pedantic", "-I", str(LIBRARY), "-c"]
    run([*strict, "-x", "c++", str(LIBRARY / "wallfollow.c"), "-o", str(tmp_path / "wallfollow.o")])
    run([*strict, str(user), "-o", str(tmp_path / "user.o")])

"""The report without the firmware toolchain: a skip with its fix, which --strict fails on;
and its hints never suggest a command that would refuse."""

from __future__ import annotations

import json
import os
from pathlib import Path

from junitparser import JUnitXml

from tests.conftest import ROOT, WALLSPEC
from wallspec.report.collect import Report
from wallspec.report.render import write

AVR_TOOLS = ("avr-", "simavr", "run_avr")


def path_without_avr(bin_dir: Path) -> str:
    """A PATH that finds every tool on this machine except the avr toolchain and simavr."""
    bin_dir.mkdir()
    for entry in os.environ["PATH"].split(os.pathsep):
        if not os.path.isdir(entry):
            continue
        for name in os.listdir(entry):
            target = Path(entry) / name
            if not name.startswith(AVR_TOOLS) and not (bin_dir / name).exists() and os.access(target, os.X_OK):
                (bin_dir / name).symlink_to(target)
    return str(bin_dir)


def test_without_the_avr_toolchain_the_firmware_is_skipped_and_strict_fails(tmp_path: Path) -> None:
    import subprocess

    env = {**os.environ, "PATH": path_without_avr(tmp_path / "bin")}
    runs = {
        strict: subprocess.run(
            [*WALLSPEC, "report", "--out", str(tmp_path / f"r{int(strict)}"), "--worlds", "simple_room",
             *(["--strict"] if strict else [])],
            cwd=ROOT, env=env, capture_output=True, text=True, timeout=900, check=False,
        )
        for strict in (False, True)
    }
    assert runs[False].returncode == 0, runs[False].stderr
    assert runs[True].returncode == 1, runs[True].stderr
    for strict, result in runs.items():
        assert result.stdout.splitlines()[-1] == "report: 19 passed, 0 failed, 1 skipped", result.stdout
        skip = [line for line in result.stderr.splitlines() if "skipped:" in line]
        assert len(skip) == 1 and "firmware toolchain missing: avr-gcc, avr-size, simavr" in skip[0]
        assert "apt-get install gcc-avr binutils-avr avr-libc simavr" in skip[0]
        out = tmp_path / f"r{int(strict)}"
        firmware = json.loads((out / "report.json").read_text())["sections"]["conformance"]["items"][-1]
        assert firmware["verdict"] == "skip" and firmware["error"].startswith("skipped: firmware toolchain missing")
        assert "| skip |" in (out / "report.md").read_text()
        cases = [case for suite in JUnitXml.fromfile(str(out / "junit.xml")) for case in suite]
        assert [c.name for c in cases if c.is_skipped] == ["firmware (atmega2560, simavr)"]


def test_a_stale_tree_with_failing_proofs_does_not_suggest_generate(tmp_path: Path) -> None:
    failed = {"name": "mirror", "status": "failed", "message": "broken", "counterexample": {"k1": 2}, "seconds": 0.1,
              "location": ["spec.yaml:1:1"], "wellformedness": False}
    report = Report("spec.yaml", "0" * 64)
    report.sections["checks"] = {"verdict": "fail", "items": [failed], "contradicted": []}
    report.sections["drift"] = {"verdict": "fail", "directory": "generated", "stale": ["c/wallfollow.c"], "files": 9}
    write(report, tmp_path)
    for name in ("report.md", "report.html"):
        text = (tmp_path / name).read_text()
        assert "wallspec generate" not in text and "fix the failing proofs first" in text
    report.sections["checks"] = {"verdict": "pass", "items": [{**failed, "status": "proved"}], "contradicted": []}
    write(report, tmp_path)
    assert "run `wallspec generate spec.yaml`" in (tmp_path / "report.md").read_text()

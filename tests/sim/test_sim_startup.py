"""What a plain `wallspec sim` loads: no plotting library unless --plot asks for plots."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from tests.conftest import ROOT

PROBE = """
import sys
from pathlib import Path
from wallspec.cli import main
sys.argv = ["wallspec", *sys.argv[1:]]
try:
    main()
except SystemExit as e:
    code = e.code
print("exit", code, "matplotlib" in sys.modules)
"""


def sim_modules(*args: str) -> str:
    proc = subprocess.run(
        [sys.executable, "-c", PROBE, "sim", *args], cwd=ROOT, capture_output=True, text=True, check=False, timeout=120
    )
    assert proc.stderr.count("Traceback") == 0, proc.stderr
    return proc.stdout.strip().splitlines()[-1]


def test_sim_without_plot_does_not_import_matplotlib() -> None:
    assert sim_modules("--world", "simple_room", "--impl", "python", "--max-time", "2", "--json") == "exit 1 False"


def test_sim_with_plot_imports_it(tmp_path: Path) -> None:
    out = sim_modules(
        "--world", "simple_room", "--impl", "python", "--max-time", "2", "--json", "--plot", str(tmp_path)
    )
    assert out == "exit 1 True"

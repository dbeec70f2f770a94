"""docs/replay.md: its shell block runs as shown, from a folder holding the project's spec/."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from tests.conftest import ROOT

DOC = (ROOT / "docs" / "replay.md").read_text(encoding="utf-8")
(BLOCK,) = re.findall(r"(?ms)^```sh\n(.*?)^```$", DOC)


def test_the_replay_example_runs_as_shown(tmp_path: Path) -> None:
    shutil.copytree(ROOT / "spec", tmp_path / "spec", ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    done = subprocess.run(
        ["bash", "-euo", "pipefail", "-c", BLOCK], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert "recorded " in done.stdout and ", 0 disagree" in done.stdout
    replay = json.loads((tmp_path / "replay" / "replay.json").read_text())
    mount = {"yaw_deg": 0.0, "from": "--mount-yaw", "laser_frame": "base_link", "base_frame": "base_link"}
    assert replay["mount"] == mount

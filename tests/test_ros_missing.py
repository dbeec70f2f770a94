"""Without the ros extra, the ROS commands say in one line what to install."""

from __future__ import annotations

import subprocess
import sys

import pytest

# An install where rclpy does not import, as without the extra.
WITHOUT_RCLPY = "import sys; sys.modules['rclpy'] = None; from wallspec.cli import main; main()"


@pytest.mark.parametrize("args", [["ros"], ["ros", "--impl", "python", "--ros-args", "-p", "stamped:=true"],
                                  ["sim", "--ros", "--world", "simple_room"]])
def test_without_the_extra_it_says_what_to_install(args: list[str]) -> None:
    done = subprocess.run([sys.executable, "-c", WITHOUT_RCLPY, *args], capture_output=True, text=True, timeout=120,
                          check=False)
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1, done.stderr
    assert "pip install 'wallspec[ros]'" in done.stderr

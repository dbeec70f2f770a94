"""The ROS 2 tests: real DDS between separate processes, each test on its own domain."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

pytest.importorskip("rclpy", reason="the ros extra is not installed: pip install 'wallspec[ros]'")

from tests.support.ros_graph import fresh_domain


@pytest.fixture
def ros_env() -> Iterator[dict[str, str]]:
    with fresh_domain() as env:
        yield env

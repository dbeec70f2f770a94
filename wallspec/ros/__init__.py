"""The rule base on a live ROS 2 graph (the ``ros`` extra: rclpy and Fast DDS, ROS 2 Kilted).

Modules, one job each; every one of them imports rclpy, so import them only after
:func:`missing` said the extra is there:

* :mod:`wallspec.ros.graph` -- joining the graph (rclpy without its own signal handlers), the
  QoS profiles and message conversions both sides share;
* :mod:`wallspec.ros.node` -- ``wallspec ros``: the generated perception, step and command on
  every LaserScan, with the watchdog, the bad-scan guard and the zero Twist on exit;
* :mod:`wallspec.ros.robot` -- ``wallspec sim --ros``: the simulator's robot as a controller
  of :func:`wallspec.sim.run.simulate` whose commands come over DDS.
"""

from __future__ import annotations

import importlib

#: The one line that installs the extra.
INSTALL_LINE = "pip install 'wallspec[ros]'"

_MODULES = ("rclpy", "sensor_msgs", "geometry_msgs", "nav_msgs", "rosgraph_msgs", "std_msgs", "visualization_msgs")


def missing() -> str | None:
    """The first ROS 2 Python package this install cannot import, or None when the extra is there."""
    for name in _MODULES:
        try:
            importlib.import_module(name)
        except ImportError:
            return name
    return None

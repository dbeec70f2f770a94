"""Closed-loop pymunk simulator for the wall-following rule base.

Modules, one job each:

* :mod:`sim.robot` -- ``Sector``, ``RobotConfig`` (from the spec, plus the simulated robot
  radius ``DEFAULT_ROBOT_RADIUS_M``) and the ``Controller`` protocol;
* :mod:`sim.controllers` -- the robot and the controllers of a spec (any implementation);
* :mod:`sim.world` -- the world file format, its validation (``WorldError``) and the built-in
  worlds in ``sim/worlds``;
* :mod:`sim.lidar` -- the numpy ray caster and the sector perception policy;
* :mod:`sim.physics` -- the pymunk space, robot body and collision counting;
* :mod:`sim.laps` -- lap criteria and path metrics as pure functions of a trajectory;
* :mod:`sim.run` -- ``simulate(...) -> RunResult``, the closed loop;
* :mod:`sim.rooms` -- seeded random rooms; :mod:`sim.survey` -- lap statistics over them;
* :mod:`sim.jobs` -- ``RoomJob``, the one job of every batch of rooms, carrying the spec and its
  target's code, and the worker's cache of built targets; :mod:`sim.executor` -- where a batch
  runs (a local pool or a Dask cluster); :mod:`sim.campaign` -- random rooms per target;
* :mod:`sim.plots` -- the paper-style figures.
"""

from wallspec import refuse_second_name

refuse_second_name(__name__, "wallspec.sim")

"""The ``mujoco`` robot backend: a physics simulation of WS1 in which the arm moves the cubes.

Public API::

    from rosa.plugins.robot.mujoco import MujocoBackend
    robot = MujocoBackend("scenes/ws1_table.yaml", speed=0.5)   # or a SceneFile
    robot.start()                                   # builds the model (nothing downloaded)
    robot.begin(RobotAction(mode="pick", position=(10, 8, 1)), now)
    progress = robot.step(now)                      # call at the loop's rate with its clock
    robot.measured_cubes()                          # {cube id: centre in table metres}
    robot.save_png("table.png", camera="overview")  # or render(...) -> RGB array

Modules: :mod:`.model` (the MJCF built from a scene file), :mod:`.textures` (OpenCV-drawn
letters and grid), :mod:`.kinematics` (UR5e DH and analytic IK), :mod:`.motion` (joint
trajectories), :mod:`.sim` (reading and driving the simulation), :mod:`.planner` (a plan per
mode), :mod:`.render` (offscreen pictures), :mod:`.backend` (:class:`MujocoBackend`).
Importing this package does not import mujoco; the first use of ``MujocoBackend`` does.
"""

from __future__ import annotations

from typing import Any

__all__ = ["MujocoBackend"]


def __getattr__(name: str) -> Any:
    if name == "MujocoBackend":
        from .backend import MujocoBackend
        return MujocoBackend
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

"""``MujocoBackend``: the robot backend in which a simulated UR5e really moves the cubes.

Implements :class:`rosa.plugins.robot.backend.Backend`.  Frames: grid positions ``(x, y,
level)`` in actions (:mod:`rosa.plugins.scene.grid`), table metres everywhere else (the
MuJoCo world frame).  Time: the backend keeps no clock of its own; :meth:`step` integrates the
physics (2 ms steps) from the last time it was given up to ``now``, the workstation's time in
seconds (simulated or wall), and the first time it is given is the simulation's time 0.  The
same actions at the same times give the same results; nothing here reads the wall clock or
draws random numbers.  While no action runs and nothing moves, time passes without stepping.

What each mode does (the paper's robot program, 5.2):

- ``pick``: above the cube at the safe height, open, straight down, close until the fingers
  stall on the cube, straight up; ``take`` is a pick from the hand-over tray.
- ``place``: above the target, straight down until the held cube's centre is at the target
  (``(level - 0.5) * cube`` above the table on the grid point), open, straight up; ``give`` is
  a place in the hand-over tray (``HANDOVER``).
- ``home`` / ``sleep``: joint targets (:data:`~.kinematics.HOME`, :data:`~.kinematics.SLEEP`);
  ``toggle_gripper``; ``greet``: a nod, the gripper straight up 6 cm and back in about a
  second; ``abort``: stop now (below).

When an action's motion ends the backend waits for the cubes to come to rest and reports
``Progress(done=True)`` with ``mismatch``: every cube more than :attr:`tolerance` from where
the actions put it (each reported once).  An action that cannot be done reports
``Progress(error=...)`` in one sentence and the arm holds where it is.

Abort, in any phase: the arm makes a category-2 stop (:meth:`.planner.Planner.stop`) and the
gripper holds its set point; once the cubes are at rest the backend looks again at what the
fingers hold (the cube both pads touch, :meth:`.sim.Sim.gripped`) and reports the stop done
with where every cube now is (``Progress.cubes``).  A cube the pads touch without squeezing it
(a grasp stopped half-way, a release stopped before the pads let go) is held: the next action
that carries it first closes the gripper on it.
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
from rosa.engine.messages import CubeMessage, RobotAction
from rosa.plugins.robot.backend import HANDOVER, TRAY_RADIUS, Place, Progress, place_of
from rosa.plugins.scene.scenefile import SceneFile, load_scene_file

from . import kinematics as kin
from .kinematics import ArmIK
from .model import TOOL_LENGTH, build_model
from .planner import OPEN, Key, PlanError, Planner
from .render import Pictures
from .sim import HALF_CUBE, Sim

SQUEEZE = 0.01           # m: the grip's set point is this far inside the pads when it squeezes


def open_viewer(sim: Sim) -> Any:
    """MuJoCo's passive viewer window on ``sim``, or a RuntimeError saying why there is none.

    GLFW ends the process when it finds no display, so that is checked first."""
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY")
                                                 or os.environ.get("WAYLAND_DISPLAY")):
        raise RuntimeError("the MuJoCo viewer needs a display (DISPLAY or WAYLAND_DISPLAY is not "
                           "set); run without realtime_viewer, or use render()/save_png()")
    try:
        import mujoco.viewer as viewer
        return viewer.launch_passive(sim.model, sim.data)
    except Exception as exc:                  # no GLFW, macOS without mjpython, ...
        raise RuntimeError(f"the MuJoCo viewer could not open a window: {exc}") from None


class MujocoBackend:
    """A UR5e-class arm with an RG6-like gripper on the WS1 table, in MuJoCo.

    ``scene``: a :class:`SceneFile` or the path of one.  ``speed``: fraction of the joints'
    maximum speeds (UR5e: 180 deg/s) the motions use.  ``realtime_viewer``: open MuJoCo's
    passive viewer window in :meth:`start` (needs a display); ``viewer`` is the same option
    under the name the robot plugin's config uses (``mujoco: {viewer: true}``).  ``tolerance``:
    metres a cube may lie from where an action put it before it is reported as a mismatch.
    """

    name = "mujoco"

    def __init__(self, scene: SceneFile | str | Path, *, speed: float = 0.5,
                 realtime_viewer: bool = False, tolerance: float = 0.005,
                 viewer: bool | None = None) -> None:
        if not 0.0 < speed <= 1.0:
            raise ValueError(f"speed is a fraction of the maximum joint speed, from 0 to 1, got {speed}")
        self.scene = scene if isinstance(scene, SceneFile) else load_scene_file(scene)
        self.speed, self.tolerance = speed, tolerance
        self.realtime_viewer = realtime_viewer if viewer is None else viewer
        self.sim: Sim | None = None
        self.held: Key | None = None                    # the cube in the gripper
        self._expected: dict[Key, np.ndarray | str | None] = {}
        self._gen: Iterator[None] | None = None
        self._detail = "idle"
        self._error: str | None = None
        self._result: Progress | None = None
        self._epoch: float | None = None
        self._steps = 0
        self._viewer: Any = None
        self._pictures: Pictures | None = None

    # --- lifecycle -----------------------------------------------------------------------
    def start(self) -> None:
        """Build the model; the arm stands at home with the gripper open."""
        built = build_model(self.scene)
        self.sim = Sim(built)
        self.ik = ArmIK(self.scene.robot_base.matrix(), TOOL_LENGTH)
        self.planner = Planner(self.sim, self.ik, self.scene.grid, self.speed)
        self._pictures = Pictures(self.sim)
        self._expected = {k: c for k, c in self.sim.cubes().items()}
        if self.realtime_viewer:
            self._viewer = open_viewer(self.sim)

    def stop(self) -> None:
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None
        if self._pictures is not None:
            self._pictures.close()

    # --- the Backend protocol ------------------------------------------------------------
    def begin(self, action: RobotAction, now: float) -> None:
        """Plan ``action`` from the state at ``now``; a refusal is reported by :meth:`step`."""
        sim = self._need()
        self._advance(now)
        self._gen, self._error, self._result = None, None, None
        try:
            steps, on_done = self._plan(action)
        except PlanError as exc:
            self._error = str(exc)
            sim.command(sim.q())
            return
        self._gen = self._run(steps, on_done)

    def step(self, now: float) -> Progress:
        self._advance(now)
        if self._viewer is not None:
            self._viewer.sync()
        if self._error is not None:
            error, self._error = self._error, None
            return Progress(error=error)
        if self._result is not None:
            result, self._result = self._result, None
            return result
        return Progress(detail=self._detail)

    def abort(self, now: float) -> None:
        """Stop at once from the state at ``now``; the action is dropped (never reported done
        or failed).  :meth:`step` reports the stop done once the arm and the cubes are at
        rest, with ``cubes``: where each cube then is."""
        self._need()
        self._advance(now)
        self._error, self._result = None, None
        self._gen = self._run(self.planner.stop(), self._stopped)

    def measured_cubes(self) -> dict[int, tuple[float, float, float]] | None:
        if self.sim is None:
            return None
        return {k: (float(c[0]), float(c[1]), float(c[2])) for k, c in self.sim.cubes().items()}

    # --- pictures and state for tests and tools ------------------------------------------
    def render(self, camera: str = "overview", width: int = 640, height: int = 480) -> np.ndarray:
        """An RGB image (height x width x 3, uint8) from the model's camera ``camera``."""
        self._need()
        assert self._pictures is not None
        return self._pictures.render(camera, width, height)

    def save_png(self, path: str | Path, camera: str = "overview", width: int = 800,
                 height: int = 600) -> Path:
        self._need()
        assert self._pictures is not None
        return self._pictures.save_png(path, camera, width, height)

    def joint_speeds(self) -> np.ndarray:
        """The arm's joint velocities, rad/s."""
        return self._need().qd()

    @property
    def time(self) -> float:
        """Simulated seconds since the first time the backend was given."""
        return self._steps * self._need().dt

    # --- inside --------------------------------------------------------------------------
    def _need(self) -> Sim:
        if self.sim is None:
            raise RuntimeError("the mujoco backend is not started: call start() first")
        return self.sim

    def _advance(self, now: float) -> None:
        sim = self._need()
        if self._epoch is None:
            self._epoch = now
        target = int(math.floor((now - self._epoch) / sim.dt + 1e-6))
        while self._steps < target:
            if self._gen is None and self._steps % 50 == 0 and sim.at_rest():
                sim.skip(target - self._steps)           # nothing moves: let the time pass
                self._steps = target
                break
            if self._gen is not None:
                self._control()
            sim.step()
            self._steps += 1

    def _control(self) -> None:
        assert self._gen is not None and self.sim is not None
        try:
            next(self._gen)
        except StopIteration:
            self._gen = None
        except PlanError as exc:
            self._gen = None
            self._detail = "idle"
            self._error = str(exc)
            self.sim.command(self.sim.q())
            self.held = self.sim.gripped()
            for k, e in self._expected.items():
                if isinstance(e, str) and k != self.held:
                    self._expected[k] = None

    def _run(self, steps: list, on_done: Callable[[], dict | None] | None) -> Iterator[None]:
        for detail, step in steps:
            self._detail = detail
            yield from step()
        self._detail = "settling"
        sim, t0 = self._need(), self._need().time
        while sim.time - t0 < 0.2 or (sim.time - t0 < 1.5 and max(
                sim.cube_speed(k) for k in sim.cube_bodies) > 0.002):
            yield
        cubes = on_done() if on_done is not None else None
        self._result = Progress(done=True, mismatch=self._mismatch(), cubes=cubes or {})
        self._detail = "idle"

    def _stopped(self) -> dict[Key, Place]:
        """After a stop: what the gripper holds now and where every cube is, which is from
        now on where each cube should be."""
        sim = self._need()
        self.held = sim.gripped()
        cubes = sim.cubes()
        for key, centre in cubes.items():
            self._expected[key] = "gripper" if key == self.held else centre
        return {key: place_of(self.scene.grid, tuple(centre), key == self.held)
                for key, centre in cubes.items()}

    def _secure(self) -> list:
        """Close on the held cube first if the pads only touch it (a grasp or a release that
        an abort stopped half-way), so it does not slip out on the way."""
        sim = self._need()
        if self.held is None or sim.grip_target < sim.finger() - SQUEEZE:
            return []
        return [("closing", self.planner.grip(0.0))]

    def _mismatch(self) -> list[str]:
        sim = self._need()
        out = []
        for key, expected in self._expected.items():
            label = self.scene.label(key)
            c = sim.cube(key)[0]
            if isinstance(expected, str):
                if not sim.in_hand(key):
                    out.append(f"{label} should be in the gripper but is at "
                               f"({c[0]:.3f}, {c[1]:.3f}, {c[2]:.3f}) m")
                    self._expected[key] = c
                continue
            if expected is None:
                self._expected[key] = c
                continue
            off = float(np.linalg.norm(c - expected))
            if off > self.tolerance:
                out.append(f"{label} is at ({c[0]:.3f}, {c[1]:.3f}, {c[2]:.3f}) m, "
                           f"{off * 1000:.0f} mm from ({expected[0]:.3f}, {expected[1]:.3f}, "
                           f"{expected[2]:.3f}) where it should be")
                self._expected[key] = c
        return out

    def _where(self, position: tuple[float, float, float] | None) -> str:
        x, y = (position or (0.0, 0.0, 0.0))[:2]
        return f"({x:g}, {y:g})"

    def _cube_near(self, centre: np.ndarray, radius: float,
                   want: CubeMessage | None = None) -> Key | None:
        """The cube standing nearest ``centre`` (within ``radius``); one matching ``want``'s
        id, or its letter and colour, first."""
        sim = self._need()
        near = sorted((float(np.linalg.norm(c - centre)), k) for k, c in sim.cubes().items()
                      if np.linalg.norm(c - centre) < radius and k != self.held)
        for _, k in near:
            c = self.scene.cube(k)
            if want is not None and want.id in (None, k) and want.letter in (None, c.letter) \
                    and want.color in (None, c.color):
                return k
        return near[0][1] if near else None

    def _plan(self, action: RobotAction) -> tuple[list, Callable[[], None] | None]:
        """The plan for ``action`` and what to note when it is done; PlanError if impossible."""
        mode = action.mode
        if mode in ("pick", "take"):
            return self._plan_pick(action)
        if mode in ("place", "give"):
            steps, on_done = self._plan_place(action)
            return self._secure() + steps, on_done
        if mode in ("home", "sleep"):
            return self._secure() + self.planner.joints(kin.HOME if mode == "home" else kin.SLEEP,
                                                        self.held), None
        if mode == "greet":
            return self._secure() + self.planner.nod(self.held), None
        if mode == "abort":
            return self.planner.stop(), self._stopped
        if mode == "toggle_gripper":
            return self._plan_toggle()
        raise PlanError(f"the mujoco robot has no mode {mode!r}")

    def _plan_pick(self, action: RobotAction) -> tuple[list, Callable[[], None]]:
        sim, grid = self._need(), self.scene.grid
        if self.held is not None:
            raise PlanError(f"the gripper already holds the {self.scene.label(self.held)}")
        if action.mode == "pick":
            assert action.position is not None
            where = self._where(action.position)
            key = self._cube_near(np.array(grid.to_table(*action.position)), 0.02, action.cube)
            if key is None:
                x, y, z = action.position
                raise PlanError(f"there is no cube at ({x:g}, {y:g}, {z:g})")
        else:
            where = "the hand-over tray"
            key = self._cube_near(np.array([HANDOVER[0], HANDOVER[1], HALF_CUBE]), TRAY_RADIUS,
                                  action.cube)
            if key is None:
                raise PlanError("there is no cube in the hand-over tray")
        c = sim.cube(key)[0]
        if any(abs(o[2] - c[2] - grid.cube) < 0.02 and np.linalg.norm(o[:2] - c[:2]) < grid.cube
               for k, o in sim.cubes().items() if k != key):
            raise PlanError(f"the cube at {where} has another cube on top of it")

        def picked() -> None:
            self.held = key
            self._expected[key] = "gripper"
        return self.planner.pick(key, where), picked

    def _plan_place(self, action: RobotAction) -> tuple[list, Callable[[], None]]:
        grid, held = self.scene.grid, self.held
        if held is None:
            raise PlanError("the gripper is empty: there is no cube to "
                            + ("place" if action.mode == "place" else "give"))
        if action.mode == "place":
            assert action.position is not None
            target = np.array(grid.to_table(*action.position))
            where = self._where(action.position)
            if not grid.contains(*action.position[:2]):
                raise PlanError(f"the place at {where} is off the grid")
        else:
            target = np.array([HANDOVER[0], HANDOVER[1], HALF_CUBE])
            where = "the hand-over tray"
        other = self._cube_near(target, grid.cube * 0.9)
        if other is not None:
            raise PlanError(f"the place at {where} is taken by the {self.scene.label(other)}"
                            if action.mode == "place" else "the hand-over tray is not empty")

        def placed() -> None:
            self.held = None
            self._expected[held] = target
        return self.planner.place(held, target, where), placed

    def _plan_toggle(self) -> tuple[list, Callable[[], None]]:
        sim = self._need()
        closing = sim.finger() > 0.03

        def toggled() -> None:
            was = self.held
            self.held = sim.between_fingers() if closing else None
            if was is not None and self.held is None:
                self._expected[was] = None               # dropped: it is where it falls
            if self.held is not None:
                self._expected[self.held] = "gripper"
        return [("closing" if closing else "opening", self.planner.grip(0.0 if closing else OPEN))], toggled

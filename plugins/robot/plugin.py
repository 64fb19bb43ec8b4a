"""The robot module as an engine plugin: ``robot_action`` in, ``robot_state`` and ``cube`` out.

Config picks the backend (``dryrun``, ``mujoco``, ``rtde`` or one a package installs in
the entry-point group ``rosa.robot_backends``, :mod:`.backends`) and the scene file it works in.
After each finished action the cube it handled is reported on ``cube`` with its new
position, as the paper's Robot Module reports to the Scene Module; the backend is stepped on
every tick with the workstation clock, so a simulated arm moves on simulated time.

After an abort the backend says where the cubes really are (the arm may have stopped with a
cube in the gripper, or after it let go); each cube that is not where the cube logic last
heard is reported on ``cube`` too, and the log says so.  The abort reaches the backend while
the ``robot_action`` message is delivered, in the tick it was published.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from rosa.engine import PluginContext, Subscriber, hookimpl
from rosa.engine.errors import PluginError
from rosa.engine.messages import IN_GRIPPER, WITH_USER, CubeMessage, RobotAction, RobotState

from ..scene.scenefile import load_scene_file
from .backend import HANDOVER, Progress
from .backends import ENTRY_POINT_GROUP, BackendSpec, backend_spec, installed_backends
from .queue import RobotQueue

DEFAULT_BACKEND = "mujoco"


def _where(place: tuple[float, ...]) -> str:
    if place == IN_GRIPPER:
        return "in the gripper"
    if place == WITH_USER:
        return "in the hand-over tray"
    x, y, level = place
    return f"at ({x:g}, {y:g})" + (f" on level {level:g}" if level > 1 else "")


class RobotPlugin:
    def __init__(self) -> None:
        self.config: dict = {}
        self.context: PluginContext = None  # type: ignore[assignment]  # set in rosa_configure
        self.queue: RobotQueue | None = None
        self.backend: Any = None
        self.backends: dict[str, BackendSpec | str] | None = None   # installed, once looked up

    def _backends(self) -> dict[str, BackendSpec | str]:
        if self.backends is None:
            self.backends = installed_backends()
        return self.backends

    @hookimpl
    def rosa_call_budget(self, simulated: bool) -> float | None:
        # On a simulated clock the MuJoCo backend steps its physics inside rosa_tick, which a
        # loaded machine can slow far past the workstation's budget; live it runs on a thread.
        return 60.0 if simulated else None

    @hookimpl
    def rosa_config_schema(self) -> dict:
        # each installed backend's options under its name, with the schema it gives
        options = {name: spec.schema if isinstance(spec, BackendSpec) else {"type": "object"}
                   for name, spec in self._backends().items()}
        return {
            "type": "object", "additionalProperties": False, "required": ["scene"],
            "properties": {
                "backend": {**({"enum": sorted(options)} if options else {"type": "string"}),
                            "description": f"an installed robot backend ({ENTRY_POINT_GROUP}); "
                                           f"default {DEFAULT_BACKEND}"},
                "scene": {"type": "string", "description": "scene file: grid, robot base, cubes"},
                **options,
            },
        }

    @hookimpl
    def rosa_configure(self, config: dict, context: PluginContext) -> None:
        self.config = config
        self.context = context
        self.scene_path = context.path(config["scene"])
        if not self.scene_path.exists():
            raise PluginError(f"scene file not found: {self.scene_path}")
        kind = config.get("backend", DEFAULT_BACKEND)
        required = backend_spec(kind, self._backends()).schema.get("required")
        if required and kind not in config:
            raise PluginError(f"the {kind} backend needs '{kind}: {{"
                              + ", ".join(f"{key}: ..." for key in required) + "}'")
        self.scene = load_scene_file(self.scene_path)
        self.grid = self.scene.grid
        # where each cube (by id) should be after the actions done so far, to compare with
        # what the backend measures
        self.expected = {c.id: c.position for c in self.scene.cubes}

    @hookimpl
    def rosa_topics(self) -> dict[str, type]:
        return {"cube": CubeMessage}

    def _make_backend(self) -> Any:
        kind = self.config.get("backend", DEFAULT_BACKEND)
        options = dict(self.config.get(kind) or {})
        return backend_spec(kind, self._backends()).make(self.scene_path, options)

    @hookimpl
    def rosa_start(self, context: PluginContext) -> None:
        self.backend = self._make_backend()
        self.backend.start()
        self.queue = RobotQueue(self.backend, self._report)
        self._report(self.queue.snapshot(context.clock.now()), None, None)

    @hookimpl
    def rosa_stop(self) -> None:
        if self.backend is not None:
            self.backend.stop()

    @hookimpl
    def rosa_emergency_stop(self) -> None:
        if self.queue is not None:
            self.queue.submit(RobotAction(mode="abort"), self.context.clock.now())

    @hookimpl
    def rosa_subscriptions(self) -> dict[str, Subscriber]:
        return {"robot_action": lambda action: self.queue.submit(action, self.context.clock.now())}

    @hookimpl
    def rosa_tick(self, now: float) -> None:
        self.queue.tick(now)

    def _report(self, state: RobotState, done: RobotAction | None, progress: Progress | None) -> None:
        if done is not None and progress is not None and progress.done and done.cube is not None:
            key = done.cube.id if done.cube.id is not None else self._id_of(done.cube)
            if key in self.expected:
                self.expected[key] = done.cube.position
            self.context.publish("cube", done.cube)
        if progress is not None and progress.mismatch:
            self.context.log("after " + done.mode + ": " + "; ".join(progress.mismatch))
        if progress is not None and progress.cubes:
            self._found(progress.cubes)
        self.context.publish("robot_state", state)

    def _found(self, cubes: dict[int, tuple[float, float, float]]) -> None:
        """Report each cube (by id) the backend found somewhere else than expected (after a
        stop), with its id, so the cube logic moves that one even if it has a twin."""
        moved = []
        for key, place in sorted(cubes.items()):
            place = tuple(float(v) for v in place)
            old = self.expected.get(key)
            if old is not None and tuple(float(v) for v in old) == place:
                continue
            self.expected[key] = place
            cube = self.scene.cube(key)
            self.context.publish("cube", CubeMessage(letter=cube.letter, color=cube.color,
                                                     position=place, id=key))
            moved.append(f"the {self.scene.label(key)} is {_where(place)}")
        if moved:
            self.context.log("after the stop: " + "; ".join(moved))

    @hookimpl
    def rosa_actions(self) -> dict[str, Any]:
        from rosa.engine.actions import ActionSpec

        return {"snapshot": ActionSpec(
            self._snapshot, {"type": "object", "required": ["path"], "additionalProperties": False,
                             "properties": {"path": {"type": "string"},
                                            "camera": {"enum": ["overview", "table_top"]}}},
            primary="path", description="render the simulated table to a PNG (mujoco backend)")}

    def _snapshot(self, ctx: Any, path: str, camera: str = "overview") -> None:
        save = getattr(self.backend, "save_png", None)
        if save is None:
            raise PluginError(f"the {self.backend.name} backend has no camera to render")
        try:
            save(self.context.path(path), camera=camera)
        except RuntimeError as exc:     # no offscreen OpenGL: the backend says what to install
            raise PluginError(str(exc)) from None
        ctx.log(f"table rendered to {path}")

    @hookimpl
    def rosa_conditions(self) -> dict[str, Any]:
        return {"robot_idle": lambda: self.queue is not None and self.queue.current is None
                and not self.queue.pending,
                "cube_error_mm": self.cube_error_mm,
                "max_cube_error_mm": self.max_cube_error_mm}

    def _id_of(self, cube: CubeMessage) -> int | None:
        """The id of a cube named by letter and colour alone (None: no such cube, or several)."""
        try:
            return self.scene.find(cube.letter, cube.color)
        except ValueError:
            return None

    def cube_error_mm(self, letter: str, color: str, nth: int | None = None) -> float | None:
        """How far the measured cube is from where the robot put it, in mm (None: unknown);
        ``nth``: which of several cubes of that letter and colour, from 1 in the scene file."""
        if not any((c.letter, c.color) == (letter, color) for c in self.scene.cubes):
            return None
        return self.error_mm(self.scene.find(letter, color, nth))

    def error_mm(self, key: int) -> float | None:
        """How far the measured cube ``key`` (its id) is from where the robot put it, in mm.

        A cube handed to the user is measured against the hand-over point, in the plane.
        """
        measured = self.backend.measured_cubes() if self.backend is not None else None
        if measured is None or key not in measured or key not in self.expected:
            return None
        pos = self.expected[key]
        m = np.asarray(measured[key])
        if pos == WITH_USER:
            return float(np.linalg.norm(m[:2] - np.asarray(HANDOVER)) * 1000)
        if pos == IN_GRIPPER:
            return None
        return float(np.linalg.norm(m - np.asarray(self.grid.to_table(*pos))) * 1000)

    def max_cube_error_mm(self) -> float | None:
        """The largest error over every cube on the table (None: nothing measured)."""
        errors = [self.error_mm(key) for key, pos in self.expected.items()
                  if pos not in (WITH_USER, IN_GRIPPER)]
        errors = [e for e in errors if e is not None]
        return max(errors) if errors else None

    @hookimpl
    def rosa_trace_panels(self) -> dict[str, Any]:
        from .panel import robot_panel

        return {"robot": lambda: robot_panel(
            self.config.get("backend", DEFAULT_BACKEND), self.context.blackboard.get("robot_state"),
            self.queue.detail if self.queue is not None else "")}

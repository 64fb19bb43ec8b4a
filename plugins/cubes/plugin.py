"""The cube module as an engine plugin.

Subscribes to ``cube_action``: each CubeAction is checked against the *planned* scene (the
scene after every robot action already queued) and becomes ``robot_action`` messages and a
``cube_plan``, or a ``cube_refused`` with the reason.  The robot reports each finished
action's cube on ``cube`` (paper 5.3.3: "the Robot Module would report the new position"),
which updates the scene itself; the blackboard key ``scene`` always holds the cubes as
``CubeMessage``s for behaviours and the view.  A cube is known by its id (its number in the
scene file); a report without one names its cube by letter and colour, if only one has them.

An abort (``robot_action`` mode ``abort``) empties the robot's queue, so nothing is planned
any more; while the arm stops, the robot reports on ``cube`` where the cubes really are.
CubeActions that arrive before the robot is ready again wait, and are planned then, from the
scene as the robot found it.
"""

from __future__ import annotations

from typing import Any

from rosa.engine import PluginContext, Subscriber, hookimpl
from rosa.engine.actions import ActionSpec
from rosa.engine.contracts import IntentSpec
from rosa.engine.messages import CubeAction, CubeMessage, RobotAction, RobotState

from ..scene.scenefile import load_scene_file
from .logic import Refused, apply_plan, plan, put_everything_back
from .messages import CubePlan, CubeRefusal
from .scene import CubeScene


class CubesPlugin:
    def __init__(self) -> None:
        self.context: PluginContext = None  # type: ignore[assignment]  # set in rosa_configure
        self.scene: CubeScene | None = None      # as the robot reports it
        self.planned: CubeScene | None = None    # after the queued actions
        self.next_id = 1
        self.in_flight: set[int] = set()   # robot actions sent, not yet on the robot's way
        self.robot = False                 # a robot reports its state on this workstation
        self.stopping = False              # an abort was sent; the robot is not ready yet
        self.waiting: list[CubeAction | None] = []   # to plan when it is (None: put back)

    @hookimpl
    def rosa_config_schema(self) -> dict:
        return {"type": "object", "additionalProperties": False, "required": ["scene"],
                "properties": {"scene": {"type": "string",
                                         "description": "scene file (grid, robot base, cubes)"}}}

    @hookimpl
    def rosa_configure(self, config: dict, context: PluginContext) -> None:
        scene_file = load_scene_file(context.path(config["scene"]))
        self.context = context
        self.scene_file = scene_file
        self.scene = CubeScene.from_cubes(scene_file.grid, scene_file.cubes)
        self.planned = self.scene.copy()
        self._publish_scene()

    @hookimpl
    def rosa_topics(self) -> dict[str, type]:
        return {"cube": CubeMessage, "cube_refused": CubeRefusal, "cube_plan": CubePlan}

    @hookimpl
    def rosa_blackboard(self) -> dict[str, Any]:
        return {"scene": self.scene.messages() if self.scene else (), "refusal": None}

    @hookimpl
    def rosa_publishes(self) -> list[str]:
        return ["robot_action"]     # only for the cube actions the workstation granted

    @hookimpl
    def rosa_subscriptions(self) -> dict[str, Subscriber]:
        return {"cube_action": self.on_cube_action, "cube": self.on_cube,
                "robot_state": self.on_robot_state, "robot_action": self.on_robot_action}

    def on_cube_action(self, message: CubeAction) -> None:
        """A cube action from the session; one that arrives while the arm stops waits."""
        if self.stopping:
            self.waiting.append(message)
        else:
            self.submit(message)

    def on_cube(self, message: CubeMessage) -> None:
        """The robot (or a camera) says where a cube is now."""
        key = self.scene.find(message) if isinstance(message.position, tuple) else None
        if key is None:
            self.context.log(f"cube update ignored: it needs a position and the cube's id, or a "
                             f"letter and colour only one cube has, got {message}")
            return
        self.scene.move(key, message.position)
        self._publish_scene()

    def on_robot_action(self, message: RobotAction) -> None:
        self.in_flight.discard(message.action_id)   # now delivered to the robot too
        if message.mode == "abort":
            self.stopping = self.robot              # no robot: nothing to wait for
            self.planned = self.scene.copy()        # the robot's queue is empty now

    def on_robot_state(self, message: RobotState) -> None:
        self.robot = True
        idle = message.state != "busy" and not message.queue and message.current is None
        if idle and not self.in_flight:
            self.planned = self.scene.copy()   # nothing pending: plan from what is real
            if self.stopping:
                self.stopping = False
                waiting, self.waiting = self.waiting, []
                for action in waiting:
                    if action is None:
                        self._put_back(None)
                    else:
                        self.submit(action)

    @hookimpl
    def rosa_trace_panels(self) -> dict[str, Any]:
        from .panel import table_panel

        return {"table": lambda: table_panel(self.context.blackboard.get("scene"))}

    def submit(self, action: CubeAction) -> bool:
        """Check ``action``; queue its robot actions or publish the refusal."""
        try:
            p = plan(self.planned, action)
        except Refused as exc:
            self._refuse(exc, action)
            return False
        self._send(p, action)
        return True

    def _refuse(self, exc: Refused, action: CubeAction | None) -> None:
        r = exc.refusal
        candidates = tuple(self.planned.message(k) for k in r.candidates if k in self.planned.cubes)
        refusal = CubeRefusal(kind=r.kind, reason=r.reason, action=action, candidates=candidates)
        self.context.blackboard.set("refusal", refusal)
        self.context.publish("cube_refused", refusal)

    def _send(self, p: Any, action: CubeAction | None) -> None:
        apply_plan(self.planned, p)
        for step in p.actions:
            self.context.publish("robot_action", RobotAction(
                mode=step.mode, position=step.position, cube=step.cube, action_id=self.next_id))
            self.in_flight.add(self.next_id)
            self.next_id += 1
        self.context.publish("cube_plan", CubePlan(text=p.text, steps=len(p.actions), action=action))

    def _publish_scene(self) -> None:
        self.context.blackboard.set("scene", self.scene.messages())

    # -- for behaviours -------------------------------------------------------------
    @hookimpl
    def rosa_intents(self) -> dict[str, IntentSpec]:
        # "put everything back": a command with no cube entities, which the dialogue answers
        # with put_everything_back.  The cube logic owns it because the speech domain does
        # not say it yet: its templates moved how unfinished cube commands are heard.
        return {"put_back": IntentSpec(command=True, adds=True)}

    @hookimpl
    def rosa_actions(self) -> dict[str, ActionSpec]:
        return {"put_everything_back": ActionSpec(self._put_back, {"type": "object",
                                                                   "additionalProperties": False},
                                                  description="move every cube to where it began")}

    def _put_back(self, ctx: Any) -> bool:
        if self.stopping:
            self.waiting.append(None)
            return True
        try:
            p = put_everything_back(self.planned)
        except Refused as exc:
            self._refuse(exc, None)
            return False
        self._send(p, None)
        return True

    @hookimpl
    def rosa_conditions(self) -> dict[str, Any]:
        return {
            "cube_at": self._cube_at,
            "gripper_cube": lambda: self._message(self.scene.in_gripper()),
            "cubes_with_user": lambda: [self._message(k) for k in self.scene.with_user()],
            "cube_position": self._position,
        }

    def _cube_at(self, cell: Any) -> CubeMessage | None:
        """The top cube covering a grid point (a Spot's cell), or None."""
        if cell is None:
            return None
        hits = self.scene.covering(float(cell[0]), float(cell[1]))
        return self._message(hits[0]) if hits else None

    def _position(self, letter: str, color: str, nth: int | None = None) -> Any:
        """Where the cube is; ``nth``: which of several of that letter and colour (from 1, in
        the scene file's order).  None for a cube the scene does not have."""
        if (letter, color) not in self.scene.kinds.values():
            return None
        return list(self.scene.cubes[self.scene_file.find(letter, color, nth)])

    def _message(self, key: Any) -> CubeMessage | None:
        return None if key is None else self.scene.message(key)

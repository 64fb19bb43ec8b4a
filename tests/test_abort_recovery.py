"""Stop at any moment, and always go on (issue 18): in physics, through the whole chain.

A workstation with the cube logic, the MuJoCo robot and a small chart that turns intents into
what the session's chart publishes ("stop" -> ``robot_action`` abort, a command ->
``cube_action``, "put everything back").  Each test moves the black R, says "stop" in one
phase of the pick or the place, and then checks what a user would notice: the cube logic's
scene, ``cube_position`` and ``gripper_cube`` say where the cubes really are (as the backend
measures them and the robot plugin expects them), and the next command ("put it down there",
"give it to me", "put everything back") is done with the cube where it was asked.  Cubes are
compared by id (their number in the scene file), so two black O stay two cubes across a stop.
"""

from __future__ import annotations

import os

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")
pytest.importorskip("mujoco")

from helpers import REPO, engine_for, step, write  # noqa: E402
from rosa.engine import hookimpl  # noqa: E402
from rosa.engine.messages import IN_GRIPPER, WITH_USER, Intent  # noqa: E402
from rosa.plugins.robot.backend import HANDOVER, place_of  # noqa: E402
from rosa.plugins.scene.scenefile import load_scene_file  # noqa: E402

SCENE = REPO / "scenes" / "ws1_table.yaml"
R = load_scene_file(SCENE).find("R", "black")              # the black R's id
START, TARGET = (22.0, 8.0, 1.0), (20.0, 18.0, 1.0)
ELSEWHERE = (24.0, 18.0, 1.0)

CHART = """
statechart: operator
initial: on
states:
  on:
    on:
      intent:
        - guard: "event.name == 'stop'"
          actions: [{publish: {topic: robot_action, message: {mode: abort}}}]
        - guard: "event.name == 'move'"
          actions: [{publish: {topic: cube_action, message: "=event.entities"}}]
        - guard: "event.name == 'put_back'"
          actions: [put_everything_back]
"""

WS = """
workstation: abort
plugins:
  - use: cubes
    config: {scene: %(scene)s}
  - use: robot
    config: {backend: %(backend)s, scene: %(scene)s%(options)s}
%(more)s
charts: [operator.yaml]
"""


class StopWord:
    """Says "stop" from its own ``rosa_tick`` at a given time, as the speech plugin does."""

    def __init__(self) -> None:
        self.at: float | None = None

    @hookimpl
    def rosa_tick(self, now: float) -> None:
        if self.at is not None and now >= self.at:
            self.at = None
            self.context.publish("intent", Intent(name="stop", text="stop"))

    @hookimpl
    def rosa_start(self, context) -> None:
        self.context = context


class Station:
    """The workstation, its clock, and what the tests read from it."""

    def __init__(self, tmp_path, backend: str = "mujoco", options: str = "", more: str = "",
                 scene=SCENE) -> None:
        write(tmp_path, "operator.yaml", CHART)
        ws = write(tmp_path, "ws.yaml", WS % {"scene": scene, "backend": backend,
                                              "options": options, "more": more})
        self.engine, self.rec, self.clock = engine_for(ws)
        self.engine.start()
        plugins = self.engine.loaded.host.plugins
        self.robot, self.cubes = plugins["robot"], plugins["cubes"]
        self.conditions = self.cubes.rosa_conditions()

    def say(self, name: str, **entities) -> None:
        self.engine.runtime.bus.publish("intent", Intent(name=name, entities=entities, text=name))

    def move(self, source: dict, destination: tuple) -> None:
        self.say("move", source=source, destination={"position": list(destination)})

    def tick(self) -> None:
        self.clock.advance(self.engine.period)
        self.engine.tick()

    def until(self, mode: str, detail: str, ticks: int = 0, limit: float = 30.0) -> None:
        """Tick until the robot is ``ticks`` ticks into phase ``detail`` of a ``mode``."""
        seen = 0
        for _ in range(round(limit / self.engine.period)):
            self.tick()
            q = self.robot.queue
            if q.current is not None and q.current.mode == mode and q.detail == detail:
                if seen == ticks:
                    return
                seen += 1
        pytest.fail(f"the robot never came {ticks} ticks into {mode}: {detail}")

    def idle(self, limit: float = 40.0) -> None:
        for _ in range(round(limit / self.engine.period)):
            self.tick()
            q = self.robot.queue
            if q.current is None and not q.pending:
                step(self.engine, self.clock, 0.5)
                return
        pytest.fail("the robot never became idle")

    # -- what the cube logic, the robot plugin and the backend say ----------------------
    def logic(self) -> dict:
        """The cube logic's scene, {id: position}; ``cube_position`` must say the same."""
        cubes = self.engine.runtime.blackboard["scene"]
        for c in cubes:
            twins = sorted(t.id for t in cubes if (t.letter, t.color) == (c.letter, c.color))
            nth = twins.index(c.id) + 1
            assert tuple(self.conditions["cube_position"](c.letter, c.color, nth)) == tuple(c.position)
        return {c.id: tuple(c.position) for c in cubes}

    def measured(self) -> dict:
        backend = self.robot.backend
        grid = backend.scene.grid
        return {key: place_of(grid, centre, key == backend.held)
                for key, centre in backend.measured_cubes().items()}

    def gripper(self) -> int | None:
        """The id of the cube the cube logic believes in the gripper."""
        held = self.conditions["gripper_cube"]()
        return None if held is None else held.id

    def agree(self) -> dict:
        """The scene as all of them see it; fails where any two disagree."""
        scene = self.logic()
        assert self.measured() == scene
        assert {k: tuple(float(v) for v in p) for k, p in self.robot.expected.items()} == scene
        assert self.gripper() == self.robot.backend.held == self.robot.backend.sim.gripped()
        errors = self.robot.max_cube_error_mm()
        assert errors is not None and errors < 5           # every cube on the table within 5 mm
        return scene

    def refusals(self) -> list[str]:
        return [e.data["message"].reason for e in self.rec.of("message", "cube_refused")]

    def logs(self) -> list[str]:
        return [e.data["text"] for e in self.rec.of("log")]

    def in_tray(self, key) -> bool:
        c = np.array(self.robot.backend.measured_cubes()[key])
        return bool(np.linalg.norm(c[:2] - np.array(HANDOVER)) < 0.03)


@pytest.fixture
def station(tmp_path) -> Station:
    return Station(tmp_path)


def stop_in(station: Station, mode: str, detail: str, ticks: int = 0) -> dict:
    """Move the black R to TARGET, say "stop" in ``detail`` of ``mode``, wait until the
    robot is ready again; the scene as everyone agrees it is."""
    station.move({"letter": "R", "color": "black"}, TARGET)
    station.until(mode, detail, ticks)
    station.say("stop")
    station.idle()
    return station.agree()


def others_unmoved(scene: dict, initial: dict) -> bool:
    return all(scene[k] == initial[k] for k in initial if k != R)


def test_stop_while_approaching_leaves_the_cube_and_give_it_works(station):
    initial = station.logic()
    scene = stop_in(station, "pick", "moving above the cube", ticks=8)
    assert scene[R] == START and station.gripper() is None and others_unmoved(scene, initial)
    station.move({"letter": "R", "color": "black"}, WITH_USER)          # "give me the R"
    station.idle()
    assert station.agree()[R] == WITH_USER and station.in_tray(R)


def test_stop_while_grasping_then_put_it_there(station):
    scene = stop_in(station, "pick", "closing", ticks=3)       # the pads on the cube, not squeezing
    assert scene[R] == IN_GRIPPER and station.gripper() == R
    assert "after the stop: the black R is in the gripper" in station.logs()
    station.move({"position": list(IN_GRIPPER)}, TARGET)                # "put it down there"
    station.idle()
    assert station.agree()[R] == TARGET and station.gripper() is None


def test_stop_while_lifting_then_put_it_down_here(station):
    scene = stop_in(station, "pick", "lifting", ticks=2)
    assert scene[R] == IN_GRIPPER and station.gripper() == R
    station.move({"position": list(IN_GRIPPER)}, ELSEWHERE)             # "put it down here"
    station.idle()
    assert station.refusals() == []                                    # not "The gripper is empty."
    assert station.agree()[R] == ELSEWHERE


def test_a_stop_lifting_one_of_two_black_o_leaves_that_one_in_the_gripper(tmp_path):
    """Two identical cubes: the one whose lift was stopped (by id) is in the gripper, its twin
    stays where it was, and "put it down here" puts that one down."""
    scene = write(tmp_path, "twins.yaml", SCENE.read_text() + """\
  - {letter: O, color: black, position: [4, 6, 1]}
  - {letter: O, color: black, position: [12, 6, 1]}
""")
    first, second = (load_scene_file(scene).find("O", "black", n) for n in (1, 2))
    station = Station(tmp_path, scene=scene)
    station.move({"letter": "O", "color": "black", "position": [12, 6, 1]}, TARGET)
    station.until("pick", "lifting", 2)
    station.say("stop")
    station.idle()
    found = station.agree()
    assert found[second] == IN_GRIPPER and station.gripper() == second
    assert found[first] == (4.0, 6.0, 1.0)
    station.move({"position": list(IN_GRIPPER)}, ELSEWHERE)             # "put it down here"
    station.idle()
    assert station.refusals() == []
    found = station.agree()
    assert found[second] == ELSEWHERE and found[first] == (4.0, 6.0, 1.0)
    assert station.gripper() is None


def test_stop_while_carrying_then_give_it(station):
    scene = stop_in(station, "place", "moving above the place", ticks=10)
    assert scene[R] == IN_GRIPPER
    station.move({"position": list(IN_GRIPPER)}, WITH_USER)             # "give it to me"
    station.idle()
    assert station.agree()[R] == WITH_USER and station.in_tray(R)


def test_stop_while_lowering_then_put_it_down_elsewhere(station):
    scene = stop_in(station, "place", "descending", ticks=3)
    assert scene[R] == IN_GRIPPER
    station.move({"position": list(IN_GRIPPER)}, ELSEWHERE)
    station.idle()
    assert station.agree()[R] == ELSEWHERE


def test_stop_while_releasing_then_put_everything_back(station):
    initial = station.logic()
    stop_in(station, "place", "releasing", ticks=5)             # the pads let go: it stands
    scene = station.agree()
    assert scene[R] == TARGET and station.gripper() is None
    assert "after the stop: the black R is at (20, 18)" in station.logs()
    station.say("put_back")
    station.idle()
    assert station.refusals() == []                    # not "I am holding the black R..."
    assert station.agree() == initial


def test_stop_as_the_release_begins_then_give_it(station):
    stop_in(station, "place", "releasing", ticks=2)             # the pads still hold it
    scene = station.agree()
    assert scene[R] == IN_GRIPPER and station.gripper() == R
    station.move({"position": list(IN_GRIPPER)}, WITH_USER)
    station.idle()
    assert station.refusals() == []
    assert station.agree()[R] == WITH_USER and station.in_tray(R)


def test_stop_while_retreating_then_put_everything_back(station):
    initial = station.logic()
    scene = stop_in(station, "place", "retreating", ticks=2)
    assert scene[R] == TARGET and station.gripper() is None
    station.say("put_back")
    station.idle()
    assert station.refusals() == []
    assert station.agree() == initial


def test_a_command_said_while_the_arm_stops_waits_for_it(station):
    """"Stop ... put it down there" in quick succession: planned once the robot has said
    where the cube is, not from what the cube logic believed before the stop."""
    station.move({"letter": "R", "color": "black"}, TARGET)
    station.until("pick", "lifting", 2)
    station.say("stop")
    station.move({"position": list(IN_GRIPPER)}, ELSEWHERE)
    station.tick()
    assert station.robot.queue.current.mode == "abort"      # still stopping
    station.idle()
    assert station.refusals() == []
    assert station.agree()[R] == ELSEWHERE


def test_the_stop_reaches_the_backend_in_the_tick_of_the_stop_intent(station):
    station.move({"letter": "R", "color": "black"}, TARGET)
    station.until("place", "moving above the place", 10)
    station.say("stop")
    station.tick()
    now = station.clock.now()
    states = [e.data["message"] for e in station.rec.of("message", "robot_state")]
    assert states[-1].message == "aborted place" and states[-1].timestamp == now


def test_a_stop_said_by_a_plugin_during_its_tick_reaches_the_backend_that_tick(tmp_path):
    station = Station(tmp_path, more="  - use: test_abort_recovery:StopWord\n")
    word = station.engine.loaded.host.plugins["stopword"]
    station.move({"letter": "R", "color": "black"}, TARGET)
    station.until("pick", "moving above the cube", 8)
    word.at = station.clock.now() + station.engine.period
    station.tick()
    states = [e.data["message"] for e in station.rec.of("message", "robot_state")]
    assert states[-1].message == "aborted pick" and states[-1].timestamp == station.clock.now()


def test_the_arm_stops_within_two_ticks_and_15_mm(station):
    """A category-2 stop from the carry's top speed (about 0.5 m/s at speed 0.5), counted from
    the tick that hears "stop" (the backend is told then): simulated time and distance."""
    station.move({"letter": "R", "color": "black"}, TARGET)
    station.until("place", "moving above the place", 10)
    sim = station.robot.backend.sim
    station.say("stop")
    station.tick()
    before = sim.tcp()[0]
    station.tick()
    station.tick()
    assert np.abs(sim.qd()).max() < 0.02
    assert np.linalg.norm(sim.tcp()[0] - before) < 0.015


def test_dryrun_abort_leaves_the_cubes_where_the_finished_actions_put_them(tmp_path):
    """The dryrun backend's actions are all or nothing: a stopped pick never happened, a
    stopped place leaves the cube in the gripper; the user goes on from there."""
    station = Station(tmp_path, backend="dryrun", options=", dryrun: {duration: 1.0}")
    station.move({"letter": "R", "color": "black"}, TARGET)
    station.until("pick", "pick", 10)
    station.say("stop")
    station.idle()
    assert station.logic()[R] == START and station.gripper() is None
    station.move({"letter": "R", "color": "black"}, TARGET)
    station.until("place", "place", 10)
    station.say("stop")
    station.idle()
    assert station.logic()[R] == IN_GRIPPER and station.gripper() == R
    station.move({"position": list(IN_GRIPPER)}, WITH_USER)
    station.idle()
    assert station.logic()[R] == WITH_USER and station.refusals() == []
    assert station.robot.backend.log[-1] == "give"


def test_without_a_robot_a_stop_holds_no_command_back(tmp_path):
    write(tmp_path, "operator.yaml", CHART)
    ws = write(tmp_path, "ws.yaml", f"""
        workstation: no_robot
        plugins:
          - use: cubes
            config: {{scene: {SCENE}}}
        charts: [operator.yaml]
        """)
    engine, rec, clock = engine_for(ws)
    bus = engine.runtime.bus
    bus.publish("intent", Intent(name="stop", text="stop"))
    step(engine, clock, 0.1)
    bus.publish("intent", Intent(name="move", text="move", entities={
        "source": {"letter": "R", "color": "black"}, "destination": {"position": list(TARGET)}}))
    step(engine, clock, 0.1)
    assert [e.data["message"].text for e in rec.of("message", "cube_plan")] == \
        ["pick-place the black R at (20, 18)"]

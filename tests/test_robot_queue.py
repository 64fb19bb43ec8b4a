"""The robot module's queue (paper 5.2) with the dry-run backend, and the cube plugin on the bus."""

from __future__ import annotations

from helpers import REPO, engine_for, step, write
from rosa.engine.messages import CubeAction, CubeMessage, RobotAction
from rosa.plugins.robot.backend import Progress
from rosa.plugins.robot.dryrun import DryRunBackend
from rosa.plugins.robot.queue import RobotQueue


def make(duration=1.0):
    reports = []
    q = RobotQueue(DryRunBackend(duration), lambda s, done, p: reports.append((s, done)))
    return q, reports


def test_actions_wait_while_busy_and_run_in_order():
    q, reports = make()
    q.submit(RobotAction(mode="pick", position=(10, 8, 1)), 0.0)
    q.submit(RobotAction(mode="place", position=(20, 8, 1)), 0.0)
    assert q.state == "busy" and q.current.mode == "pick" and len(q.pending) == 1
    q.tick(0.5)
    assert q.current.mode == "pick"
    q.tick(1.0)
    assert q.current.mode == "place" and q.state == "busy"
    q.tick(2.0)
    assert q.state == "ready" and q.current is None
    assert q.backend.log == ["pick (10.0, 8.0, 1.0)", "place (20.0, 8.0, 1.0)"]
    assert [d.mode for _, d in reports if d is not None] == ["pick", "place"]
    assert reports[-1][0].state == "ready"


def test_abort_pre_empts_the_queue_and_stops_motion():
    q, reports = make()
    for mode in ("pick", "place"):
        q.submit(RobotAction(mode=mode, position=(10, 8, 1)), 0.0)
    q.tick(0.5)
    q.submit(RobotAction(mode="abort"), 0.5)
    assert q.backend.log[-1] == "abort"                        # the backend knows at once
    assert q.current.mode == "abort" and not q.pending and q.state == "busy"   # stopping
    assert q.message == "aborted pick"
    q.submit(RobotAction(mode="home"), 0.5)                    # waits for the stop
    assert q.current.mode == "abort"
    q.tick(0.6)                                                # at rest: the next one begins
    assert q.current.mode == "home" and q.message == "aborted pick"
    q.tick(3.0)
    assert [d.mode for _, d in reports if d is not None] == ["abort", "home"]   # pick never done
    assert q.state == "ready" and q.backend.log == ["pick (10.0, 8.0, 1.0)", "abort", "home"]


def test_a_failed_action_empties_the_queue_and_reports_the_error():
    class Failing(DryRunBackend):
        def step(self, now):
            return Progress(error="the cube at (10, 8) is out of reach") if self.current else Progress()

    reports = []
    q = RobotQueue(Failing(), lambda s, done, p: reports.append(s))
    q.submit(RobotAction(mode="pick", position=(10, 8, 1)), 0.0)
    q.submit(RobotAction(mode="place", position=(20, 8, 1)), 0.0)
    q.tick(0.1)
    assert q.state == "error" and not q.pending
    assert reports[-1].message == "the cube at (10, 8) is out of reach"
    q.submit(RobotAction(mode="home"), 0.2)                   # the next action clears the error
    assert q.state == "busy"


WS = """
workstation: t
plugins:
  - use: cubes
    config: {scene: %(scene)s}
  - use: robot
    config: {backend: dryrun, scene: %(scene)s, dryrun: {duration: 0.5}}
"""


def test_cube_action_on_the_bus_moves_the_virtual_cube_after_the_robot(tmp_path):
    ws = write(tmp_path, "ws.yaml", WS % {"scene": REPO / "scenes/ws1_table.yaml"})
    engine, rec, clock = engine_for(ws)
    engine.start()
    bus = engine.runtime.bus
    bus.publish("cube_action", CubeAction(source=CubeMessage(letter="R"),
                                          destination=CubeMessage(position=(20, 18, 0))),
                "chart:session")    # as the session's behaviours do
    step(engine, clock, 0.2)
    plans = [e.data["message"].text for e in rec.of("message", "cube_plan")]
    assert plans == ["pick-place the black R at (20, 18)"]
    scene = {(c.letter, c.color): c.position for c in engine.runtime.blackboard["scene"]}
    assert scene[("R", "black")] == (22, 8, 1)              # not yet: the robot is busy
    step(engine, clock, 1.0)
    scene = {(c.letter, c.color): c.position for c in engine.runtime.blackboard["scene"]}
    assert scene[("R", "black")] == (20, 18, 1)
    states = [e.data["message"].state for e in rec.of("message", "robot_state")]
    assert states[0] == "ready" and "busy" in states and states[-1] == "ready"


def test_refused_cube_action_is_published_with_its_reason(tmp_path):
    ws = write(tmp_path, "ws.yaml", WS % {"scene": REPO / "scenes/ws1_table.yaml"})
    engine, rec, clock = engine_for(ws)
    engine.start()
    engine.runtime.bus.publish("cube_action", CubeAction(
        source=CubeMessage(letter="A"), destination=CubeMessage(position=(20, 18, 0))),
        "chart:session")
    step(engine, clock, 0.2)
    refused = [e.data["message"] for e in rec.of("message", "cube_refused")]
    assert refused[0].kind == "ambiguous"
    assert refused[0].reason == "There are 2 cubes A: black at (10, 8) and white at (10, 14)."
    assert {c.color for c in refused[0].candidates} == {"black", "white"}
    assert rec.of("message", "robot_action") == []


def test_scenario_ends_when_the_robot_is_done_and_settled(tmp_path):
    from rosa.engine.scenario import load_scenario, run_scenario

    ws = write(tmp_path, "ws.yaml", WS % {"scene": REPO / "scenes/ws1_table.yaml"})
    engine, rec, clock = engine_for(ws)
    path = write(tmp_path, "s.yaml", """
        scenario: move R
        grants: [cube_action]
        duration: 60s
        end_when: "robot_idle()"
        settle: 2s
        steps:
          - {at: 0.5s, topic: cube_action,
             message: {source: {letter: R}, destination: {position: [20, 18, 1]}}}
        expect:
          - expr: "cube_position('R', 'black') == [20, 18, 1]"
        """)
    loaded = engine.loaded
    scenario = load_scenario(path, loaded.registry, loaded.known_events())
    outcomes = run_scenario(engine, scenario)
    assert [o.ok for o in outcomes] == [True]
    assert 2.5 < clock.now() < 4.0       # two 0.5 s actions, 2 s settling: not 60 s


def test_scenario_whose_end_never_comes_fails(tmp_path):
    from rosa.engine.scenario import load_scenario, run_scenario

    ws = write(tmp_path, "ws.yaml", WS % {"scene": REPO / "scenes/ws1_table.yaml"})
    engine, rec, clock = engine_for(ws)
    path = write(tmp_path, "s.yaml", """
        scenario: never
        duration: 2s
        end_when: "cube_position('R', 'black') == [1, 1, 1]"
        steps: []
        """)
    scenario = load_scenario(path, engine.loaded.registry, engine.loaded.known_events())
    outcomes = run_scenario(engine, scenario)
    assert not outcomes[0].ok and "never held within the scenario's duration (2 s)" in outcomes[0].message

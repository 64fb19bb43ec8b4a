"""Scenarios end to end: the shipped demo drives a chart and a tree; runs are deterministic."""

from __future__ import annotations

import pytest
from helpers import REPO, write
from rosa.engine.clock import SimClock
from rosa.engine.loop import Engine
from rosa.engine.scenario import load_scenario, run_scenario, scenario_overrides
from rosa.engine.trace import Recorder
from rosa.engine.workstation import load_workstation


def run(ws, scenario_path):
    loaded = load_workstation(ws, SimClock(), overrides=scenario_overrides(scenario_path))
    recorder = Recorder()
    loaded.runtime.trace.listen(recorder)
    scenario = load_scenario(scenario_path, loaded.registry, loaded.known_events())
    outcomes = run_scenario(Engine(loaded), scenario)
    return outcomes, recorder


def test_demo_scenario_drives_chart_and_tree_end_to_end():
    outcomes, rec = run(REPO / "workstations/ws1.yaml", REPO / "scenarios/demo.yaml")
    assert outcomes and all(o.ok for o in outcomes), [o.message for o in outcomes if not o.ok]
    # the commands tree filled "spot" from the pointing gesture
    cube_actions = [e.data["message"] for e in rec.of("message", "cube_action")]
    assert len(cube_actions) == 1
    assert cube_actions[0].destination.position == (10.0, 6.0, 0.0)   # level 0: where it rests
    assert cube_actions[0].source.letter == "A"
    said = [e.data["message"].text for e in rec.of("message", "say")]
    assert said == ["Hello Alice!", "Goodbye Alice."]


@pytest.mark.slow
def test_two_runs_of_one_scenario_give_identical_traces():
    _, first = run(REPO / "workstations/ws1.yaml", REPO / "scenarios/demo.yaml")
    _, second = run(REPO / "workstations/ws1.yaml", REPO / "scenarios/demo.yaml")
    a = [e.to_json() for e in first.events]
    b = [e.to_json() for e in second.events]
    assert len(a) > 200
    assert a == b


def test_a_failed_expectation_says_what_differed(tmp_path):
    path = write(tmp_path, "s.yaml", """
        scenario: expects too much
        steps:
          - {at: 0.5s, topic: attention, message: {person_id: 1, score: 0.9, attentive: true}}
        expect:
          - {at: 1s, state: {session: signed_in}}
          - blackboard: {user_name: Bob}
        """)
    outcomes, _ = run(REPO / "workstations/ws1.yaml", path)
    failed = [o.message for o in outcomes if not o.ok]
    assert failed == [
        f"{path}:5: expect[0]: at 1.00s: state of session: expected signed_in, got identifying",
        f"{path}:6: expect[1]: at 3.00s: blackboard user_name: expected 'Bob', got ''",
    ]

"""Contracts that loading checks: the intent vocabulary (each intent has one owner: the
speech domain for what is said, the cube logic for "put everything back") and the blackboard
keys plugins read."""

from __future__ import annotations

import pytest
from helpers import REPO, write
from rosa.engine.clock import SimClock
from rosa.engine.errors import ConfigError, ConfigErrors
from rosa.engine.scenario import load_scenario
from rosa.engine.workstation import load_workstation

DOMAIN = REPO / "plugins/speech/domain/cubes.yaml"
CUBES = REPO / "scenes/ws1_table.yaml"
CHART = """
statechart: main
initial: idle
states:
  idle:
    on:
      intent: {target: busy, guard: "event.name == '{name}'"}
  busy: {}
"""
WS = f"""
workstation: test
plugins:
  - use: intents
    config: {{domain: {DOMAIN}}}
charts: [main.yaml]
"""
SCENARIO = """
scenario: s
steps:
  - {at: 1s, topic: intent, message: {name: NAME, text: "move this one there",
       entities: ENTITIES}}
"""


def ws_with(tmp_path, name: str, text: str = WS):
    write(tmp_path, "main.yaml", CHART.replace("{name}", name))
    return write(tmp_path, "ws.yaml", text)


def error_of(path) -> str:
    with pytest.raises((ConfigError, ConfigErrors)) as info:
        load_workstation(path, SimClock())
    return str(info.value)


def scenario_error(tmp_path, name: str, entities: str) -> str:
    loaded = load_workstation(ws_with(tmp_path, "stop"), SimClock())
    path = write(tmp_path, "s.yaml", SCENARIO.replace("NAME", name).replace("ENTITIES", entities))
    with pytest.raises(ConfigError) as info:
        load_scenario(path, loaded.registry, loaded.known_events(), loaded.charts)
    return str(info.value)


def test_a_guard_on_an_intent_speech_cannot_produce_is_refused(tmp_path):
    msg = error_of(ws_with(tmp_path, "pick_plase"))
    assert "main.yaml:6" in msg and "unknown intent 'pick_plase'" in msg
    assert "did you mean 'pick_place'" in msg


def test_a_guard_on_a_declared_intent_loads(tmp_path):
    loaded = load_workstation(ws_with(tmp_path, "pick_place"), SimClock())
    assert loaded.registry.intents["pick_place"].command
    assert not loaded.registry.intents["yes"].command


def test_put_back_is_the_cube_logics_command(tmp_path):
    """The speech domain does not say "put everything back" (yet); the cube logic, which
    carries it out, declares it, so a guard on it loads only where the cube logic is."""
    assert "unknown intent 'put_back'" in error_of(ws_with(tmp_path, "put_back"))
    text = WS.replace("plugins:\n", f"plugins:\n  - use: cubes\n    config: {{scene: {CUBES}}}\n")
    loaded = load_workstation(ws_with(tmp_path, "put_back", text), SimClock())
    assert loaded.registry.intents["put_back"].command
    assert loaded.registry.owners["intent:put_back"] == "cubes"
    # the cube logic alone says nothing of what is said: names go unchecked, and check says so
    alone = (f"workstation: test\nplugins:\n  - use: cubes\n    config: {{scene: {CUBES}}}\n"
             "charts: [main.yaml]\n")
    loaded = load_workstation(ws_with(tmp_path, "stop", alone), SimClock())
    assert any("intent names are not checked" in n for n in loaded.notes)


def test_a_scenario_step_with_an_intent_speech_cannot_produce_is_refused(tmp_path):
    msg = scenario_error(tmp_path, "move_spot_to_spot", "{source: {position: spot}}")
    assert "s.yaml:3" in msg and "unknown intent 'move_spot_to_spot'" in msg


def test_a_scenario_step_with_an_entity_the_intent_lacks_is_refused(tmp_path):
    msg = scenario_error(tmp_path, "pick_place_spots", "{sorce: {position: spot}}")
    assert "s.yaml:3" in msg and "carries no entity 'sorce'" in msg and "'source'" in msg
    msg = scenario_error(tmp_path, "yes", "{source: {letter: A}}")
    assert "intent 'yes' carries no entity 'source'" in msg


def test_every_shipped_scenario_on_ws1_names_only_intents_speech_produces():
    loaded = load_workstation(REPO / "workstations/ws1.yaml", SimClock())
    assert "put_back" in loaded.registry.intents
    for path in sorted((REPO / "scenarios").glob("*.yaml")):
        if path.name == "speech_command.yaml":      # audio, for a workstation with speech
            continue
        load_scenario(path, loaded.registry, loaded.known_events(), loaded.charts)


def test_a_plugin_reading_a_key_nobody_provides_is_named(tmp_path):
    text = WS.replace("plugins:\n", "plugins:\n  - use: interaction\n")
    msg = error_of(ws_with(tmp_path, "stop", text))
    assert "plugin 'interaction' reads blackboard key 'session_body', which nobody provides" in msg
    text = text + "blackboard:\n  session_body: -1\n"
    loaded = load_workstation(ws_with(tmp_path, "stop", text), SimClock())
    assert any("'gesture_paused'" in n for n in loaded.notes)

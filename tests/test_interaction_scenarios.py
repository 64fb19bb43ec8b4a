"""The interaction of issue 4, end to end: each shipped scenario runs ws1 from perception
messages to cubes moving in MuJoCo, and every expectation in it holds."""

from __future__ import annotations

import pytest

pytest.importorskip("mujoco")

from helpers import REPO  # noqa: E402
from rosa.engine.clock import SimClock  # noqa: E402
from rosa.engine.loop import Engine  # noqa: E402
from rosa.engine.scenario import load_scenario, run_scenario, scenario_overrides  # noqa: E402
from rosa.engine.trace import Recorder  # noqa: E402
from rosa.engine.workstation import load_workstation  # noqa: E402

SCENARIOS = ["s1_known_user_voice", "s2_new_user_tutorial", "s3_place_here",
             "s4_pyramid_voice_and_pointing", "s5_ambiguous_repair", "s6_refused_then_corrected",
             "s7_look_away", "s8_two_people"]


def run(name):
    path = REPO / f"scenarios/{name}.yaml"
    loaded = load_workstation(REPO / "workstations/ws1.yaml", SimClock(), overrides=scenario_overrides(path))
    rec = Recorder()
    loaded.runtime.trace.listen(rec)
    outcomes = run_scenario(Engine(loaded), load_scenario(path, loaded.registry, loaded.known_events()))
    return outcomes, rec


@pytest.mark.parametrize("name", SCENARIOS)
def test_scenario_meets_every_expectation(name):
    outcomes, _ = run(name)
    assert outcomes and all(o.ok for o in outcomes), [o.message for o in outcomes if not o.ok]


def test_two_people_the_other_persons_commands_are_ignored_and_logged():
    _, rec = run("s8_two_people")
    logs = [e.data["text"] for e in rec.of("log")]
    assert any("ignored 'give me the black t' from body 2" in t for t in logs)
    assert any("selection by body 2 ignored" in t for t in logs)


def test_ambiguity_is_asked_not_refused():
    _, rec = run("s5_ambiguous_repair")
    said = [e.data["message"].text for e in rec.of("message", "say")]
    assert "Which cube — the black A or the white A?" in said
    assert not any("didn't understand" in s for s in said)

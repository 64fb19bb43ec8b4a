"""The three study tasks of paper section 6, end to end in MuJoCo through the shipped ws1.

Each scenario sends CubeActions to the cube logic, the simulated UR5e carries them out, and
the scenario ends 2 s after the arm is idle with every cube measured in physics within 5 mm
of where it should be.  That each task's scenario meets its expectations is checked with
every other scenario's, in tests/test_interaction_scenarios.py.
"""

from __future__ import annotations

import pytest

pytest.importorskip("mujoco")

from helpers import REPO  # noqa: E402


@pytest.mark.slow
def test_pyramid_stands_and_every_cube_is_within_5_mm():
    from rosa.engine.clock import SimClock
    from rosa.engine.loop import Engine
    from rosa.engine.scenario import load_scenario, run_scenario, scenario_overrides
    from rosa.engine.workstation import load_workstation

    path = REPO / "scenarios/task3_pyramid.yaml"
    loaded = load_workstation(REPO / "workstations/ws1.yaml", SimClock(), overrides=scenario_overrides(path))
    engine = Engine(loaded)
    scenario = load_scenario(path, loaded.registry,
                             loaded.known_events())
    outcomes = run_scenario(engine, scenario)
    assert all(o.ok for o in outcomes), [o.message for o in outcomes]
    robot = loaded.host.plugins["robot"]
    top = robot.backend.measured_cubes()[robot.scene.find("T", "black")]
    assert top[2] > 0.11                      # level 3: its centre is 12.5 cm up, still there
    errors = {k: robot.error_mm(k) for k in robot.expected}
    assert max(e for e in errors.values() if e is not None) < 5


@pytest.mark.slow
def test_snapshot_action_renders_the_simulated_table(tmp_path):
    import cv2
    from helpers import engine_for, step, write

    write(tmp_path, "c.yaml", """
        statechart: c
        initial: a
        states:
          a:
            on:
              robot_state:
                target: b
                actions: [{snapshot: {path: table.png, camera: table_top}}]
          b: {}
        """)
    ws = write(tmp_path, "ws.yaml", f"""
        workstation: t
        plugins:
          - use: robot
            config: {{backend: mujoco, scene: {REPO}/scenes/ws1_table.yaml}}
        charts: [c.yaml]
        """)
    engine, rec, clock = engine_for(ws)
    step(engine, clock, 0.2)
    image = cv2.imread(str(tmp_path / "table.png"))
    assert image is not None and image.std() > 10          # a real picture, not a blank one

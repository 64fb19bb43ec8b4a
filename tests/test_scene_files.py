"""Scene files: a layout no table could hold is refused with its reason, file and line; cubes
of the same letter and colour are allowed, each with its id."""

from __future__ import annotations

import pytest
from helpers import REPO, write
from rosa.engine.clock import SimClock
from rosa.engine.errors import ConfigError
from rosa.engine.workstation import load_workstation
from rosa.plugins.scene.scenefile import load_scene_file

HEAD = """\
scene: test table
grid: {cell: 0.025, columns: 40, rows: 24, cube: 0.05}
cubes:
  - {letter: R, color: black, position: [10, 8, 1]}
"""


def refused(tmp_path, *cubes: str) -> str:
    path = write(tmp_path, "scene.yaml", HEAD + "".join(f"  - {c}\n" for c in cubes))
    with pytest.raises(ConfigError) as info:
        load_scene_file(path)
    return str(info.value)


def test_two_cubes_in_one_place_are_refused_naming_file_line_and_the_other_cube(tmp_path):
    msg = refused(tmp_path, "{letter: O, color: white, position: [10, 8, 1]}")
    assert msg == (f"{tmp_path}/scene.yaml:5: cubes[1]: the white O is in the same place as the "
                   "black R (cubes[0], line 4), at (10, 8): two cubes cannot be in one place")


def test_a_cube_half_a_cube_beside_another_overlaps_it(tmp_path):
    msg = refused(tmp_path, "{letter: O, color: white, position: [13, 8, 1]}",
                  "{letter: B, color: white, position: [11, 9, 1]}")
    assert msg.startswith(f"{tmp_path}/scene.yaml:6: cubes[2]: the white B at (11, 9) overlaps the "
                          "black R at (10, 8) (cubes[0], line 4): 5 cm cubes on a 2.5 cm grid stand "
                          "at least 2 grid points apart")


def test_a_fractional_level_is_refused(tmp_path):
    msg = refused(tmp_path, "{letter: O, color: white, position: [10, 8, 1.5]}")
    assert msg == (f"{tmp_path}/scene.yaml:5: cubes[1]: the white O has level 1.5: a level is a "
                   "whole number (1 on the table, 2 on one cube, ...)")


@pytest.mark.parametrize("position, reason", [
    ("[20, 8, 2]", "the white O at (20, 8) on level 2 floats: there is no cube under it on level 1"),
    ("[11, 8, 2]", "the white O at (11, 8) on level 2 would overhang and fall: a cube stands "
                   "directly on one cube or across two neighbours"),
    ("[10, 8, 3]", "the white O at (10, 8) on level 3 floats: there is no cube under it on level 2"),
    ("[10.5, 12, 1]", "the white O at (10.5, 12) is not on a grid point"),
    ("[0, 12, 1]", "the white O at (0, 12) is off the table"),
    ("[0, 0, 99]", "the white O has level 99: a cube in a scene stands on the table or on other "
                   "cubes, levels 1 to 5"),
    ("[20, 8, 0]", "the white O has level 0"),
])
def test_impossible_positions_are_refused_with_the_reason(tmp_path, position, reason):
    msg = refused(tmp_path, f"{{letter: O, color: white, position: {position}}}")
    assert msg.startswith(f"{tmp_path}/scene.yaml:5: cubes[1]: {reason}"), msg


def test_a_cube_written_above_the_ones_that_hold_it_up_stands(tmp_path):
    """Order in the file does not matter: the bridge is listed before its two supports."""
    path = write(tmp_path, "scene.yaml", HEAD.replace("[10, 8, 1]", "[11, 8, 2]") +
                 "  - {letter: O, color: white, position: [10, 8, 1]}\n"
                 "  - {letter: B, color: white, position: [12, 8, 1]}\n")
    scene = load_scene_file(path)
    assert [c.position[2] for c in scene.cubes] == [2, 1, 1]


def test_two_identical_cubes_load_with_their_own_ids(tmp_path):
    path = write(tmp_path, "scene.yaml", HEAD +
                 "  - {letter: O, color: black, position: [4, 6, 1]}\n"
                 "  - {letter: O, color: black, position: [12, 6, 1]}\n")
    scene = load_scene_file(path)
    assert [(c.id, c.letter, c.color, c.position) for c in scene.cubes][1:] == [
        (2, "O", "black", (4, 6, 1)), (3, "O", "black", (12, 6, 1))]
    assert scene.find("O", "black", 2) == 3
    with pytest.raises(ValueError, match="the scene has 2 black O: say which"):
        scene.find("O", "black")


def test_a_workstation_with_an_impossible_scene_does_not_load_and_says_why(tmp_path):
    scene = write(tmp_path, "scene.yaml", HEAD + "  - {letter: O, color: white, position: [10, 8, 1]}\n")
    ws = write(tmp_path, "ws.yaml", f"""
        workstation: t
        plugins:
          - use: cubes
            config: {{scene: {scene}}}
        charts: [{REPO}/behaviours/active_session.yaml]
        """)
    with pytest.raises(ConfigError) as info:
        load_workstation(ws, SimClock())
    assert f"{scene}:5: cubes[1]: the white O is in the same place as the black R" in str(info.value)


def test_the_shipped_scenes_load():
    for path in sorted((REPO / "scenes").glob("*.yaml")):
        assert load_scene_file(path).cubes, path

"""Every rule of the cube logic (paper 5.3.3) and every refusal, with the sentence a user hears."""

from __future__ import annotations

import pytest
from rosa.engine.messages import IN_GRIPPER, WITH_USER, CubeAction, CubeMessage
from rosa.plugins.cubes.logic import Refused, apply_plan, plan, put_everything_back
from rosa.plugins.cubes.scene import CubeScene
from rosa.plugins.scene.grid import Grid

GRID = Grid(cell=0.025, columns=40, rows=24, cube=0.05)


def scene(*cubes):
    return CubeScene.from_cubes(GRID, [CubeMessage(letter=ch, color=c, position=p) for ch, c, p in cubes])


def cube(letter=None, color=None, position=None):
    return CubeMessage(letter=letter, color=color, position=position)


def key(s, letter, color):
    """The id of the one cube with ``letter`` and ``color`` in scene ``s``."""
    return s.find(CubeMessage(letter=letter, color=color))


def act(src, dst):
    return CubeAction(source=src, destination=dst)


def refusal(s, action):
    with pytest.raises(Refused) as info:
        plan(s, action)
    return info.value.refusal


TWO_AS = (("A", "black", (4, 8, 1)), ("A", "white", (6, 2, 1)), ("B", "black", (10, 8, 1)))


# -- resolving the source -----------------------------------------------------------

def test_letter_and_colour_pick_the_one_cube():
    p = plan(scene(*TWO_AS), act(cube("A", "white"), cube(position=(20, 10, 1))))
    assert [a.mode for a in p.actions] == ["pick", "place"]
    assert p.actions[0].position == (6, 2, 1)
    assert p.actions[1].cube == CubeMessage(letter="A", color="white", position=(20, 10, 1), id=2)


def test_ambiguous_source_names_the_candidates():
    r = refusal(scene(*TWO_AS), act(cube("A"), cube(position=(20, 10, 1))))
    assert r.kind == "ambiguous"
    assert r.reason == "There are 2 cubes A: black at (4, 8) and white at (6, 2)."
    assert r.candidates == (1, 2)                       # the cubes' ids, from the scene's order


def test_no_such_cube():
    r = refusal(scene(*TWO_AS), act(cube("Z", "white"), cube(position=(20, 10, 1))))
    assert (r.kind, r.reason) == ("no_match", "There is no white cube Z.")


def test_position_alone_picks_the_cube_there_even_pointing_at_its_edge():
    p = plan(scene(*TWO_AS), act(cube(position=(11, 9, 0)), cube(position=(20, 10, 1))))
    assert p.moves[0][0] == 3


def test_contradictory_position_and_letter():
    r = refusal(scene(*TWO_AS), act(cube("C", position=(10, 8, 1)), cube(position=(20, 10, 1))))
    assert r.kind == "contradictory"
    assert r.reason == "The cube at (10, 8) is the black B, not a cube C."


def test_nothing_at_the_position():
    r = refusal(scene(*TWO_AS), act(cube(position=(30, 20, 1)), cube(position=(20, 10, 1))))
    assert (r.kind, r.reason) == ("no_match", "There is no cube at (30, 20).")


def test_unfilled_spot_and_missing_parts_are_questions():
    s = scene(*TWO_AS)
    assert refusal(s, act(cube(position="spot"), cube(position=(20, 10, 1)))).kind == "unresolved_spot"
    assert refusal(s, act(cube("B"), cube(position="spot"))).reason == \
        "Please point at where I should put it."
    assert refusal(s, act(cube("B"), cube())).reason == "Where should I put it?"
    assert refusal(s, act(cube(), cube(position=(20, 10, 1)))).reason == "Which cube do you mean?"


# -- simple and complex actions -------------------------------------------------------

def test_simple_actions_pick_place_give_take():
    s = scene(("A", "black", (4, 8, 1)))
    p = plan(s, act(cube("A"), cube(position=IN_GRIPPER)))
    assert [a.mode for a in p.actions] == ["pick"]
    apply_plan(s, p)
    assert s.in_gripper() == key(s, "A", "black")
    p = plan(s, act(cube(position=IN_GRIPPER), cube(position=(12, 12, 1))))
    assert [(a.mode, a.position) for a in p.actions] == [("place", (12, 12, 1))]
    apply_plan(s, p)
    p = plan(s, act(cube("A"), cube(position=WITH_USER)))
    assert [a.mode for a in p.actions] == ["pick", "give"]           # pick-give
    apply_plan(s, p)
    assert s.with_user() == [key(s, "A", "black")]
    p = plan(s, act(cube(position=WITH_USER), cube(position=(20, 10, 0))))
    assert [a.mode for a in p.actions] == ["take", "place"]          # take-place
    assert p.actions[1].position == (20, 10, 1)                      # level 0 -> resting level
    s.move(key(s, "A", "black"), WITH_USER)
    p = plan(s, act(cube(position=WITH_USER), cube(position=IN_GRIPPER)))
    assert [a.mode for a in p.actions] == ["take"]


def test_take_give_is_a_no_op():
    s = scene(("A", "black", WITH_USER))
    r = refusal(s, act(cube(position=WITH_USER), cube(position=WITH_USER)))
    assert r.kind == "no_op"


def test_gripper_holds_one_cube():
    s = scene(("A", "black", IN_GRIPPER), ("B", "black", (10, 8, 1)))
    r = refusal(s, act(cube("B"), cube(position=(20, 10, 1))))
    assert (r.kind, r.reason) == ("gripper_full",
                                  "I am holding the black A; tell me where to put it first.")
    assert refusal(scene(("B", "black", (10, 8, 1))),
                   act(cube(position=IN_GRIPPER), cube(position=(2, 2, 1)))).kind == "gripper_empty"


# -- occupancy and stacking -------------------------------------------------------------

def test_target_occupied_and_partly_covered():
    s = scene(*TWO_AS)
    r = refusal(s, act(cube("A", "white"), cube(position=(10, 8, 1))))
    assert (r.kind, r.reason) == ("occupied", "The place at (10, 8) is taken by the black B.")
    r = refusal(s, act(cube("A", "white"), cube(position=(11, 8, 1))))   # overlaps B's footprint
    assert r.kind == "occupied"


def test_place_directly_on_another_cube_by_letter():
    s = scene(*TWO_AS)
    p = plan(s, act(cube("A", "white"), cube("B")))            # "on top of the B"
    assert p.actions[1].position == (10, 8, 2)
    p = plan(s, act(cube("A", "white"), cube(position=(10, 8, 0))))
    assert p.actions[1].position == (10, 8, 2)


def test_overhang_on_one_cube_is_refused_but_bridging_two_neighbours_is_allowed():
    s = scene(("A", "black", (10, 8, 1)), ("B", "black", (12, 8, 1)), ("C", "white", (30, 8, 1)))
    p = plan(s, act(cube("C"), cube(position=(11, 8, 0))))      # across A and B: the pyramid
    assert p.actions[1].position == (11, 8, 2)
    lone = scene(("A", "black", (10, 8, 1)), ("C", "white", (30, 8, 1)))
    r = refusal(lone, act(cube("C"), cube(position=(11, 8, 2))))
    assert r.kind == "unsupported"
    assert "directly on one cube or across two neighbours" in r.reason


def test_floating_and_too_high():
    s = scene(("A", "black", (10, 8, 1)), ("C", "white", (30, 8, 1)))
    assert refusal(s, act(cube("C"), cube(position=(20, 8, 2)))).kind == "floating"
    tower = scene(*[(ch, "black", (10, 8, i + 1)) for i, ch in enumerate("ABCDE")],
                  ("Z", "white", (30, 8, 1)))
    assert refusal(tower, act(cube("Z"), cube(position=(10, 8, 0)))).kind == "too_high"


def test_nothing_may_lie_on_a_picked_cube():
    s = scene(("A", "black", (10, 8, 1)), ("B", "white", (10, 8, 2)))
    r = refusal(s, act(cube("A", "black"), cube(position=(20, 8, 1))))
    assert (r.kind, r.reason) == ("covered", "The white B at (10, 8) on level 2 lies on the black A; "
                                             "I have to move it first.")
    bridged = scene(("A", "black", (10, 8, 1)), ("B", "black", (12, 8, 1)), ("C", "white", (11, 8, 2)))
    assert refusal(bridged, act(cube("B"), cube(position=(30, 8, 1)))).kind == "covered"


def test_off_the_table():
    r = refusal(scene(*TWO_AS), act(cube("B"), cube(position=(40, 8, 1))))
    assert (r.kind, r.reason) == ("off_table", "(40, 8) is not on the table.")


def test_every_refusal_has_a_kind_and_a_sentence():
    s = scene(*TWO_AS)
    for a in [act(cube("A"), cube(position=(20, 10, 1))), act(cube("Q"), cube(position=(1, 1, 1))),
              act(cube("B"), cube(position=(4, 8, 1)))]:
        r = refusal(s, a)
        assert r.kind and r.reason.endswith((".", "?"))


# -- put everything back ------------------------------------------------------------------

def test_put_everything_back_unstacks_top_first_and_restores_every_cube():
    s = scene(("A", "black", (10, 8, 1)), ("B", "black", (14, 8, 1)), ("C", "white", (18, 8, 1)))
    moves = [(("A", "black"), (20, 16, 1)), (("B", "black"), (22, 16, 1)), (("C", "white"), (21, 16, 2))]
    for kind, pos in moves:                         # build a little pyramid away from home
        apply_plan(s, plan(s, act(cube(*kind), cube(position=pos))))
    p = put_everything_back(s)
    order = [m[0] for m in p.moves]
    assert order[0] == key(s, "C", "white")         # the top cube comes down first
    apply_plan(s, p)
    assert s.cubes == s.initial


def test_put_everything_back_swaps_through_a_free_place_and_empties_the_gripper():
    s = scene(("A", "black", (10, 8, 1)), ("B", "black", (14, 8, 1)), ("C", "white", (30, 8, 1)))
    s.move(key(s, "A", "black"), (14, 8, 1))
    s.move(key(s, "B", "black"), (10, 8, 1))         # A and B swapped
    s.move(key(s, "C", "white"), IN_GRIPPER)
    p = put_everything_back(s)
    assert p.actions[0].mode == "place"               # the held cube goes home first
    apply_plan(s, p)
    assert s.cubes == s.initial


# -- two cubes of the same letter and colour (two black O, to spell ROBOT) -------------------

TWO_OS = (("O", "black", (4, 6, 1)), ("O", "black", (12, 6, 1)), ("O", "white", (22, 14, 1)))


def test_the_black_o_of_two_is_ambiguous_and_the_refusal_names_both_places():
    r = refusal(scene(*TWO_OS), act(cube("O", "black"), cube(position=WITH_USER)))
    assert r.kind == "ambiguous"
    assert r.reason == "There are 2 black cubes O: at (4, 6) and at (12, 6)."
    assert r.candidates == (1, 2)
    r = refusal(scene(*TWO_OS), act(cube("O"), cube(position=WITH_USER)))
    assert r.reason == "There are 3 cubes O: black at (4, 6), black at (12, 6) and white at (22, 14)."


def test_pointing_at_one_of_two_identical_cubes_moves_that_one():
    s = scene(*TWO_OS)
    p = plan(s, act(cube("O", "black", (12, 6, 0)), cube(position=WITH_USER)))
    assert [(a.mode, a.position, a.cube.id) for a in p.actions] == [("pick", (12, 6, 1), 2),
                                                                     ("give", None, 2)]
    apply_plan(s, p)
    assert s.cubes[1] == (4, 6, 1) and s.cubes[2] == WITH_USER
    assert [(m.id, m.position) for m in s.messages()][:2] == [(1, (4, 6, 1)), (2, WITH_USER)]
    # the other one is now the only black O on the table; the one in hand is said by where it is
    r = refusal(s, act(cube("O", "black"), cube(position=(20, 18, 1))))
    assert r.reason == "There are 2 black cubes O: at (4, 6) and with you."


def test_identical_cubes_both_with_the_user_are_interchangeable():
    s = scene(*TWO_OS)
    s.move(1, WITH_USER)
    s.move(2, WITH_USER)
    p = plan(s, act(cube("O", "black", WITH_USER), cube(position=(20, 18, 1))))
    assert [a.mode for a in p.actions] == ["take", "place"]


def test_put_everything_back_leaves_swapped_twins_where_they_are():
    s = scene(*TWO_OS)
    s.move(1, (12, 6, 1))
    s.move(2, (20, 18, 1))                    # the second stands elsewhere, the first on its home
    p = put_everything_back(s)
    assert [(a.mode, a.position) for a in p.actions] == [("pick", (20, 18, 1)), ("place", (4, 6, 1))]
    apply_plan(s, p)
    assert sorted(s.cubes.values()) == sorted(s.initial.values())

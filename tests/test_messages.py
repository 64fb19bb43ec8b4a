"""The typed bus messages: round trips, conversions, and errors that name class and field."""

from __future__ import annotations

import dataclasses
import json
import pickle
import time
from dataclasses import dataclass
from typing import Optional

import numpy as np
import pytest
from rosa.engine.errors import MessageError
from rosa.engine.messages import (
    EXPRESSIONS,
    IN_GRIPPER,
    KINECT_JOINTS,
    MESSAGE_TYPES,
    SPOT,
    UNKNOWN_IDENTITY,
    WITH_USER,
    Attention,
    Body,
    CubeAction,
    CubeMessage,
    Face,
    Intent,
    Joint,
    Message,
    ProjectorFrame,
    ProjectorItem,
    RobotAction,
    RobotState,
    Say,
    Screen,
    Selection,
    Spot,
    Utterance,
)

LANDMARKS = ((30.0, 40.0), (60.0, 40.0), (45.0, 55.0), (35.0, 70.0), (55.0, 70.0))


def one_of_each() -> list[Message]:
    """One message of every built-in type, with fields away from their defaults."""
    head = Joint("Head", (0.1, 0.5, 1.8), 0.9)
    hand = Joint("HandRight", (0.3, -0.1, 1.5))
    cube = CubeMessage("A", "white", (12.0, 12.0, 1.0))
    pick = RobotAction("pick", (12.0, 12.0, 1.0), cube, action_id=7)
    return [
        head,
        Body(3, (head, hand), left_hand="open", right_hand="finger",
             box=(10.0, 20.0, 200.0, 400.0), timestamp=1.5),
        Face((10.0, 20.0, 110.0, 140.0), LANDMARKS, 0.98, embedding=(0.1, -0.2, 0.3),
             identity=4, name="Ada", expression={"happy": 0.7, "neutral": 0.3}, timestamp=2.0),
        Attention(3, 0.8, True, 5.0, -3.0, 1.0, 2.5, -1.5, timestamp=2.1),
        Utterance("give me the white cube", 0.93, final=False, speaker=4, start=1.0, end=2.5),
        Intent("pick_give", {"letter": "A", "color": "white", "n": 2, "cells": [[1, 2], [3, 4]],
                             "nested": {"ok": True, "none": None}},
               0.88, text="give me cube A", speaker=4, timestamp=3.0),
        Spot((0.25, 0.30, 0.0), (10, 12), dwell=0.4, body_id=3, timestamp=3.1),
        Selection((10, 12), body_id=3, timestamp=3.2),
        cube,
        CubeAction(CubeMessage(position=SPOT), CubeMessage(position=WITH_USER)),
        pick,
        RobotState("busy", (RobotAction("give"),), current=pick, message="picking A",
                   timestamp=4.0),
        Say("Hello Ada", voice="de", rate=1.2, pitch=0.9, pause=0.5),
        Screen("Welcome", ("mic", "hand"), user="Ada", transcript="give me"),
        ProjectorItem("dwell_frame", cell=(10, 12), progress=0.5, color="white"),
        ProjectorFrame((ProjectorItem("pointer", point=(0.25, 0.3)),
                        ProjectorItem("cube_highlight", cell=(12, 12))), timestamp=4.1),
    ]


BUILT_IN = {"Joint", "Body", "Face", "Attention", "Utterance", "Intent", "Spot", "Selection",
            "CubeMessage", "CubeAction", "RobotAction", "RobotState", "Say", "Screen",
            "ProjectorItem", "ProjectorFrame"}


# --- round trips ------------------------------------------------------------------------------

def test_one_of_each_covers_every_built_in_type():
    assert {type(m).__name__ for m in one_of_each()} == BUILT_IN
    assert BUILT_IN <= MESSAGE_TYPES.keys()
    assert all(MESSAGE_TYPES[name].__name__ == name for name in BUILT_IN)


@pytest.mark.parametrize("message", one_of_each(), ids=lambda m: type(m).__name__)
def test_json_round_trip_gives_an_equal_message(message):
    text = message.to_json()
    assert Message.from_json(text) == message
    assert type(message).from_json(text) == message
    assert Message.from_dict(message.to_dict()) == message
    assert json.loads(text)["type"] == type(message).__name__
    assert json.loads(json.dumps(message.to_dict())) == message.to_dict()  # JSON-able
    assert pickle.loads(pickle.dumps(message)) == message
    hash(message)


def test_nested_messages_serialise_as_dicts_with_their_type():
    data = one_of_each()[1].to_dict()
    assert data["joints"][0] == {"type": "Joint", "name": "Head", "position": [0.1, 0.5, 1.8],
                                 "confidence": 0.9}
    assert data["box"] == [10.0, 20.0, 200.0, 400.0]


def test_subclass_from_dict_needs_no_type_but_checks_one_given():
    assert Utterance.from_dict({"text": "hi"}) == Utterance("hi")
    assert Utterance.from_dict({"type": "Utterance", "text": "hi"}) == Utterance("hi")
    with pytest.raises(MessageError, match=r"^Utterance\.type: expected 'Utterance', got 'Say'$"):
        Utterance.from_dict({"type": "Say", "text": "hi"})


# --- conversions ------------------------------------------------------------------------------

def test_lists_become_tuples_and_ints_floats():
    joint = Joint("Head", [0, 1, 2])
    assert joint.position == (0.0, 1.0, 2.0) and type(joint.position) is tuple
    assert all(type(x) is float for x in joint.position)
    body = Body(1, [joint])
    assert body.joints == (joint,) and body.joint("Head") is joint and body.joint("Neck") is None
    face = Face([0, 0, 10, 10], [[1, 2]] * 5, expression={"happy": 1})
    assert face.landmarks == ((1.0, 2.0),) * 5 and face.expression == {"happy": 1.0}
    assert Screen(icons=["mic"]).icons == ("mic",)
    assert Intent("x", {"cells": [[1, 2]]}).entities == {"cells": ((1, 2),)}
    assert CubeMessage(position=[0, 0, -1]).position == IN_GRIPPER


def test_numpy_values_are_taken_as_plain_python():
    face = Face(np.array([0, 0, 10, 10]), np.zeros((5, 2)), score=np.float32(0.5),
                embedding=np.arange(16, dtype=np.float32), identity=np.int64(2))
    assert type(face.box[0]) is float and type(face.identity) is int
    assert len(face.embedding) == 16 and Message.from_json(face.to_json()) == face


def test_messages_and_their_mappings_are_frozen():
    face = Face((0, 0, 1, 1), LANDMARKS, expression={"sad": 0.2})
    with pytest.raises(dataclasses.FrozenInstanceError):
        face.score = 0.5  # type: ignore[misc]
    with pytest.raises(TypeError):
        face.expression["happy"] = 1.0  # type: ignore[index]
    assert dataclasses.replace(face, score=0.5).score == 0.5
    with pytest.raises(MessageError, match=r"^Face\.score: "):
        dataclasses.replace(face, score=5)


def test_optional_annotations_and_new_types_register_themselves():
    @dataclass(frozen=True, slots=True)
    class ProbeForTests(Message):
        label: Optional[str] = None  # noqa: UP045 - the typing spelling works too
        values: tuple[int, ...] = ()

    try:
        assert MESSAGE_TYPES["ProbeForTests"] is ProbeForTests
        probe = Message.from_json('{"type": "ProbeForTests", "label": null, "values": [1, 2]}')
        assert probe == ProbeForTests(None, (1, 2))
        with pytest.raises(MessageError, match=r"^ProbeForTests\.values\[1\]: expected an "):
            ProbeForTests(values=[1, 2.5])
        with pytest.raises(TypeError, match="already defined"):
            type("Face", (Message,), {})
    finally:
        del MESSAGE_TYPES["ProbeForTests"]


# --- errors -----------------------------------------------------------------------------------

ERRORS = [
    (lambda: Attention(1, 1.5, True), "Attention.score: expected a number from 0 to 1, got 1.5"),
    (lambda: CubeMessage(color="red"), ("CubeMessage.color: expected one of 'black', 'white', "
                                        "got 'red'")),
    (lambda: Utterance.from_dict({"txt": "hi"}), "Utterance: unknown field 'txt'"),
    (lambda: Face((0, 0, 1), LANDMARKS), "Face.box: expected 4 numbers, got 3"),
    (lambda: CubeMessage(letter="a"), ("CubeMessage.letter: expected an uppercase letter A-Z, "
                                       "got 'a'")),
    (lambda: CubeMessage(letter="AB"), ("CubeMessage.letter: expected an uppercase letter A-Z, "
                                        "got 'AB'")),
    (lambda: Utterance(5), "Utterance.text: expected a string, got 5"),
    (lambda: Utterance("hi", speaker=True), "Utterance.speaker: expected an integer, got True"),
    (lambda: Utterance("hi", confidence=True),
     "Utterance.confidence: expected a number from 0 to 1, got True"),
    (lambda: Utterance("hi", final=1), "Utterance.final: expected True or False, got 1"),
    (lambda: Body(-1, ()), "Body.body_id: expected an integer of at least 0, got -1"),
    (lambda: RobotAction("pick"), ("RobotAction.position: expected a grid position for mode "
                                   "'pick', got None")),
    (lambda: RobotAction("place", cube=CubeMessage("A")),
     "RobotAction.position: expected a grid position for mode 'place', got None"),
    (lambda: RobotAction("jump"), ("RobotAction.mode: expected one of 'pick', 'take', 'place', "
                                   "'give', 'abort', 'home', 'sleep', 'toggle_gripper', 'greet', "
                                   "got 'jump'")),
    (lambda: Message.from_json("{bad"), ("Message: malformed JSON (Expecting property name "
                                         "enclosed in double quotes: line 1 column 2 (char 1))")),
    (lambda: Message.from_json("[1]"), "Message: expected a mapping of fields, got [1]"),
    (lambda: Message.from_dict({"text": "hi"}), "Message: missing field 'type'"),
    (lambda: Message.from_dict({"type": "Nope"}),
     "Message.type: expected a known message type, got 'Nope'"),
    (lambda: Utterance.from_dict({}), "Utterance: missing field 'text'"),
    (lambda: Utterance.from_dict({"text": None}), "Utterance.text: expected a string, got None"),
    (lambda: Joint("head", (0, 0, 0)),
     "Joint.name: expected a Kinect v2 joint name (see KINECT_JOINTS), got 'head'"),
    (lambda: Body.from_dict({"body_id": 1, "joints": [{"name": "Head", "position": [0, 0, 1]},
                                                      {"name": "Hed", "position": [0, 0, 1]}]}),
     "Body.joints[1].name: expected a Kinect v2 joint name (see KINECT_JOINTS), got 'Hed'"),
    (lambda: Body.from_dict({"body_id": 1, "joints": [{"nme": "Head"}]}),
     "Body.joints[0]: unknown field 'nme'"),
    (lambda: Body(1, (Joint("Head", (0, 0, 1)),) * 2),
     "Body.joints[1]: expected each joint once, got 'Head' again"),
    (lambda: Body(1, [{"name": "Head"}]), "Body.joints[0]: expected a Joint, got {'name': 'Head'}"),
    (lambda: Face((10, 0, 5, 5), LANDMARKS), ("Face.box: expected x1 <= x2 and y1 <= y2 in "
                                              "(x1, y1, x2, y2), got (10.0, 0.0, 5.0, 5.0)")),
    (lambda: Face((0, 0, 1, 1), LANDMARKS[:4]), ("Face.landmarks: expected 5 lists of 2 numbers, "
                                                 "got 4")),
    (lambda: Face((0, 0, 1, 1), LANDMARKS[:4] + ((1.0, "x"),)),
     "Face.landmarks[4][1]: expected a number, got 'x'"),
    (lambda: Face((0, 0, 1, 1), LANDMARKS, expression={"joy": 0.5}),
     "Face.expression: expected keys among " + ", ".join(EXPRESSIONS) + ", got 'joy'"),
    (lambda: Face((0, 0, 1, 1), LANDMARKS, expression={"happy": 2}),
     "Face.expression['happy']: expected a number from 0 to 1, got 2"),
    (lambda: Face((0, 0, 1, 1), LANDMARKS, identity=-2),
     "Face.identity: expected an integer of at least -1, got -2"),
    (lambda: Spot((0, 0, float("nan")), (1, 1)), "Spot.point[2]: expected a finite number, got nan"),
    (lambda: Spot((0, 0, 0), (1.5, 1)), "Spot.cell[0]: expected an integer, got 1.5"),
    (lambda: Intent(""), "Intent.name: expected a non-empty string, got ''"),
    (lambda: Intent("x", {"when": object}), ("Intent.entities['when']: expected a JSON value "
                                             "(a string, number, boolean, None, list or mapping), "
                                             "got <class 'object'>")),
    (lambda: Intent("x", {1: "a"}), "Intent.entities: expected names (strings) as keys, got 1"),
    (lambda: CubeMessage(position=[1, 2]), ("CubeMessage.position: expected 3 numbers or 'spot', "
                                            "got [1, 2]")),
    (lambda: CubeMessage(position="here"), ("CubeMessage.position: expected 3 numbers or 'spot', "
                                            "got 'here'")),
    (lambda: CubeAction(CubeMessage(), None), ("CubeAction.destination: expected a CubeMessage, "
                                               "got None")),
    (lambda: CubeAction.from_dict({"source": {}, "destination": {"letter": "z"}}),
     "CubeAction.destination.letter: expected an uppercase letter A-Z, got 'z'"),
    (lambda: RobotState("idle"), ("RobotState.state: expected one of 'ready', 'busy', 'error', "
                                  "got 'idle'")),
    (lambda: RobotState.from_dict({"state": "busy", "queue": [{"mode": "pick"}]}),
     "RobotState.queue[0].position: expected a grid position for mode 'pick', got None"),
    (lambda: Say(""), "Say.text: expected a non-empty string, got ''"),
    (lambda: Say("hi", rate=5), "Say.rate: expected a number from 0.25 to 4, got 5"),
    (lambda: Say("hi", pause=-1), "Say.pause: expected a number of at least 0, got -1"),
    (lambda: Screen(icons="mic"), "Screen.icons: expected a list of strings, got 'mic'"),
    (lambda: ProjectorItem("pointer"), ("ProjectorItem.point: expected a point (x, y) for a "
                                        "pointer, got None")),
    (lambda: ProjectorItem("cell_frame"), ("ProjectorItem.cell: expected a grid cell (x, y) for a "
                                           "cell_frame, got None")),
]


@pytest.mark.parametrize("build, expected", ERRORS, ids=[e for _, e in ERRORS])
def test_errors_name_the_class_and_the_field_in_one_sentence(build, expected):
    with pytest.raises(MessageError) as info:
        build()
    assert str(info.value) == expected
    assert isinstance(info.value, ValueError)


def test_errors_keep_their_parts():
    with pytest.raises(MessageError) as info:
        Attention(1, 1.5, True)
    err = info.value
    assert (err.type_name, err.field, err.detail) == (
        "Attention", "score", "expected a number from 0 to 1, got 1.5")


# --- constants and helpers --------------------------------------------------------------------

def test_constants():
    assert len(KINECT_JOINTS) == len(set(KINECT_JOINTS)) == 25
    assert KINECT_JOINTS[:4] == ("SpineBase", "SpineMid", "Neck", "Head")
    assert KINECT_JOINTS[-1] == "ThumbRight" and "SpineShoulder" in KINECT_JOINTS
    assert IN_GRIPPER == (0.0, 0.0, -1.0) and WITH_USER == (0.0, 0.0, 99.0) and SPOT == "spot"
    assert UNKNOWN_IDENTITY == -1 == Face((0, 0, 1, 1), LANDMARKS).identity
    assert all(Joint(name, (0, 0, 0)).name == name for name in KINECT_JOINTS)


def test_cube_message_properties():
    assert CubeMessage().is_empty and not CubeMessage("A").is_empty
    assert CubeMessage(position=IN_GRIPPER).in_gripper
    assert CubeMessage(position=[0, 0, 99]).with_user
    assert CubeMessage(position="spot").at_spot
    placed = CubeMessage(position=(12, 12, 1))
    assert not (placed.in_gripper or placed.with_user or placed.at_spot)
    assert RobotAction("take").position is None  # take and give go to the user's hand


def test_building_a_small_message_is_cheap():
    n = 5000
    start = time.perf_counter()
    for _ in range(n):
        Utterance("hello", 0.9, True, 1, 0.0, 1.0)
    per_message = (time.perf_counter() - start) / n
    assert per_message < 50e-6  # a few microseconds on a workstation; generous for slow CI

"""The rtde backend against a fake UR controller: register writes, handshake, errors.

The fake records every register write, the PC's and its own, in order, and answers like
``rosa_modes.script``: busy on a new sequence number, done one poll later.  The recorded logs
are compared with ``tests/fixtures/rtde_*.json`` (reviewed by hand; ``ROSA_REGEN=1`` rewrites
them).  No test needs ur-rtde or an arm.
"""

from __future__ import annotations

import json
import math
import os
import re
import sys
import types
from pathlib import Path
from typing import Any

import pytest
from rosa.engine.messages import RobotAction
from rosa.plugins.robot import rtde
from rosa.plugins.robot.rtde import RtdeBackend, RtdeError
from rosa.plugins.scene.grid import Grid, Pose2D
from rosa.plugins.scene.scenefile import SceneFile

REPO = Path(__file__).resolve().parent.parent
FIXTURES = Path(__file__).resolve().parent / "fixtures"
SCENE = SceneFile("ws1 table", "<test>", Grid(columns=40, rows=24), Pose2D(0.50, 0.72, -90), ())
HOST = "192.168.0.10"


class FakeController:
    """Both ur-rtde interfaces at once (``io`` and ``receive``) over one set of registers."""

    def __init__(self, *, errors: dict[str, int] | None = None, busy_polls: int = 1,
                 done_seq: int = 0):
        self.log: list[list[Any]] = []
        self.inputs: dict[str, float] = {}
        self.out = {rtde.OUT_STATE: 0, rtde.OUT_DONE_SEQ: done_seq, rtde.OUT_ERROR: 0}
        self.errors = errors or {}
        self.busy_polls = busy_polls
        self.running: list[int] | None = None        # [seq, polls left]
        self.runtime = rtde.PLAYING
        self.protective = self.emergency = False
        self.disconnected = 0

    # -- rtde_io.RTDEIOInterface ------------------------------------------------------------
    def setInputDoubleRegister(self, register: int, value: float) -> bool:
        self.log.append(["pc", f"input_double_register_{register}", round(value, 9)])
        self.inputs[f"d{register}"] = value
        return True

    def setInputIntRegister(self, register: int, value: int) -> bool:
        self.log.append(["pc", f"input_int_register_{register}", value])
        self.inputs[f"i{register}"] = value
        mode = self.inputs.get(f"i{rtde.IN_MODE}")
        if register == rtde.IN_MODE and value == rtde.MODES["abort"]:
            self.running = None                       # stopl: the motion ends at once
            self._write(rtde.OUT_STATE, 0)
        elif register == rtde.IN_SEQ:
            if mode == rtde.MODES["abort"]:
                self._report(value, 0)
            else:
                self._write(rtde.OUT_STATE, 1)
                self.running = [value, self.busy_polls]
        return True

    # -- rtde_receive.RTDEReceiveInterface ---------------------------------------------------
    def getOutputIntRegister(self, register: int) -> int:
        if register == rtde.OUT_DONE_SEQ and self.running is not None:
            if self.running[1] <= 0:
                name = next(k for k, v in rtde.MODES.items() if v == self.inputs[f"i{rtde.IN_MODE}"])
                seq, self.running = self.running[0], None
                self._report(seq, self.errors.get(name, 0))
            else:
                self.running[1] -= 1
        return self.out[register]

    def getRuntimeState(self) -> int:
        return self.runtime

    def isProtectiveStopped(self) -> bool:
        return self.protective

    def isEmergencyStopped(self) -> bool:
        return self.emergency

    def disconnect(self) -> None:
        self.disconnected += 1

    # -- the robot program's side ------------------------------------------------------------
    def _write(self, register: int, value: int) -> None:
        self.log.append(["robot", f"output_int_register_{register}", value])
        self.out[register] = value

    def _report(self, seq: int, err: int) -> None:
        self._write(rtde.OUT_ERROR, err)
        self._write(rtde.OUT_DONE_SEQ, seq)
        self._write(rtde.OUT_STATE, 0)


def backend(fake: FakeController) -> RtdeBackend:
    b = RtdeBackend(SCENE, HOST, io=fake, receive=fake)
    b.start()
    return b


def run(b: RtdeBackend, fake: FakeController, action: RobotAction, now: float) -> float:
    """Begin ``action`` and step it to the end, logging each step; returns the time after."""
    b.begin(action, now)
    for _ in range(10):
        now += 0.1
        p = b.step(now)
        fake.log.append(["error", p.error] if p.error else ["done" if p.done else "step", p.detail])
        if p.done or p.error:
            return now
    raise AssertionError(f"{action.mode} did not finish")


def scenario(name: str) -> list[list[Any]]:
    fake = FakeController()
    b, now = backend(fake), 0.0
    if name == "pick_place":
        now = run(b, fake, RobotAction(mode="pick", position=(18, 8, 1)), now)
        run(b, fake, RobotAction(mode="place", position=(12, 14, 2)), now)
    elif name == "abort":
        fake.busy_polls = 5
        b.begin(RobotAction(mode="pick", position=(18, 8, 1)), now)
        fake.log.append(["step", b.step(now + 0.1).detail])
        b.abort(now + 0.2)
        p = b.step(now + 0.3)
        fake.log.append(["done" if p.done else "step", p.detail])
    else:
        run(b, fake, RobotAction(mode=name), now)
    return fake.log


@pytest.mark.parametrize("name", ["pick_place", "give", "abort", "home", "greet"])
def test_register_log_matches_fixture(name: str) -> None:
    log = scenario(name)
    path = FIXTURES / f"rtde_{name}.json"
    if os.environ.get("ROSA_REGEN"):
        head = {"scene": "robot base (0.50, 0.72) yaw -90, safe_height 0.25, handover_height 0.10",
                "format": "[pc|robot, register, value] per write; [step|done|error, detail] per step"}
        lines = ",\n  ".join(json.dumps(entry) for entry in log)     # one entry a line, to review
        text = json.dumps(head, indent=1)[:-2] + f',\n "log": [\n  {lines}\n ]\n}}\n'
        path.write_text(text, encoding="utf-8")
    assert log == json.loads(path.read_text(encoding="utf-8"))["log"]


def test_grid_position_to_base_frame_pose() -> None:
    b = RtdeBackend(SCENE, HOST, io=FakeController(), receive=FakeController())
    # grid (18, 8, 1) -> table (0.45, 0.20, 0.025) -> base: x towards the user, y along -table x
    assert b.target(RobotAction(mode="pick", position=(18, 8, 1))) == pytest.approx(
        (0.52, -0.05, 0.025, math.pi, 0.0, 0.0))
    assert b.target(RobotAction(mode="give")) == pytest.approx((0.80, 0.0, 0.10, math.pi, 0, 0))
    assert b.target(RobotAction(mode="home")) is None


def test_tool_yaw_lines_up_with_the_grid() -> None:
    assert rtde.tool_yaw(-90) == pytest.approx(0.0)
    assert rtde.tool_yaw(30) == pytest.approx(math.radians(-30))
    assert rtde.tool_yaw(-60) == pytest.approx(math.radians(-30))   # 60° is 90° - 30°
    assert rtde.top_down(math.pi / 2) == pytest.approx((math.pi / math.sqrt(2),) * 2 + (0.0,))


def test_scene_file_path_is_loaded(tmp_path: Path) -> None:
    path = tmp_path / "scene.yaml"
    path.write_text("scene: t\nrobot_base: {x: 0.5, y: 0.72, yaw: -90}\ncubes: []\n")
    assert RtdeBackend(path, HOST).scene.robot_base == Pose2D(0.5, 0.72, -90)


def test_sequence_continues_from_the_robot_done_seq() -> None:
    fake = FakeController(done_seq=41)
    run(backend(fake), fake, RobotAction(mode="home"), 0.0)
    assert ["pc", "input_int_register_19", 42] in fake.log


def test_controller_error_code_is_a_sentence() -> None:
    fake = FakeController(errors={"pick": 2})
    b = backend(fake)
    run(b, fake, RobotAction(mode="pick", position=(18, 8, 1)), 0.0)
    assert fake.log[-1] == ["error", "the target of pick is outside the arm's safety limits"]
    assert b.step(1.0).done                              # nothing left running


def test_protective_stop_is_an_error() -> None:
    fake = FakeController(busy_polls=5)
    b = backend(fake)
    b.begin(RobotAction(mode="greet"), 0.0)
    fake.protective = True
    p = b.step(0.1)
    assert p.error is not None and "protective stop during greet" in p.error


def test_timeout_is_an_error() -> None:
    fake = FakeController(busy_polls=10**6)
    b = backend(fake)
    b.begin(RobotAction(mode="home"), 0.0)
    assert b.step(30.0).error is None
    assert b.step(61.0).error == "the robot did not finish home (command 1) within 60 s"


def test_start_refuses_a_stopped_program() -> None:
    fake = FakeController()
    fake.runtime = 4
    with pytest.raises(RtdeError, match=r"not running rosa_modes.script \(program paused\)"):
        backend(fake)


def test_stop_aborts_and_disconnects() -> None:
    fake = FakeController(busy_polls=5)
    b = backend(fake)
    b.begin(RobotAction(mode="sleep"), 0.0)
    b.stop()
    pc = [entry for entry in fake.log if entry[0] == "pc"]
    assert pc[-2:] == [["pc", "input_int_register_18", 5], ["pc", "input_int_register_19", 2]]
    assert fake.disconnected == 2                        # io and receive are the same fake
    b.abort(1.0)                                         # no longer connected: nothing to do


def test_measured_cubes_is_none() -> None:
    assert backend(FakeController()).measured_cubes() is None


def one_sentence(exc: BaseException) -> str:
    text = str(exc)
    assert "\n" not in text and exc.__cause__ is None and exc.__suppress_context__
    return text


def test_missing_ur_rtde_names_the_package(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "rtde_io", None)     # import rtde_io -> ImportError
    with pytest.raises(RtdeError) as info:
        RtdeBackend(SCENE, HOST).start()
    assert one_sentence(info.value) == ("the rtde robot backend needs the ur-rtde package: "
                                        "pip install ur-rtde")


def test_unreachable_host_is_one_sentence(monkeypatch: pytest.MonkeyPatch) -> None:
    def refuse(host: str) -> None:
        raise RuntimeError("Connection refused")
    for name, cls in (("rtde_io", "RTDEIOInterface"), ("rtde_receive", "RTDEReceiveInterface")):
        module = types.ModuleType(name)
        setattr(module, cls, refuse)
        monkeypatch.setitem(sys.modules, name, module)
    with pytest.raises(RtdeError) as info:
        RtdeBackend(SCENE, HOST).start()
    assert one_sentence(info.value).startswith(
        "cannot reach the UR controller at 192.168.0.10: Connection refused (check the cable")


# -- consistency: script, docs and Python agree on the register map -----------------------------

def script_constants() -> dict[str, int]:
    text = rtde.SCRIPT.read_text(encoding="utf-8")
    return {k: int(v) for k, v in
            re.findall(r"^\s*((?:MODE|IN|OUT|STATE|ERR)_[A-Z_]+) = (\d+)\b", text, re.M)}


def test_script_defines_and_uses_every_mode() -> None:
    consts, text = script_constants(), rtde.SCRIPT.read_text(encoding="utf-8")
    for name, value in rtde.MODES.items():
        const = f"MODE_{name.upper()}"
        assert consts.get(const) == value, const
        assert len(re.findall(rf"\b{const}\b", text)) >= 2, f"{const} is defined but never used"
    assert {k for k in consts if k.startswith("MODE_")} == {f"MODE_{m.upper()}" for m in rtde.MODES}


def test_script_registers_states_and_errors_match_python() -> None:
    consts = script_constants()
    python = {n: getattr(rtde, n) for n in ("IN_MODE", "IN_SEQ", "IN_X", "IN_Y", "IN_Z", "IN_YAW",
                                            "IN_SAFE_Z", "OUT_STATE", "OUT_DONE_SEQ", "OUT_ERROR")}
    assert {k: v for k, v in consts.items() if k[:3] in ("IN_", "OUT")} == python
    assert {k: v for k, v in consts.items() if k.startswith("STATE_")} == rtde.STATES
    assert {k: v for k, v in consts.items() if k.startswith("ERR_")} == rtde.ERROR_NAMES
    assert set(rtde.ERRORS) == set(rtde.ERROR_NAMES.values()) - {0}


def test_docs_list_every_mode_register_and_error() -> None:
    doc = (REPO / "docs" / "rtde_protocol.md").read_text(encoding="utf-8")
    assert doc.splitlines()[2].startswith("**Untested on a physical arm.**")
    for name, value in rtde.MODES.items():
        assert re.search(rf"^\| {value}\s+\| `{name}`", doc, re.M), name
    for kind, numbers in (("int", (rtde.IN_MODE, rtde.IN_SEQ)),
                          ("double", (rtde.IN_X, rtde.IN_Y, rtde.IN_Z, rtde.IN_YAW, rtde.IN_SAFE_Z))):
        for n in numbers:
            assert f"`input_{kind}_register_{n}`" in doc
    for n in (rtde.OUT_STATE, rtde.OUT_DONE_SEQ, rtde.OUT_ERROR):
        assert f"`output_int_register_{n}`" in doc
    for name, code in rtde.ERROR_NAMES.items():
        assert re.search(rf"^\| {code}\s+\| `{name}`", doc, re.M), name

"""The ``rtde`` backend: a real UR5e with an OnRobot RG6, driven through ur-rtde registers.

UNTESTED ON A PHYSICAL ARM: this backend has only been run against the fake controller in
``tests/test_rtde_backend.py``; check every pose on a real cell at low speed first.

As in the paper (5.2), the robot program ``urscript/rosa_modes.script`` runs on the controller
and a thread there watches an input register for the mode to execute.  This side only writes
registers (``rtde_io.RTDEIOInterface``) and reads them back (``rtde_receive``); the handshake
and the register map are in ``docs/rtde_protocol.md``: pose registers first, then the mode,
then the sequence number; the robot reports busy, then ``done_seq = seq`` and ready.
``rtde_control`` is not used: its constructor uploads its own script, which would replace
``rosa_modes.script``.  Grid positions become base-frame poses with the scene's grid and
robot base, the tool pointing down, its yaw aligned with the grid.
"""

from __future__ import annotations

import importlib
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rosa.engine.errors import RosaError
from rosa.engine.messages import RobotAction

from ..scene.grid import table_to_base
from ..scene.scenefile import SceneFile, load_scene_file
from .backend import HANDOVER, Progress

SCRIPT = Path(__file__).parent / "urscript" / "rosa_modes.script"

MODES: dict[str, int] = {"idle": 0, "pick": 1, "take": 2, "place": 3, "give": 4, "abort": 5,
                         "home": 6, "sleep": 7, "toggle_gripper": 8, "greet": 9}
"""The value of ``input_int_register_18`` for each mode; ``MODE_<NAME>`` in the script."""

# ur-rtde's RTDEIOInterface writes input registers 18-22 only, its RTDEReceiveInterface
# reads output registers 12-19 (lower range); the map fits inside both.
IN_MODE, IN_SEQ = 18, 19                                   # input_int_register_N
IN_X, IN_Y, IN_Z, IN_YAW, IN_SAFE_Z = 18, 19, 20, 21, 22   # input_double_register_N
OUT_STATE, OUT_DONE_SEQ, OUT_ERROR = 12, 13, 14            # output_int_register_N
STATES = {"STATE_READY": 0, "STATE_BUSY": 1}
ERRORS: dict[int, str] = {
    1: "the robot program does not know mode {mode}",
    2: "the target of {mode} is outside the arm's safety limits",
    3: "the gripper closed on nothing during {mode}",
    4: "the robot was still busy when {mode} arrived",
}
"""Robot error codes (``output_int_register_14``, ``ERR_*`` in the script) as sentences."""
ERROR_NAMES = {"ERR_NONE": 0, "ERR_UNKNOWN_MODE": 1, "ERR_UNREACHABLE": 2, "ERR_NO_CUBE": 3,
               "ERR_BUSY": 4}
PLAYING = 2                                    # ur-rtde getRuntimeState(): program running
RUNTIME = {0: "stopping", 1: "stopped", 3: "pausing", 4: "paused", 5: "resuming"}
WITH_POSE = frozenset({"pick", "place", "take", "give"})

Pose = tuple[float, float, float, float, float, float]


class RtdeError(RosaError):
    """The UR controller cannot be used: ur-rtde missing, host unreachable, program not running."""


def tool_yaw(base_yaw_deg: float) -> float:
    """Tool yaw in the base frame (radians) that lines the gripper up with the table's axes.

    A cube is square, so any multiple of 90° fits; the one nearest 0 turns the wrist least.
    """
    a = -math.radians(base_yaw_deg)
    return round((a + math.pi / 4) % (math.pi / 2) - math.pi / 4, 12)


def top_down(yaw: float) -> tuple[float, float, float]:
    """Axis-angle of the tool pointing down, turned by ``yaw``: (π, 0, 0) for yaw 0.

    The same rotation as URScript ``rpy2rotvec([pi, 0, yaw])`` (Rz(yaw)·Rx(π)).
    """
    return (math.pi * math.cos(yaw / 2), math.pi * math.sin(yaw / 2), 0.0)


@dataclass
class _Command:
    action: RobotAction
    seq: int
    started: float


class RtdeBackend:
    name = "rtde"

    def __init__(self, scene_file: SceneFile | str | Path, host: str, *, io: Any = None,
                 receive: Any = None, safe_height: float = 0.25, handover_height: float = 0.10,
                 timeout: float = 60.0):
        """``safe_height``: table metres the tool travels at between targets; ``handover_height``:
        the cube's centre above the table where the user's hand meets it; ``timeout``: seconds
        a command may take.  ``io``/``receive`` replace the ur-rtde interfaces (tests)."""
        self.scene = scene_file if isinstance(scene_file, SceneFile) else load_scene_file(scene_file)
        self.host = host
        self.safe_height = safe_height
        self.handover_height = handover_height
        self.timeout = timeout
        self.yaw = tool_yaw(self.scene.robot_base.yaw)
        self._base = self.scene.robot_base.matrix()
        self._io, self._receive = io, receive
        self._seq = 0
        self._current: _Command | None = None

    # -- connection -------------------------------------------------------------------------
    def start(self) -> None:
        if self._io is None or self._receive is None:
            try:
                rtde_io = importlib.import_module("rtde_io")
                rtde_receive = importlib.import_module("rtde_receive")
            except ImportError:
                raise RtdeError("the rtde robot backend needs the ur-rtde package: "
                                "pip install ur-rtde") from None
            try:
                self._receive = self._receive or rtde_receive.RTDEReceiveInterface(self.host)
                self._io = self._io or rtde_io.RTDEIOInterface(self.host)
            except Exception as exc:   # ur-rtde raises RuntimeError; keep any failure one sentence
                self.stop()            # the receive side may be connected already
                raise RtdeError(f"cannot reach the UR controller at {self.host}: {exc} (check the "
                                f"cable, the IP address and that remote control is on)") from None
        if self._receive.getRuntimeState() != PLAYING:
            raise RtdeError(f"the UR controller at {self.host} is not running rosa_modes.script "
                            f"(program {self._runtime()}): load {SCRIPT.name} and press play")
        if self._receive.getOutputIntRegister(OUT_STATE) == STATES["STATE_BUSY"]:
            raise RtdeError(f"the UR controller at {self.host} is still busy with an earlier "
                            f"command: wait for it or stop the program, then start again")
        self._seq = self._receive.getOutputIntRegister(OUT_DONE_SEQ)

    def stop(self) -> None:
        if self._current is not None and self._current.action.mode != "abort":
            self.abort(self._current.started)
        for device in (self._io, self._receive):
            disconnect = getattr(device, "disconnect", None)
            if disconnect is not None:
                disconnect()
        self._io = self._receive = None
        self._current = None

    # -- commands -----------------------------------------------------------------------------
    def target(self, action: RobotAction) -> Pose | None:
        """The base-frame tool pose (x, y, z, rx, ry, rz) for ``action``; None where it has none."""
        if action.mode in ("take", "give"):
            point = (*HANDOVER, self.handover_height)
        elif action.mode in ("pick", "place"):
            assert action.position is not None       # RobotAction checks this
            point = self.scene.grid.to_table(*action.position)
        else:
            return None
        x, y, z = (float(v) for v in table_to_base(self._base, point))
        return (x, y, z, *top_down(self.yaw))

    def begin(self, action: RobotAction, now: float) -> None:
        if action.mode == "abort":
            self.abort(now)
            return
        io = self._connected()
        pose = self.target(action)
        if pose is not None:
            safe_z = float(table_to_base(self._base, (0.0, 0.0, self.safe_height))[2])
            for register, value in zip((IN_X, IN_Y, IN_Z, IN_YAW, IN_SAFE_Z),
                                       (*pose[:3], self.yaw, safe_z)):
                io.setInputDoubleRegister(register, value)
        io.setInputIntRegister(IN_MODE, MODES[action.mode])
        self._send(action, now)

    def abort(self, now: float) -> None:
        if self._io is None:                                  # not connected: nothing moves
            return
        io = self._io
        io.setInputIntRegister(IN_MODE, MODES["abort"])      # the robot stops on this write
        self._send(RobotAction(mode="abort"), now)            # and acknowledges this one

    def _send(self, action: RobotAction, now: float) -> None:
        self._seq += 1
        self._connected().setInputIntRegister(IN_SEQ, self._seq)
        self._current = _Command(action, self._seq, now)

    def step(self, now: float) -> Progress:
        cmd = self._current
        if cmd is None:
            return Progress(done=True, detail="idle")
        r, mode = self._receive, cmd.action.mode
        if r.isEmergencyStopped():
            return self._fail(f"the arm was emergency-stopped during {mode}: release the button, "
                              f"power the arm on and play {SCRIPT.name} again")
        if r.isProtectiveStopped():
            return self._fail(f"the arm went into a protective stop during {mode} (a collision or a "
                              f"safety limit): unlock it on the teach pendant and play "
                              f"{SCRIPT.name} again")
        if r.getRuntimeState() != PLAYING:
            return self._fail(f"{SCRIPT.name} stopped running on the controller during {mode} "
                              f"(program {self._runtime()})")
        if r.getOutputIntRegister(OUT_DONE_SEQ) >= cmd.seq:
            code = r.getOutputIntRegister(OUT_ERROR)
            if code:
                text = ERRORS.get(code, "the robot program reported error code {code} during {mode}")
                return self._fail(text.format(mode=mode, code=code))
            self._current = None
            return Progress(done=True, detail=f"{mode} #{cmd.seq} done")
        if now - cmd.started > self.timeout:
            return self._fail(f"the robot did not finish {mode} (command {cmd.seq}) within "
                              f"{self.timeout:g} s")
        busy = r.getOutputIntRegister(OUT_STATE) == STATES["STATE_BUSY"]
        return Progress(detail=f"{mode} #{cmd.seq}: {'busy' if busy else 'sent'}")

    def measured_cubes(self) -> dict[int, tuple[float, float, float]] | None:
        return None                       # the real arm has no cube detection

    # -- helpers -----------------------------------------------------------------------------
    def _fail(self, sentence: str) -> Progress:
        self._current = None
        return Progress(error=sentence)

    def _connected(self) -> Any:
        if self._io is None:
            raise RtdeError(f"the rtde backend for {self.host} is not connected: call start() first")
        return self._io

    def _runtime(self) -> str:
        state = self._receive.getRuntimeState()
        return RUNTIME.get(state, f"state {state}")

"""What the behaviours ask the effectors to do: cube and robot actions, speech and displays.

Named as in the RoSA paper: *CubeMessage* and *CubeAction* (5.3.1, 5.3.3), *RobotAction* with
the robot program's modes and the robot's ready / busy state with its queue (5.2), and the
feedback channels: speech (*Say*), the screen, and the projector's frames on the table (5.1.3).
Cube and robot positions are in grid cells ``(x, y, z)`` with z the stack level from 1.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from .base import Message

IN_GRIPPER: tuple[float, float, float] = (0.0, 0.0, -1.0)
"""``CubeMessage.position`` of the cube in the robot's gripper (paper 5.3.1: [0, 0, -1])."""

WITH_USER: tuple[float, float, float] = (0.0, 0.0, 99.0)
"""``CubeMessage.position`` of a cube handed to the user (paper 5.3.1: [0, 0, 99])."""

SPOT = "spot"
"""``CubeMessage.position`` meaning "where the user points" (the *Spot*, resolved later)."""

RobotMode = Literal["pick", "take", "place", "give", "abort", "home", "sleep",
                    "toggle_gripper", "greet"]
"""The robot program's modes (5.2): four cube operations and five more."""

NEEDS_POSITION: frozenset[str] = frozenset({"pick", "place"})
"""The modes that need the cube's grid position; take and give go to the user's hand."""

Vec3 = tuple[float, float, float]
Cell = tuple[int, int]
_UNIT = {"range": (0.0, 1.0)}
_SPEECH = {"range": (0.25, 4.0)}


def _is_letter(text: str) -> bool:
    return len(text) == 1 and "A" <= text <= "Z"


@dataclass(frozen=True, slots=True)
class CubeMessage(Message):
    """The paper's *CubeMessage* ``{letter [A-Z], color [black/white], position [x, y, z]}``:
    a cube described by any of its attributes, None meaning "unspecified".  ``position`` is a
    grid cell with the stack level from 1, :data:`IN_GRIPPER`, :data:`WITH_USER`, or
    :data:`SPOT` (the paper writes the last one into ``letter``; here it is a position).
    ``id`` tells two cubes of the same letter and colour apart: the cube's number in the scene
    file, counting from 1 (not in the paper, whose cubes are all different)."""

    letter: str | None = field(default=None,
                                  metadata={"valid": (_is_letter, "an uppercase letter A-Z")})
    color: Literal["black", "white"] | None = None
    position: Vec3 | Literal["spot"] | None = None
    id: int | None = field(default=None, metadata={"range": (1, None)})

    @property
    def is_empty(self) -> bool:
        """Nothing is specified: any cube, anywhere."""
        return self.letter is None and self.color is None and self.position is None and self.id is None

    @property
    def in_gripper(self) -> bool:
        return self.position == IN_GRIPPER

    @property
    def with_user(self) -> bool:
        return self.position == WITH_USER

    @property
    def at_spot(self) -> bool:
        return self.position == SPOT


@dataclass(frozen=True, slots=True)
class CubeAction(Message):
    """The paper's *CubeAction*: move the cube described by ``source`` to ``destination``.
    With the gripper on one side it is one basic robot operation; otherwise two (5.3.3)."""

    source: CubeMessage
    destination: CubeMessage


@dataclass(frozen=True, slots=True)
class RobotAction(Message):
    """The paper's *RobotAction*: one mode of the robot program, the grid position it acts on
    (required by pick and place), the cube concerned if known, and an id to follow it by."""

    mode: RobotMode
    position: Vec3 | None = None
    cube: CubeMessage | None = None
    action_id: int = 0

    def _validate(self) -> None:
        if self.position is None and self.mode in NEEDS_POSITION:
            self._reject("position", f"expected a grid position for mode {self.mode!r}, got None")


@dataclass(frozen=True, slots=True)
class RobotState(Message):
    """The robot's state (5.2): ready, busy during an action, or error; the queued actions, the
    one running, and a human-readable message (the error, say)."""

    state: Literal["ready", "busy", "error"]
    queue: tuple[RobotAction, ...] = ()
    current: RobotAction | None = None
    message: str = ""
    timestamp: float = 0.0


@dataclass(frozen=True, slots=True)
class Say(Message):
    """Text for the text-to-speech: the voice (empty: the default), rate and pitch as factors
    of the normal (0.25 to 4), and a pause in seconds before speaking."""

    text: str = field(metadata={"nonempty": True})
    voice: str = ""
    rate: float = field(default=1.0, metadata=_SPEECH)
    pitch: float = field(default=1.0, metadata=_SPEECH)
    pause: float = field(default=0.0, metadata={"range": (0.0, None)})


@dataclass(frozen=True, slots=True)
class Screen(Message):
    """What the workstation's screen shows: a line of text, icon names, the user's name and
    the live transcript of what was heard."""

    text: str = ""
    icons: tuple[str, ...] = ()
    user: str = ""
    transcript: str = ""


@dataclass(frozen=True, slots=True)
class ProjectorItem(Message):
    """One thing the projector draws on the table (5.1.3): a highlighted cube (green in the
    paper), a cell frame (white), the *Spot* as a laser pointer, or the dwell frame narrowing
    with ``progress`` (Figure 5).  The pointer needs ``point`` (table metres, x and y); the
    others need a grid ``cell``."""

    kind: Literal["cube_highlight", "cell_frame", "pointer", "dwell_frame"]
    cell: Cell | None = None
    point: tuple[float, float] | None = None
    progress: float = field(default=0.0, metadata=_UNIT)
    color: str = "green"

    def _validate(self) -> None:
        if self.kind == "pointer":
            if self.point is None:
                self._reject("point", "expected a point (x, y) for a pointer, got None")
        elif self.cell is None:
            self._reject("cell", f"expected a grid cell (x, y) for a {self.kind}, got None")


@dataclass(frozen=True, slots=True)
class ProjectorFrame(Message):
    """Everything the projector shows at once; each frame replaces the one before."""

    items: tuple[ProjectorItem, ...] = ()
    timestamp: float = 0.0

"""The one interface every robot backend implements, and what it reports back.

The robot plugin owns the queue and the ready/busy states; a backend only executes one
:class:`~rosa.engine.messages.RobotAction` at a time.  The loop calls :meth:`Backend.step`
once per tick with the workstation clock's time, so a simulated robot moves on simulated
time and a scenario stays deterministic.  Positions in actions are grid positions
``(x, y, level)`` as in ``CubeMessage`` (see ``rosa.plugins.scene.grid``); a backend turns
them into its own frame with the scene file's grid and robot base.

Hand-over (``give``/``take``): the robot puts the cube down in, or picks it up from, the
hand-over zone in front of the user (``HANDOVER`` in the table frame, off the grid), which
stands in for the user's hand in simulation.

Abort (the paper's Abort mode) may come in any phase of an action: the backend stops the arm
at once and, once it is at rest, :meth:`Backend.step` reports the stop done with ``cubes``:
where every cube it can see (by id) now really is, as the cube logic names places (a grid position,
``IN_GRIPPER`` or ``WITH_USER``), so a half-done pick or place leaves no one believing the
gripper is empty while it holds a cube, or the other way round.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

from rosa.engine.messages import IN_GRIPPER, WITH_USER, RobotAction

from ..scene.grid import Grid

# Where give/take meet the user: table metres (x, y), in front of the grid's near edge.
HANDOVER = (0.50, -0.08)
TRAY_RADIUS = 0.06       # m: a cube whose centre is this near HANDOVER is in the tray

Key = int                                   # a cube id (CubeMessage.id)
Place = tuple[float, float, float]          # grid (x, y, level), IN_GRIPPER or WITH_USER


@dataclass
class Progress:
    """What one step of a backend says about the action it executes."""

    done: bool = False
    error: str | None = None          # a sentence; the action failed
    detail: str = ""                  # e.g. "descending", for the trace view
    mismatch: list[str] = field(default_factory=list)   # measured vs expected, after an action
    cubes: dict[Key, Place] = field(default_factory=dict)   # where each cube is (by id), after an abort


def place_of(grid: Grid, centre: tuple[float, float, float], held: bool) -> Place:
    """Where a measured cube is, as the cube logic names places: ``IN_GRIPPER`` if the gripper
    holds it, ``WITH_USER`` in the hand-over tray, else the nearest grid point and level."""
    if held:
        return IN_GRIPPER
    if (centre[0] - HANDOVER[0]) ** 2 + (centre[1] - HANDOVER[1]) ** 2 < TRAY_RADIUS ** 2:
        return WITH_USER
    x, y = grid.snap(centre[0], centre[1])
    return (float(x), float(y), float(grid.level_of(centre[2])))


class Backend(Protocol):
    name: str

    def start(self) -> None:
        """Open the connection or build the simulation (not in ``__init__``)."""

    def stop(self) -> None:
        """Close the connection; leave a real arm in a safe state."""

    def begin(self, action: RobotAction, now: float) -> None:
        """Start executing ``action`` at workstation time ``now``."""

    def step(self, now: float) -> Progress:
        """Advance to workstation time ``now``; report whether the action is done."""

    def abort(self, now: float) -> None:
        """Stop all motion at once (the paper's Abort mode), whatever the action was doing.

        The action is dropped; :meth:`step` reports the stop itself done once the arm is at
        rest, with ``cubes`` where the backend can see them."""

    def measured_cubes(self) -> dict[int, tuple[float, float, float]] | None:
        """Centres of the cubes the backend can see, by cube id (``CubeMessage.id``, the
        cube's number in the scene file), table metres.

        None where the backend cannot measure (a real arm without cube detection).
        """

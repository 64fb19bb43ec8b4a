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
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

from rosa.engine.messages import RobotAction

# Where give/take meet the user: table metres (x, y), in front of the grid's near edge.
HANDOVER = (0.50, -0.08)


@dataclass
class Progress:
    """What one step of a backend says about the action it executes."""

    done: bool = False
    error: str | None = None          # a sentence; the action failed
    detail: str = ""                  # e.g. "descending", for the trace view
    mismatch: list[str] = field(default_factory=list)   # measured vs expected, after an action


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
        """Stop all motion at once (the paper's Abort mode)."""

    def measured_cubes(self) -> dict[int, tuple[float, float, float]] | None:
        """Centres of the cubes the backend can see, by cube id (``CubeMessage.id``, the
        cube's number in the scene file), table metres.

        None where the backend cannot measure (a real arm without cube detection).
        """

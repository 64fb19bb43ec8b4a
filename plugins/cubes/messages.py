"""Messages the cube module adds to the bus."""

from __future__ import annotations

from dataclasses import dataclass

from rosa.engine.messages import CubeAction, CubeMessage, Message


@dataclass(frozen=True, slots=True)
class CubeRefusal(Message):
    """A CubeAction the cube logic refused: ``kind`` for behaviours, ``reason`` to say."""

    kind: str
    reason: str
    action: CubeAction | None = None
    candidates: tuple[CubeMessage, ...] = ()


@dataclass(frozen=True, slots=True)
class CubePlan(Message):
    """A CubeAction the cube logic accepted, with the robot actions it became."""

    text: str
    steps: int
    action: CubeAction | None = None

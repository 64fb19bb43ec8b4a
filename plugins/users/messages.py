"""Messages the user store adds to the bus."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from rosa.engine.messages import Message


@dataclass(frozen=True, slots=True)
class Registration(Message):
    """A person registered at WS2 (paper 5.8.2): name, preferred hand and face recordings
    (front, then right, then left), stored in the shared user store."""

    name: str
    preferred_hand: Literal["left", "right"] = "right"
    embeddings: tuple[tuple[float, ...], ...] = ()


@dataclass(frozen=True, slots=True)
class FormInput(Message):
    """One field typed or touched on a workstation's screen (WS2's form, 5.8.2)."""

    field: str
    value: str

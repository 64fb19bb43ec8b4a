"""What the store hands out (users, progress, what forgetting removed) and the checks on
what it is handed, each failing with a sentence that names the database file."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .errors import UserStoreError

HANDS = ("left", "right")
VIEWS = ("front", "left", "right")
KINDS = ("tutorial", "survey")
SIGNED_OUT = "signed_out"
SIGNED_IN = "signed_in:"
# Embeddings are stored as little-endian float32, whatever machine wrote them.
VECTOR_DTYPE = np.dtype("<f4")


@dataclass(frozen=True)
class User:
    """One person as stored; times are in the clock of whoever wrote them."""

    id: int
    name: str
    preferred_hand: str
    created: float
    last_seen: float | None
    session_status: str   # 'signed_out' or 'signed_in:<workstation>'

    @property
    def workstation(self) -> str | None:
        """The workstation the person is signed in at, or None when signed out."""
        if self.session_status.startswith(SIGNED_IN):
            return self.session_status[len(SIGNED_IN):]
        return None


@dataclass(frozen=True)
class Progress:
    """How far a person got in the tutorial or the survey."""

    kind: str
    step: str | int
    updated: float


@dataclass(frozen=True)
class Forgotten:
    """What :meth:`UserStore.forget` removed: the row, its embeddings and progress, and the
    files other plugins kept about the person.  ``wiped`` is False when another process kept
    the write-ahead log busy, so old copies of the pages may remain in it until the next
    checkpoint."""

    user: User
    embeddings: int
    progress: int
    wiped: bool
    files: tuple[Path, ...] = ()


def check_name(path: Path, name: Any) -> str:
    if not isinstance(name, str) or not name.strip():
        raise UserStoreError(path, f"a user's name must be a non-empty text, got {name!r}")
    return name.strip()


def check_choice(path: Path, what: str, value: Any, choices: tuple[str, ...]) -> str:
    if value not in choices:
        quoted = [repr(c) for c in choices]
        expected = " or ".join(quoted) if len(quoted) < 3 else f"{', '.join(quoted[:-1])} or {quoted[-1]}"
        raise UserStoreError(path, f"{what} must be {expected}, got {value!r}")
    return value


def check_time(path: Path, now: Any) -> float:
    if isinstance(now, bool) or not isinstance(now, (int, float)) or not math.isfinite(now):
        raise UserStoreError(path, f"a time must be a finite number of seconds, got {now!r}")
    return float(now)


def check_id(path: Path, user_id: Any) -> int:
    if isinstance(user_id, bool) or not isinstance(user_id, (int, np.integer)):
        raise UserStoreError(path, f"a user id must be a whole number, got {user_id!r}")
    return int(user_id)


def check_status(path: Path, status: Any) -> str:
    if status == SIGNED_OUT or (isinstance(status, str) and status.startswith(SIGNED_IN)
                                and len(status) > len(SIGNED_IN)):
        return status
    raise UserStoreError(path, f"a session status must be '{SIGNED_OUT}' or "
                               f"'{SIGNED_IN}<workstation>', got {status!r}")


def check_step(path: Path, step: Any) -> str | int:
    if isinstance(step, bool) or not isinstance(step, (str, int)):
        raise UserStoreError(path, f"a progress step must be a text or a whole number, got {step!r}")
    return step


def state_text(path: Path, state: Any) -> str | None:
    """The JSON text of a workstation state (a mapping, or None to clear it)."""
    if state is None:
        return None
    if not isinstance(state, dict):
        raise UserStoreError(path, f"a saved state must be a mapping, got {type(state).__name__}")
    try:
        return json.dumps(state, sort_keys=True, allow_nan=False)
    except (TypeError, ValueError) as exc:
        raise UserStoreError(path, f"the state to save cannot be written as JSON: {exc}") from None


def state_value(path: Path, text: str | None) -> dict | None:
    if text is None:
        return None
    try:
        value = json.loads(text)
    except ValueError:
        value = None
    if not isinstance(value, dict):
        raise UserStoreError(path, "a saved state in the database is not a JSON mapping; "
                                   "the file was changed by something other than RoSA")
    return value


def as_vector(path: Path, vector: Any) -> np.ndarray:
    """A face embedding as a 1-D float32 array with finite values and a non-zero length."""
    try:
        array = np.asarray(vector, dtype=VECTOR_DTYPE)
    except (TypeError, ValueError):
        raise UserStoreError(path, "a face embedding must be a list of numbers") from None
    if array.ndim != 1 or array.size == 0:
        raise UserStoreError(path, f"a face embedding must be a flat list of numbers, got shape "
                                   f"{array.shape}")
    if not np.all(np.isfinite(array)) or not np.any(array):
        raise UserStoreError(path, "a face embedding must hold finite numbers, not all zero")
    return array

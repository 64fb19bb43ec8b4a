"""The one error a user of the store can cause, and turning SQLite's errors into it."""

from __future__ import annotations

import sqlite3
from pathlib import Path

from rosa.engine.errors import RosaError


class UserStoreError(RosaError):
    """Something about the users database a person can fix, in one sentence naming the file."""

    def __init__(self, path: Path | str, message: str) -> None:
        self.path = str(path)
        self.message = message
        super().__init__(f"{path}: {message}")


def explain(path: Path | str, doing: str, exc: sqlite3.Error, timeout: float) -> UserStoreError:
    """A :class:`UserStoreError` for a failed SQLite call, in words rather than a traceback."""
    text = str(exc)
    if any(word in text for word in ("file is not a database", "malformed", "corrupt")):
        why = (f"the file is not a readable users database ({text}); restore it from a backup, "
               "or move it away and a new empty one is made")
    elif "locked" in text or "busy" in text:
        why = f"another process kept the database locked for more than {timeout:g} s"
    elif "unable to open" in text:
        why = "cannot open the file; check that its folder exists and that you may write there"
    elif "readonly" in text:
        why = "the file is read-only; check its permissions"
    else:
        why = f"{type(exc).__name__}: {text}"
    return UserStoreError(path, f"cannot {doing}: {why}")

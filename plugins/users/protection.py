"""Keeping the users database owner-only on disk.

The file holds names and face embeddings, so it is made ``0o600`` in an ``0o700`` folder
before SQLite first opens it, whatever the umask: SQLite would make it ``0o644``, and it gives
its write-ahead log and shared-memory file (``-wal``, ``-shm``) the mode of the database, so
those follow.  A database, a log or the default data folder found readable by others (made
by an older RoSA) is tightened when the store opens, once the file is known to be a users
database and before the log is opened, and each one is named in the log.  A
folder the operator chose for the database keeps its mode: it may hold other things, and the
files in it are owner-only anyway.
"""

from __future__ import annotations

from pathlib import Path

from rosa.engine.paths import data_dir
from rosa.engine.private import private_folder, tighten, touch_private

COMPANIONS = ("-wal", "-shm", "-journal")   # the files SQLite keeps beside a database


def companions(path: Path) -> list[Path]:
    """The database and the files SQLite keeps beside it."""
    return [path, *(path.with_name(path.name + suffix) for suffix in COMPANIONS)]


def create(path: Path) -> None:
    """Make a new database file (empty: SQLite fills it) and any missing folder, owner-only."""
    private_folder(path.parent)
    touch_private(path)


def tighten_all(path: Path) -> tuple[list[Path], list[str]]:
    """Tighten an existing database, the files beside it and the default data folder where
    others may read them; ``(what was tightened, what could not be, as sentences)``."""
    candidates = companions(path)
    if path.parent == data_dir():
        candidates.insert(0, path.parent)
    tightened, failed = [], []
    for candidate in candidates:
        try:
            if tighten(candidate):
                tightened.append(candidate)
        except OSError as exc:   # another account's file: say so, and go on
            failed.append(f"{candidate} is readable by others and cannot be made owner-only "
                          f"({exc.strerror})")
    return tightened, failed

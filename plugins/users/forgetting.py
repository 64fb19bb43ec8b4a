"""Forgetting a person completely, even when the process is killed halfway.

:meth:`Forgetting.forget` deletes the person and, in the same transaction, records the files
other plugins keep about them (a tombstone in the table ``forgetting``, holding only the id
and the paths); it then removes the files and the tombstone.  A forget cut short in between
(killed, a file that cannot be removed) is finished by :meth:`Forgetting.finish_forgetting`
when the store is next opened, by a workstation or any ``rosa-engine users`` command, and the
log says so.  The files are named by the plugins that keep them (the hook
``rosa_user_files``), so the store knows no other plugin's file names.

The tombstone can only remove the owner's files since the database is owner-only
(:mod:`.protection`).
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path

from .errors import UserStoreError
from .records import Forgotten


class Forgetting:
    """The forgetting part of :class:`.store.UserStore` (which supplies the SQL helpers)."""

    def forget(self, name: str, files: Iterable[str | Path] = ()) -> Forgotten:
        """Remove every trace of a person: their row, face embeddings and progress, and
        ``files``, what other plugins keep about them (``rosa_user_files``).

        The delete and a tombstone naming ``files`` are one transaction; the files are
        removed after it commits, then the tombstone.  Cut short in between, the forget is
        finished by :meth:`finish_forgetting` when the store is next opened; a file that
        cannot be removed is a UserStoreError saying so, and it is tried again then.

        Deleting a row only marks its space free; the bytes (the name, the biometric
        vectors) would stay in the file, and in WAL mode older copies of the pages also stay
        in the ``-wal`` file.  So: every connection of the store runs with
        ``PRAGMA secure_delete=ON`` (freed space, including the space an update leaves
        behind, is overwritten with zeros); after the delete a ``VACUUM`` rebuilds the
        database from the live rows only (in case a tool without secure_delete once wrote
        the file), and ``wal_checkpoint(TRUNCATE)`` copies the clean pages into the main
        file and empties the log.  If another process keeps the log busy past the timeout,
        the result says ``wiped=False``: the old pages then leave the log at its next
        checkpoint.  Copies outside this file (backups) are not reached.
        """
        if self._depth:
            raise UserStoreError(self.path, "forget cannot run inside a transaction")
        paths = sorted({str(Path(f).expanduser().absolute()) for f in files})
        with self.transaction():
            user = self.by_name(name)
            counts = [self._rows("forget a user", f"SELECT count(*) FROM {table} WHERE user_id = ?",
                                 (user.id,))[0][0] for table in ("embeddings", "progress")]
            self._sql("forget a user", "DELETE FROM users WHERE id = ?", (user.id,))  # cascades
            self._sql("forget a user", "INSERT INTO forgetting (user_id, files) VALUES (?, ?)",
                      (user.id, json.dumps(paths)))
        wiped = self._wipe()
        removed = self._remove_files(user.id)
        return Forgotten(user, counts[0], counts[1], wiped=wiped, files=removed)

    def finish_forgetting(self) -> list[int]:
        """Finish the forgets cut short after their delete committed (the process was
        killed, a file could not be removed): remove the files they name and log it; the
        ids of the people finished.  Called when the store opens."""
        rows = self._rows("read the unfinished forgets", "SELECT user_id FROM forgetting ORDER BY user_id")
        done = []
        for (user_id,) in rows:
            try:
                removed = self._remove_files(user_id)
            except UserStoreError as exc:
                self.log(str(exc))
                continue
            done.append(user_id)
            self.log(f"finished forgetting user {user_id}, which was cut short: removed "
                     f"{len(removed)} of their files")
        if done:
            self._wipe()
        return done

    def _wipe(self) -> bool:
        """Rebuild the file from the live rows and empty the log; False if another process
        kept the log busy."""
        self._sql("wipe the forgotten data from the file", "VACUUM")
        busy = self._rows("wipe the forgotten data from the file", "PRAGMA wal_checkpoint(TRUNCATE)")[0][0]
        return busy == 0

    def _remove_files(self, user_id: int) -> tuple[Path, ...]:
        """Remove the files a tombstone names, then the tombstone; the files that were there."""
        rows = self._rows("read a forget", "SELECT files FROM forgetting WHERE user_id = ?", (user_id,))
        removed, failed = [], []
        for name in json.loads(rows[0][0]) if rows else ():
            path = Path(name)
            try:
                path.unlink()
            except FileNotFoundError:
                continue
            except OSError as exc:     # try the others all the same
                failed.append(f"{path} ({exc.strerror})")
                continue
            removed.append(path)
        if failed:
            them = "them" if len(failed) > 1 else "it"
            raise UserStoreError(self.path, f"user {user_id} is forgotten, but {', '.join(failed)} "
                                            f"cannot be removed; removing {them} is tried again "
                                            "when the store is next opened")
        with self.transaction():
            self._sql("finish a forget", "DELETE FROM forgetting WHERE user_id = ?", (user_id,))
        return tuple(removed)

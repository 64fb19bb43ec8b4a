"""The schema of the users database and the ordered migrations that build it.

``MIGRATIONS[i]`` takes a database from version ``i`` to ``i + 1``; version 1 creates the
tables.  To change the schema, append a migration (never edit one that has shipped): every
database is brought up to :data:`LATEST` when it is opened, each step recorded in
``schema_version`` inside the same transaction, so a crash mid-migration leaves the old
version intact.  A database whose version is newer than this code knows is refused without
being touched, since an older RoSA cannot know what the newer one stored.
"""

from __future__ import annotations

import sqlite3
from pathlib import Path

from .errors import UserStoreError

# Version 1.  Ids use AUTOINCREMENT so the id of a forgotten person is never handed to the
# next one: another workstation may still hold the old id in its session.  ``step`` has no
# declared type, so a step keeps the type it was written with (a number or a text).
V1 = (
    """CREATE TABLE users (
        id INTEGER PRIMARY KEY AUTOINCREMENT,
        name TEXT NOT NULL UNIQUE COLLATE NOCASE CHECK (length(trim(name)) > 0),
        preferred_hand TEXT NOT NULL CHECK (preferred_hand IN ('left', 'right')),
        created REAL NOT NULL,
        last_seen REAL,
        session_status TEXT NOT NULL DEFAULT 'signed_out'
            CHECK (session_status = 'signed_out' OR session_status GLOB 'signed_in:?*'),
        state TEXT
    )""",
    """CREATE TABLE embeddings (
        id INTEGER PRIMARY KEY,
        user_id INTEGER NOT NULL REFERENCES users(id) ON DELETE CASCADE,
        view TEXT NOT NULL CHECK (view IN ('front', 'left', 'right')),
        vector BLOB NOT NULL
    )""",
    "CREATE INDEX embeddings_user ON embeddings(user_id)",
    """CREATE TABLE progress (
        user_id INTEGER NOT NULL REFERENCES users(id) ON DELETE CASCADE,
        kind TEXT NOT NULL CHECK (kind IN ('tutorial', 'survey')),
        step NOT NULL,
        updated REAL NOT NULL,
        PRIMARY KEY (user_id, kind)
    )""",
)

# Version 2.  A forget records here, in the transaction that deletes the person, the files
# other plugins keep about them; the row is deleted once the files are gone, so a forget cut
# short in between is finished the next time the store is opened.  Only the id and paths.
V2 = (
    """CREATE TABLE forgetting (
        user_id INTEGER PRIMARY KEY,
        files TEXT NOT NULL
    )""",
)

MIGRATIONS: tuple[tuple[str, ...], ...] = (V1, V2)
LATEST = len(MIGRATIONS)

_VERSION_TABLE = "CREATE TABLE IF NOT EXISTS schema_version (version INTEGER PRIMARY KEY)"


def current_version(conn: sqlite3.Connection) -> tuple[int, list[str]]:
    """The version recorded in the database (0 for a new file) and its other tables.

    Both are read in one snapshot: another workstation may be creating the tables meanwhile.
    """
    own = not conn.in_transaction
    if own:
        conn.execute("BEGIN")
    try:
        tables = [r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type = 'table' "
                                             "AND name NOT LIKE 'sqlite_%' ORDER BY name")]
        version = 0
        if "schema_version" in tables:
            version = conn.execute("SELECT coalesce(max(version), 0) FROM schema_version").fetchone()[0]
    finally:
        if own and conn.in_transaction:
            conn.execute("COMMIT")
    return version, tables


def check(conn: sqlite3.Connection, path: Path) -> int:
    """The database's version, refusing one newer than :data:`LATEST` or not ours at all."""
    version, tables = current_version(conn)
    if version > LATEST:
        raise UserStoreError(path, f"the users database has schema version {version}, but this "
                                   f"RoSA engine knows versions up to {LATEST}; upgrade rosa-engine, "
                                   "or use another file")
    if version == 0 and tables:
        raise UserStoreError(path, "this is an SQLite database but not a RoSA users database "
                                   f"(it has tables {', '.join(tables)} and no schema_version); "
                                   "give another file")
    return version


def migrate(conn: sqlite3.Connection, path: Path) -> int:
    """Bring the database to :data:`LATEST` in one write transaction; return the version.

    ``conn`` is in autocommit mode (``isolation_level=None``).  The version is read once
    without a write lock, so a database that is up to date or too new is never written; then
    again under ``BEGIN IMMEDIATE``, since another workstation may have migrated meanwhile.
    """
    if check(conn, path) == LATEST:
        return LATEST
    conn.execute("BEGIN IMMEDIATE")
    try:
        version = check(conn, path)
        conn.execute(_VERSION_TABLE)
        for number in range(version + 1, LATEST + 1):
            for statement in MIGRATIONS[number - 1]:
                conn.execute(statement)
            conn.execute("INSERT INTO schema_version (version) VALUES (?)", (number,))
        conn.execute("COMMIT")
    except BaseException:
        if conn.in_transaction:
            conn.execute("ROLLBACK")
        raise
    return LATEST

"""Owner-only files and folders, for what a workstation keeps about people (the user store,
voice adaptations).

Python creates files with mode ``0o666`` and folders with ``0o777`` less the process umask,
so under the usual umask ``0o022`` anyone on the machine could read a face embedding or a
voice.  These helpers give the owner alone access (files ``0o600``, folders ``0o700``)
whatever the umask is: the mode is set on the open file (``fchmod``) or right after
``mkdir``, not left to the umask.  Plugins that keep personal data use them; the engine
itself keeps none.
"""

from __future__ import annotations

import os
import stat
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import BinaryIO

FILE = 0o600
FOLDER = 0o700


def private_folder(path: str | Path) -> list[Path]:
    """Make ``path`` and its missing parents as owner-only folders; the folders made.

    A folder that already exists keeps its mode (see :func:`tighten`)."""
    path = Path(path)
    missing = []
    for folder in (path, *path.parents):
        if folder.exists():
            break
        missing.append(folder)
    made = []
    for folder in reversed(missing):
        try:
            folder.mkdir(mode=FOLDER)
        except FileExistsError:       # made meanwhile by another process
            if not folder.is_dir():
                raise
            continue
        os.chmod(folder, FOLDER)      # mkdir's mode passes through the umask
        made.append(folder)
    return made


def touch_private(path: str | Path) -> bool:
    """Make ``path`` an owner-only file, empty if it is new (an existing one keeps its
    content but loses any access by others); True if it was made."""
    try:
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, FILE)
    except FileExistsError:
        tighten(path)
        return False
    try:
        os.fchmod(fd, FILE)
    finally:
        os.close(fd)
    return True


@contextmanager
def open_private(path: str | Path) -> Iterator[BinaryIO]:
    """``open(path, "wb")`` for an owner-only file: a new file is never readable by others,
    not even for a moment, and an existing one loses any access by others."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, FILE)
    try:
        os.fchmod(fd, FILE)
        handle = os.fdopen(fd, "wb")
    except BaseException:
        os.close(fd)
        raise
    with handle:
        yield handle


def write_private(path: str | Path, data: bytes) -> None:
    """Write ``data`` to ``path`` as an owner-only file."""
    with open_private(path) as handle:
        handle.write(data)


def tighten(path: str | Path) -> bool:
    """Take away the access of group and others from an existing file or folder (files
    ``0o600``, folders ``0o700``); True if its mode was looser.  A link is left alone."""
    path = Path(path)
    try:
        mode = path.lstat().st_mode
    except FileNotFoundError:
        return False
    if stat.S_ISLNK(mode) or not mode & 0o077:
        return False
    os.chmod(path, FOLDER if stat.S_ISDIR(mode) else FILE)
    return True


"""Where the shipped YAML lives, installed or in a checkout, and where workstations keep the
data they share on one machine (:func:`data_dir`).

The folders ``workstations/``, ``behaviours/`` and ``scenarios/`` sit beside ``engine/`` in a
checkout and beside ``rosa/engine`` when installed, so files that name each other with
relative paths (``../behaviours/x.yaml``) work in both.
"""

from __future__ import annotations

import os
from pathlib import Path

SHIPPED = Path(__file__).resolve().parent.parent


def find_file(name: str, folder: str) -> Path:
    """``name`` as given if it exists, else the shipped file ``folder/name``."""
    path = Path(name)
    if path.exists():
        return path
    shipped = SHIPPED / folder / path.name
    if shipped.exists():
        return shipped
    return path  # the loader reports it missing, naming what was given


def data_dir() -> Path:
    """What the workstations of one machine share (the user store, voices):
    ``$XDG_DATA_HOME/rosa``, else ``~/.local/share/rosa``."""
    return Path(os.environ.get("XDG_DATA_HOME") or Path.home() / ".local" / "share") / "rosa"

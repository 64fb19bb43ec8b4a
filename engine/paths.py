"""Where the shipped YAML lives, installed or in a checkout.

The folders ``workstations/``, ``behaviours/`` and ``scenarios/`` sit beside ``engine/`` in a
checkout and beside ``rosa/engine`` when installed, so files that name each other with
relative paths (``../behaviours/x.yaml``) work in both.
"""

from __future__ import annotations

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

"""Robot backends as the robot plugin finds them: the entry-point group ``rosa.robot_backends``.

Each entry point names a :class:`BackendSpec`: the JSON Schema of the backend's options (the
robot config's mapping named after the backend, e.g. ``mujoco: {speed: 0.5}``) and a
factory ``make(scene_path, options) -> Backend`` (:class:`.backend.Backend`).  The built-in
ones are below and declared in the project's ``pyproject.toml``; a third party declares its
own in its package::

    [project.entry-points."rosa.robot_backends"]
    mybot = "mybot.rosa:BACKEND"     # BACKEND = BackendSpec(schema, make)

A spec is cheap to load: the factory imports the backend's heavy modules (MuJoCo, ur-rtde)
only when a workstation starts with it.
"""

from __future__ import annotations

import importlib.metadata
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rosa.engine.errors import PluginError

from .backend import Backend

ENTRY_POINT_GROUP = "rosa.robot_backends"


@dataclass(frozen=True)
class BackendSpec:
    """A robot backend: its options' JSON Schema and ``make(scene_path, options)``."""

    schema: dict[str, Any]
    make: Callable[[Path, dict[str, Any]], Backend]
    description: str = ""


def installed_backends() -> dict[str, BackendSpec | str]:
    """Every installed backend by name: its spec, or why it cannot be loaded (a sentence)."""
    found: dict[str, BackendSpec | str] = {}
    for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP):
        try:
            spec = ep.load()
        except Exception as exc:     # one broken backend must not hide the others
            found[ep.name] = f"cannot be loaded ({ep.value}): {type(exc).__name__}: {exc}"
            continue
        if not isinstance(getattr(spec, "schema", None), dict) or not callable(getattr(spec, "make", None)):
            found[ep.name] = f"{ep.value} is not a BackendSpec (it needs a schema and make)"
            continue
        found[ep.name] = spec
    return found


def backend_spec(name: str, installed: dict[str, BackendSpec | str]) -> BackendSpec:
    """The spec of backend ``name``, or a PluginError listing the installed backends."""
    spec = installed.get(name)
    if spec is None:
        listing = ", ".join(sorted(installed)) or ("none: is rosa-engine installed, with its "
                                                   "entry points? (./setup.sh)")
        raise PluginError(f"unknown robot backend '{name}'; installed robot backends "
                          f"('{ENTRY_POINT_GROUP}'): {listing}")
    if isinstance(spec, str):
        raise PluginError(f"the robot backend '{name}' {spec}")
    return spec


# -- the built-in backends ---------------------------------------------------------------

def _dryrun(scene: Path, options: dict[str, Any]) -> Backend:
    from .dryrun import DryRunBackend
    return DryRunBackend(**options)


def _mujoco(scene: Path, options: dict[str, Any]) -> Backend:
    try:
        from .mujoco.backend import MujocoBackend
    except ImportError as exc:
        raise PluginError(f"the mujoco backend needs the 'robot' extra "
                          f"(pip install 'rosa-engine[robot]'): {exc}") from None
    return MujocoBackend(scene, **options)


def _rtde(scene: Path, options: dict[str, Any]) -> Backend:
    from .rtde import RtdeBackend
    return RtdeBackend(scene, **options)


DRYRUN = BackendSpec(
    {"type": "object", "additionalProperties": False,
     "properties": {"duration": {"type": "number", "minimum": 0}}},
    _dryrun, "every action exact, taking a fixed time")
MUJOCO = BackendSpec(
    {"type": "object", "additionalProperties": False,
     "properties": {"speed": {"type": "number", "exclusiveMinimum": 0, "maximum": 1},
                    "viewer": {"type": "boolean"}}},
    _mujoco, "a UR5e-class arm with a two-finger gripper in MuJoCo physics")
RTDE = BackendSpec(
    {"type": "object", "additionalProperties": False, "required": ["host"],
     "properties": {"host": {"type": "string"}}},
    _rtde, "a real Universal Robots arm through ur-rtde")

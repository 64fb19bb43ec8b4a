"""What other plugins keep about a person beside the user store, as they name it.

The users plugin knows no other plugin's files: each plugin answers the hook
``rosa_user_files(user_id)`` with the paths it keeps for that person (the speech plugin: the
voice adaptation in its ``voices`` folder).  ``rosa-engine users forget`` asks the installed
plugins, with their default config (the default voices folder, wherever the database is),
and the plugins of each workstation given with ``--workstation``, with that workstation's
config (a ``voices:`` folder of its own).
"""

from __future__ import annotations

from pathlib import Path

from rosa.engine.clock import SimClock
from rosa.engine.plugins import PluginHost, installed_plugins
from rosa.engine.trace import Trace
from rosa.engine.workstation import load_workstation

from .errors import UserStoreError

HOOK = "rosa_user_files"


def _installed(trace: Trace) -> tuple[PluginHost, list[str]]:
    """The installed plugins, and a sentence for each that cannot be made."""
    host, problems = PluginHost(trace), []
    for name, ep in installed_plugins().items():
        try:
            host.add(name, ep.load()())
        except Exception as exc:   # a broken plugin: say its files are not looked for
            problems.append(f"the installed plugin '{name}' cannot be loaded ({type(exc).__name__}: "
                            f"{exc}), so the files it may keep are not looked for")
    return host, problems


def kept_files(db: Path, user_id: int, workstations: list[str] = ()) -> tuple[list[Path], list[str]]:
    """``(the files every plugin keeps about this user, warnings)``.  A plugin that fails
    to answer is a UserStoreError: forgetting without its files would not be complete."""
    trace = Trace(lambda: 0.0)
    host, warnings = _installed(trace)
    hosts = [host] + [load_workstation(file, SimClock(), trace).host for file in workstations]
    files: set[Path] = set()
    for host in hosts:
        for _, answer in host.call_each(HOOK, user_id=user_id):
            files.update(Path(p).absolute() for p in answer or ())
        for name in sorted(host.failed):
            raise UserStoreError(db, f"not forgetting user {user_id}: plugin '{name}' cannot say "
                                     f"which files it keeps about them ({host.status[name]})")
    return sorted(files), warnings

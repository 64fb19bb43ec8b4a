"""The session blackboard: what the behaviours read and write.

One per session, passed in, never process-global (py_trees' own blackboard is a class-level
store, so our tree leaves read this one instead).  Keys are declared by the workstation
file; the latest message of every declared topic is also kept under the topic's name.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from typing import Any

from .errors import RosaError


class BlackboardError(RosaError):
    """Writing a key the workstation never declared."""


class Blackboard(Mapping[str, Any]):
    def __init__(self, initial: Mapping[str, Any] | None = None) -> None:
        self._data: dict[str, Any] = dict(initial or {})
        self._on_change: list[Callable[[str, Any], None]] = []

    # Mapping interface (expressions read through this)
    def __getitem__(self, key: str) -> Any:
        return self._data[key]

    def get(self, key: str, default: Any = None) -> Any:
        return self._data.get(key, default)

    def __iter__(self) -> Iterator[str]:
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    def __contains__(self, key: object) -> bool:
        return key in self._data

    # writes
    def declare(self, key: str, value: Any = None) -> None:
        self._data.setdefault(key, value)

    def set(self, key: str, value: Any) -> None:
        if key not in self._data:
            known = ", ".join(sorted(self._data)) or "none"
            raise BlackboardError(f"unknown blackboard key '{key}'; declared keys: {known}")
        if self._data[key] is value:
            return
        self._data[key] = value
        for callback in self._on_change:
            callback(key, value)

    def put_quiet(self, key: str, value: Any) -> None:
        """Store without notifying: the latest message of a topic (traced as a message)."""
        self._data[key] = value

    def on_change(self, callback: Callable[[str, Any], None]) -> None:
        self._on_change.append(callback)

    def snapshot(self) -> dict[str, Any]:
        return dict(self._data)


class Scope(Mapping[str, Any]):
    """What an expression sees: ``event`` and ``now`` first, then the blackboard."""

    __slots__ = ("_bb", "_local")

    def __init__(self, blackboard: Blackboard, local: dict[str, Any]) -> None:
        self._bb = blackboard
        self._local = local

    def __getitem__(self, key: str) -> Any:
        if key in self._local:
            return self._local[key]
        return self._bb._data[key]

    def get(self, key: str, default: Any = None) -> Any:
        local = self._local
        if key in local:
            return local[key]
        return self._bb._data.get(key, default)

    def __contains__(self, key: object) -> bool:
        return key in self._local or key in self._bb._data

    def __iter__(self) -> Iterator[str]:
        yield from self._local
        yield from (k for k in self._bb._data if k not in self._local)

    def __len__(self) -> int:
        return len(set(self._local) | set(self._bb._data))

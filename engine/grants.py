"""Who may publish on actuator topics: the workstation's grants.

An *actuator topic* is one whose messages act on the world (``cube_action``, ``robot_action``)
or on who may act (``registration``).  Plugins mark them through ``rosa_actuator_topics``.  A
message on such a topic is delivered only when its publisher is granted the topic; every
other publisher is refused and the refusal is traced with its source.  Two exceptions, because
safety beats authorisation: a message the topic's declaration calls a *stop* (``robot_action``
with mode ``abort``) is accepted from anyone, and it is never dropped by a full queue.

Publishers are named from the source the bus is given (:func:`publisher_of`):

- ``behaviours`` — any statechart or behaviour tree of the workstation (sources ``chart:*``,
  ``tree:*``): the session acts for the signed-in user;
- a plugin's name — granted by default on the actuator topics the plugin declares through
  ``rosa_publishes`` (the cube logic turns granted cube actions into robot actions);
- ``scenario`` — a scenario's steps, only where the scenario file grants itself the topic
  (``grants: [cube_action]``), so that a reader of the file sees it drives the robot.

The workstation file's ``grants: {topic: [publisher, ...]}`` replaces a topic's default.  A
transport between machines enforces the same table.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

BEHAVIOURS = "behaviours"
SCENARIO = "scenario"

Stop = Callable[[Any], bool]


def publisher_of(source: str) -> str:
    """The grant name of a bus source: ``chart:session`` -> ``behaviours``, ``plugin:cubes``
    -> ``cubes``, ``scenario:FILE`` -> ``scenario``."""
    kind, _, name = source.partition(":")
    if kind in ("chart", "tree"):
        return BEHAVIOURS
    if kind == "plugin":
        return name
    return kind


@dataclass
class Grants:
    """The actuator topics of one workstation, their stop messages and who may publish."""

    stops: dict[str, Stop | None] = field(default_factory=dict)   # actuator topic -> stop test
    allowed: dict[str, set[str]] = field(default_factory=dict)    # topic -> publisher names
    scenario_sources: dict[str, set[str]] = field(default_factory=dict)  # topic -> scenario files
    failed: set[str] = field(default_factory=set)   # failed plugins: their grants are void

    def declare(self, topic: str, stop: Stop | None = None) -> None:
        self.stops[topic] = stop
        self.allowed.setdefault(topic, {BEHAVIOURS})

    def grant(self, topic: str, publishers: Iterable[str]) -> None:
        self.allowed.setdefault(topic, set()).update(publishers)

    def replace(self, topic: str, publishers: Iterable[str]) -> None:
        self.allowed[topic] = set(publishers)

    def grant_scenario(self, topic: str, file: str) -> None:
        """A scenario file that grants itself ``topic`` may publish on it."""
        self.scenario_sources.setdefault(topic, set()).add(file)

    def is_actuator(self, topic: str) -> bool:
        return topic in self.stops

    def is_stop(self, topic: str, message: Any) -> bool:
        stop = self.stops.get(topic)
        try:
            return bool(stop is not None and stop(message))
        except Exception:        # a malformed message is not a stop
            return False

    def permits(self, topic: str, message: Any, source: str) -> bool:
        """Whether ``source`` may publish ``message`` on ``topic``."""
        if topic not in self.stops or self.is_stop(topic, message):
            return True
        who = publisher_of(source)
        if who in self.failed:       # e.g. a call the watchdog gave up on, returning late
            return False
        if who == SCENARIO:
            return source.partition(":")[2] in self.scenario_sources.get(topic, ())
        return who in self.allowed.get(topic, ())

    def refusal(self, topic: str, source: str) -> str:
        """Why ``source`` may not publish on ``topic``, in one sentence."""
        if publisher_of(source) in self.failed:
            return (f"refused a message on actuator topic '{topic}' from {source}: the plugin "
                    "has failed, and a failed plugin moves nothing (anyone may send a stop)")
        who = ", ".join(sorted(self.allowed.get(topic, ()))) or "nobody"
        hint = ("; a scenario that drives the robot says so with 'grants: [" + topic + "]'"
                if publisher_of(source) == SCENARIO else "")
        return (f"refused a message on actuator topic '{topic}' from {source or 'an unnamed source'}: "
                f"only {who} may publish there (anyone may send a stop){hint}")

    def table(self) -> dict[str, list[str]]:
        """Topic -> sorted publishers, for ``check`` and the trace."""
        out = {t: sorted(self.allowed.get(t, ())) for t in sorted(self.stops)}
        for topic, files in self.scenario_sources.items():
            out.setdefault(topic, []).extend(f"scenario:{f}" for f in sorted(files))
        return out

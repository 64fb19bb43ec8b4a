"""Typed topics with publish/subscribe, behind a transport interface.

Plugins publish messages on named topics; each topic carries one message type, checked at
publish time.  Messages are queued by the transport and delivered to subscribers when the
workstation loop drains the bus, so a camera or microphone thread can publish safely and
subscribers always run on the loop.  :class:`InProcessTransport` is the default; a
distributed transport (ROS, MQTT, ...) implements the same three methods and plugins do not
change.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from typing import Any, Protocol

from .errors import RosaError
from .grants import Grants
from .limits import DRAIN_LIMIT, QUEUE_LIMIT
from .messages import Message

Subscriber = Callable[[str, Any], None]
Refused = Callable[[str, str, str], None]     # (topic, source, reason)


class BusError(RosaError):
    """Publishing on an unknown topic or with a message of the wrong type."""


class Transport(Protocol):
    """Carries (topic, message) pairs from publishers to the loop that drains them."""

    def send(self, topic: str, message: Any) -> None:
        """Hand one message over; may be called from any thread."""

    def receive(self, limit: int) -> list[tuple[str, Any]]:
        """Take at most ``limit`` pending messages, oldest first; called by the loop only."""

    def pending(self) -> int:
        """How many messages wait to be received."""


class InProcessTransport:
    """A FIFO in memory.  ``deque.append``/``popleft`` are atomic, so threads may send."""

    def __init__(self) -> None:
        self._queue: deque[tuple[str, Any]] = deque()

    def send(self, topic: str, message: Any) -> None:
        self._queue.append((topic, message))

    def receive(self, limit: int) -> list[tuple[str, Any]]:
        queue = self._queue
        n = min(limit, len(queue))
        return [queue.popleft() for _ in range(n)]

    def pending(self) -> int:
        return len(self._queue)


class Bus:
    """Topic registry plus subscribers; one per workstation, never process-global."""

    def __init__(self, transport: Transport | None = None, grants: Grants | None = None) -> None:
        self.transport: Transport = transport or InProcessTransport()
        self.grants = grants or Grants()
        self.on_refused: Refused | None = None    # set by the workstation: traces refusals
        self.dropped: dict[str, int] = {}         # topic -> messages dropped, full queue
        self._types: dict[str, type[Message]] = {}
        self._subscribers: dict[str, list[Subscriber]] = {}
        self._wildcard: list[Subscriber] = []

    # -- topics ---------------------------------------------------------------
    def declare(self, topic: str, message_type: type[Message]) -> None:
        """Declare ``topic`` to carry ``message_type``; redeclaring with another type fails."""
        known = self._types.get(topic)
        if known is not None and known is not message_type:
            raise BusError(
                f"topic '{topic}' already carries {known.__name__}, "
                f"cannot also carry {message_type.__name__}"
            )
        self._types[topic] = message_type
        self._subscribers.setdefault(topic, [])

    @property
    def topics(self) -> dict[str, type[Message]]:
        return dict(self._types)

    def type_of(self, topic: str) -> type[Message]:
        try:
            return self._types[topic]
        except KeyError:
            raise BusError(self._unknown(topic)) from None

    def _unknown(self, topic: str) -> str:
        known = ", ".join(sorted(self._types)) or "none"
        return f"unknown topic '{topic}'; declared topics: {known}"

    # -- publish / subscribe ------------------------------------------------------
    def publish(self, topic: str, message: Any, source: str = "") -> bool:
        """Queue ``message`` on ``topic`` after checking its type and, on an actuator topic,
        that ``source`` is granted it (:mod:`.grants`).  Returns whether it was queued: a
        refused message, or one past :data:`QUEUE_LIMIT`, is not (both are reported)."""
        expected = self._types.get(topic)
        if expected is None:
            raise BusError(self._unknown(topic))
        if type(message) is not expected and not isinstance(message, expected):
            raise BusError(
                f"topic '{topic}' carries {expected.__name__}, got {type(message).__name__}"
            )
        grants = self.grants
        if grants.stops and grants.is_actuator(topic):
            if not grants.permits(topic, message, source):
                if self.on_refused is not None:
                    self.on_refused(topic, source, grants.refusal(topic, source))
                return False
            if grants.is_stop(topic, message):
                self.transport.send(topic, message)
                return True
        if self.transport.pending() >= QUEUE_LIMIT:
            self.dropped[topic] = self.dropped.get(topic, 0) + 1
            return False
        self.transport.send(topic, message)
        return True

    def take_dropped(self) -> dict[str, int]:
        """What was dropped for a full queue since the last call, by topic."""
        dropped, self.dropped = self.dropped, {}
        return dropped

    def subscribe(self, topic: str, callback: Subscriber) -> None:
        """Call ``callback(topic, message)`` for each message on ``topic`` ("*": every topic,
        called before the subscribers of the topic)."""
        if topic == "*":
            self._wildcard.append(callback)
            return
        if topic not in self._types:
            raise BusError(self._unknown(topic))
        self._subscribers[topic].append(callback)

    def unsubscribe(self, topic: str, callback: Subscriber) -> None:
        subs = self._wildcard if topic == "*" else self._subscribers.get(topic, [])
        if callback in subs:
            subs.remove(callback)

    def drain(self, limit: int = DRAIN_LIMIT) -> int:
        """Deliver pending messages to subscribers in order; returns how many were delivered.

        A message published by a subscriber during the drain waits for the next drain, so
        one tick cannot loop forever; at most ``limit`` are delivered, the rest wait.
        """
        batch = self.transport.receive(min(limit, self.transport.pending()))
        subscribers = self._subscribers
        wildcard = self._wildcard
        for topic, message in batch:
            # "*" first: the workstation keeps the blackboard, so every topic subscriber
            # already sees this message there
            for callback in wildcard:
                callback(topic, message)
            for callback in subscribers[topic]:
                callback(topic, message)
        return len(batch)

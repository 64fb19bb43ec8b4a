"""The engine's own primitives, offered through the same hooks as any plugin.

Actions: ``set``, ``increment``, ``raise``, ``publish``, ``say``, ``screen``, ``log``.
Functions for expressions: ``since(t)`` (seconds since workstation time ``t``).
Topics: the standard topics of :mod:`rosa.engine.topics`.
"""

from __future__ import annotations

from typing import Any

from .actions import ActionContext, ActionSpec, is_expression
from .errors import ConfigError, MessageError, Where
from .hookspecs import hookimpl
from .runtime import Registry
from .schema import suggest
from .topics import STANDARD_TOPICS

CORE = "core"


def _check_keys(args: dict, where: Where, registry: Registry) -> None:
    known = sorted(k for k in registry.blackboard if k not in registry.topics)
    for key in args:
        if key not in registry.blackboard:
            raise ConfigError(where.child(str(key)), f"unknown blackboard key '{key}'"
                              f"{suggest(str(key), known)}; declare it under 'blackboard:' in the "
                              f"workstation file (declared: {', '.join(known) or 'none'})")


def _set(ctx: ActionContext, **values: Any) -> None:
    for key, value in values.items():
        ctx.blackboard.set(key, value)


def _increment(ctx: ActionContext, key: str, by: float = 1) -> None:
    ctx.blackboard.set(key, (ctx.blackboard.get(key) or 0) + by)


def _check_increment(args: dict, where: Where, registry: Registry) -> None:
    if not is_expression(args["key"]):
        _check_keys({args["key"]: None}, where, registry)


def _raise(ctx: ActionContext, event: str, data: Any = None) -> None:
    ctx.raise_event(event, data)


def _publish(ctx: ActionContext, topic: str, message: dict | None = None) -> None:
    cls = ctx.runtime.bus.type_of(topic)
    ctx.publish(topic, cls.from_dict(dict(message or {})))


def _check_message(topic: str, message: Any, where: Where, registry: Registry) -> None:
    if topic not in registry.topics:
        known = sorted(registry.topics)
        raise ConfigError(where, f"unknown topic '{topic}'{suggest(topic, known)}; "
                                 f"expected one of: {', '.join(known)}")
    if isinstance(message, dict) and not _has_expression(message):
        try:
            registry.topics[topic].from_dict(dict(message))
        except MessageError as exc:
            raise ConfigError(where, f"message for topic '{topic}': {exc}") from None


def _has_expression(value: Any) -> bool:
    if isinstance(value, dict):
        return any(_has_expression(v) for v in value.values())
    if isinstance(value, list):
        return any(_has_expression(v) for v in value)
    return is_expression(value)


def _check_publish(args: dict, where: Where, registry: Registry) -> None:
    _check_message(args["topic"], args.get("message") or {}, where, registry)


def _topic_action(topic: str):
    def fn(ctx: ActionContext, **fields: Any) -> None:
        ctx.publish(topic, ctx.runtime.bus.type_of(topic).from_dict(fields))

    def check(args: dict, where: Where, registry: Registry) -> None:
        _check_message(topic, args, where, registry)

    return fn, check


def _log(ctx: ActionContext, text: Any) -> None:
    ctx.log(str(text))


ANY: dict[str, Any] = {}
_say, _check_say = _topic_action("say")
_screen, _check_screen = _topic_action("screen")

ACTIONS: dict[str, ActionSpec] = {
    "set": ActionSpec(_set, {"type": "object", "minProperties": 1}, check=_check_keys,
                      description="set blackboard keys: {key: value or =expression}"),
    "increment": ActionSpec(_increment, {
        "type": "object", "additionalProperties": False, "required": ["key"],
        "properties": {"key": {"type": "string"}, "by": {"type": "number"}}},
        primary="key", check=_check_increment, description="add 1 (or 'by') to a blackboard key"),
    "raise": ActionSpec(_raise, {
        "type": "object", "additionalProperties": False, "required": ["event"],
        "properties": {"event": {"type": "string", "pattern": r"^[A-Za-z_][A-Za-z0-9_.]*$"},
                       "data": ANY}},
        primary="event", description="raise an internal event for every chart"),
    "publish": ActionSpec(_publish, {
        "type": "object", "additionalProperties": False, "required": ["topic"],
        "properties": {"topic": {"type": "string"}, "message": {"type": "object"}}},
        check=_check_publish, description="publish a message: {topic, message: {fields}}"),
    "say": ActionSpec(_say, {"type": "object", "required": ["text"]}, primary="text",
                      check=_check_say, description="speak: publish a Say message"),
    "screen": ActionSpec(_screen, {"type": "object"}, primary="text", check=_check_screen,
                         description="show on the screen: publish a Screen message"),
    "log": ActionSpec(_log, {"type": "object", "required": ["text"],
                             "properties": {"text": ANY}, "additionalProperties": False},
                      primary="text", description="write a line to the trace"),
}


class CorePlugin:
    """Registered first in every workstation, under the name ``core``."""

    def __init__(self) -> None:
        self.runtime = None

    @hookimpl
    def rosa_configure(self, context: Any) -> None:
        self.runtime = context.runtime

    @hookimpl
    def rosa_topics(self) -> dict[str, type]:
        return dict(STANDARD_TOPICS)

    @hookimpl
    def rosa_actuator_topics(self) -> dict[str, Any]:
        # a robot action in mode abort stops the arm: anyone may send it
        return {"cube_action": None, "robot_action": lambda action: action.mode == "abort"}

    @hookimpl
    def rosa_actions(self) -> dict[str, ActionSpec]:
        return dict(ACTIONS)

    @hookimpl
    def rosa_conditions(self) -> dict[str, Any]:
        return {"since": self._since}

    def _since(self, t: float | None) -> float | None:
        if t is None or self.runtime is None:
            return None
        return self.runtime.now() - t

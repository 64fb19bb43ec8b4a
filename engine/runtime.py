"""What behaviours and actions touch while a workstation runs, and the name registry the
loaders resolve against.

:class:`Registry` is filled from the plugins' hooks before any behaviour file is read, so
that every action, condition, node type, topic and blackboard key named in YAML is resolved
when the file is loaded, never when first used.  :class:`Runtime` is the live side: clock,
bus, trace, blackboard and the queue of internal events raised by actions.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from .blackboard import Blackboard, Scope
from .bus import Bus
from .clock import Clock
from .messages import Message
from .trace import Trace

# Names every expression may use besides blackboard keys and topics.
SCOPE_NAMES = frozenset({"event", "now", "state"})
# Where a chart puts the names of its active states in the scope, for In(); no expression
# can name it (a name must be one of the above, a blackboard key or a topic).
ACTIVE = "_active"


@dataclass
class Registry:
    """Everything a behaviour file may name, with the plugin that contributed it."""

    actions: dict[str, Any] = field(default_factory=dict)      # name -> ActionSpec
    functions: dict[str, Callable[..., Any]] = field(default_factory=dict)
    nodes: dict[str, Any] = field(default_factory=dict)        # node type -> NodeSpec
    topics: dict[str, type[Message]] = field(default_factory=dict)
    blackboard: dict[str, Any] = field(default_factory=dict)   # key -> initial value
    actuators: set[str] = field(default_factory=set)           # topics only grantees publish on
    owners: dict[str, str] = field(default_factory=dict)       # "action:say" -> plugin
    intents: dict[str, Any] = field(default_factory=dict)      # name -> contracts.IntentSpec
    intent_fields: set[str] = field(default_factory=set)       # paths holding an intent name

    def scope_names(self) -> frozenset[str]:
        return SCOPE_NAMES | frozenset(self.blackboard) | frozenset(self.topics)


class Runtime:
    """The live state of one workstation's session, shared by its charts and trees."""

    def __init__(self, name: str, clock: Clock, bus: Bus, trace: Trace, blackboard: Blackboard,
                 registry: Registry, scripted: bool = False) -> None:
        self.name = name
        self.scripted = scripted      # a scenario supplies the input (see PluginContext.scripted)
        self.clock = clock
        self.bus = bus
        self.trace = trace
        self.blackboard = blackboard
        self.registry = registry
        # (name, data, origin): origin, the chart that raised it, has handled it already
        self.events: deque[tuple[str, Any, object]] = deque()
        self.failed_plugins: set[str] = set()
        # what the plugins share, by key (PluginContext.shared): one camera read by two
        self.shared: dict[str, Any] = {}
        # Set by the host: called with (plugin name, hook, exception) when a plugin's code
        # raises inside an action or node.
        self.on_plugin_error: Callable[[str, str, BaseException], None] | None = None

    def now(self) -> float:
        return self.clock.now()

    def scope(self, event: Any = None, state: str = "", active: Any = None) -> Scope:
        local = {"event": event, "now": self.clock.now(), "state": state}
        if active is not None:
            local[ACTIVE] = active
        return Scope(self.blackboard, local)

    def raise_event(self, name: str, data: Any = None, origin: object = None) -> None:
        """Queue an event for every chart (but ``origin``, the chart that raised it and has
        handled it already); delivered on this or the next tick."""
        self.events.append((name, data, origin))

    def publish(self, topic: str, message: Any, source: str = "") -> bool:
        """Publish as ``source`` (``chart:NAME``, ``tree:NAME``, ``plugin:NAME``): actuator
        topics check it against the workstation's grants."""
        return self.bus.publish(topic, message, source)


@dataclass
class ActionContext:
    """Handed to every action function: where it runs and what triggered it."""

    runtime: Runtime
    source: str           # "chart:session" or "tree:fusion"
    event: Any = None     # the message or data of the event that ran the action
    state: str = ""
    # set by a chart: its raise goes to its own internal queue first (SCXML), then to others
    raised: Callable[[str, Any], None] | None = None

    @property
    def blackboard(self) -> Blackboard:
        return self.runtime.blackboard

    @property
    def now(self) -> float:
        return self.runtime.clock.now()

    def publish(self, topic: str, message: Any) -> bool:
        return self.runtime.publish(topic, message, self.source)

    def raise_event(self, name: str, data: Any = None) -> None:
        if self.raised is not None:
            self.raised(name, data)
        else:
            self.runtime.raise_event(name, data)

    def log(self, text: str) -> None:
        self.runtime.trace.emit("log", self.source, text=text)

"""Every hook a RoSA plugin may implement, grouped by lifecycle.

Plugins are found through the entry-point group ``rosa.plugins`` or a dotted path
(``package.module:Class``) in a workstation file.  The named object is a class (or a
factory) called with no arguments once per workstation, so a plugin holds its state on its
instance and nothing is process-global.  Implementations are marked with
``rosa.engine.hookimpl`` and may take any subset of a hook's keyword arguments.

The engine calls each plugin's implementation on its own: a plugin that raises is reported
in the trace, marked failed and skipped from then on, and the workstation goes on.  The
hooks of the running loop (start, message, tick, stop, emergency stop) and the functions
:func:`rosa_subscriptions` names run within a watchdog budget (the workstation's
``watchdog:``); a plugin over it is marked failed too.  So pluggy's calling conventions
(``wrapper``/``hookwrapper``, ``tryfirst``/``trylast``) do not apply, and a plugin marked
with one is refused when it is loaded; no hook is ``firstresult``.

``context`` is a :class:`PluginContext`: what a plugin may use of the workstation.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import pluggy

if TYPE_CHECKING:
    from .blackboard import Blackboard
    from .bus import Bus
    from .clock import Clock

PROJECT = "rosa"
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)


@runtime_checkable
class PluginContext(Protocol):
    """What a plugin is handed in :func:`rosa_configure` and :func:`rosa_start`: its view of
    the workstation.  The engine implements it in ``rosa.engine.plugins``; a
    plugin uses only what is named here."""

    name: str                     # the plugin's name in the workstation file

    @property
    def bus(self) -> Bus: ...
    @property
    def clock(self) -> Clock: ...           # ``now() -> float``, in seconds
    @property
    def blackboard(self) -> Blackboard: ...

    @property
    def simulated(self) -> bool:
        """The clock is simulated (a scenario, ``check``): time moves only when the loop
        advances it, so a plugin does inline what its threads do live."""
        ...

    @property
    def scripted(self) -> bool:
        """A scenario supplies this run's input (also under ``--realtime``, on the wall
        clock): a plugin that senses people (a camera, a microphone) leaves its device closed,
        since the scenario publishes what it would."""
        ...

    @property
    def intents(self) -> Mapping[str, Any]:
        """The intent vocabulary the loaded plugins declare (:func:`rosa_intents`):
        ``{name: rosa.engine.contracts.IntentSpec}``, filled once every plugin is configured;
        read it when a message comes, never copy names."""
        ...

    def path(self, value: str) -> Path:
        """A path from the plugin's config, relative to the workstation file."""
        ...

    def shared(self, key: str, make: Callable[[], Any]) -> Any:
        """What this workstation's plugins share under ``key``: made by ``make()`` for the
        first plugin to ask, the same object for every later ask, within this workstation
        only.  So two plugins can read one camera (``rosa.plugins.vision.shared``) without
        importing each other; the engine neither opens nor closes what it holds, the
        plugins sharing it do."""
        ...

    def publish(self, topic: str, message: Any) -> bool:
        """Publish as this plugin; on an actuator topic only if the workstation grants it."""
        ...

    def raise_event(self, name: str, data: Any = None) -> None:
        """Raise a statechart event, as a behaviour's ``raise`` action does."""
        ...

    def log(self, text: str) -> None:
        """A line in the trace (and the live view's log), from this plugin."""
        ...

    def error(self, message: str) -> None:
        """Report an error the plugin survived (a device that failed once, a bad message):
        an ``error`` event in the trace, counted by the live view."""
        ...

    def emit(self, kind: str, **data: Any) -> None:
        """Any other trace event of this plugin, e.g. ``emit("speech", rms=0.2)``."""
        ...


Subscriber = Callable[[Any], None]    # fn(message), for :func:`rosa_subscriptions`


# -- declaration: called while a workstation loads, before any device is opened ----------

@hookspec
def rosa_config_schema() -> dict[str, Any]:
    """Return the JSON Schema of this plugin's ``config`` mapping in the workstation file.

    The engine checks the config against it before :func:`rosa_configure`; keys the schema
    does not name are refused unless it allows them.  No implementation: no config allowed.
    """


@hookspec
def rosa_configure(config: dict[str, Any], context: PluginContext) -> None:
    """Receive the validated config and the workstation context (bus, clock, blackboard).

    Called once while loading, for ``check`` and ``graph`` as well as a run: read the
    config and keep the context, but open no device here (that is :func:`rosa_start`).
    Raise ``rosa.engine.errors.PluginError`` with a sentence for a config that is
    well-formed but unusable.
    """


@hookspec
def rosa_topics() -> dict[str, type]:
    """Return the topics this plugin adds, as ``{topic name: message class}``."""


@hookspec
def rosa_actuator_topics() -> dict[str, Any]:
    """Return the topics whose messages act, as ``{topic: stop}``.

    An actuator topic moves something (the robot) or changes who may (a registration).  Only
    publishers the workstation grants may publish on it (:mod:`rosa.engine.grants`); by
    default the behaviours and the plugins that declare it in :func:`rosa_publishes`.
    ``stop`` is ``None`` or a function ``fn(message) -> bool`` telling the messages that
    stop, which anyone may send, since safety beats authorisation.
    """


@hookspec
def rosa_publishes() -> list[str]:
    """Return the actuator topics this plugin publishes on as part of its job.

    They are granted to the plugin unless the workstation's ``grants:`` says otherwise; e.g.
    the cube logic turns each granted ``cube_action`` into ``robot_action`` messages.
    """


@hookspec
def rosa_call_budget(simulated: bool) -> float | None:
    """Return the seconds one of this plugin's loop calls (``rosa_tick``, ``rosa_message``)
    may take before the watchdog gives up on it, or None for the workstation's budget.

    ``simulated``: the clock is simulated.  There a plugin may do inline what its threads
    do live (the speech plugin decodes and learns voices in ``rosa_tick``) and so need far
    longer; a plugin that does not say so is held to the workstation's budget on any clock.
    """


@hookspec
def rosa_blackboard() -> dict[str, Any]:
    """Return session keys this plugin writes, with initial values: ``{key: value}``.

    They are declared like the workstation's own ``blackboard:`` keys, so behaviours may
    read them and the plugin may ``context.blackboard.set`` them.
    """


@hookspec
def rosa_conditions() -> dict[str, Any]:
    """Return functions usable in guards and tree conditions: ``{name: callable}``.

    They are called with the positional arguments written in the expression, e.g.
    ``guard: "cube_free(spot.cell)"``, and should return quickly and not change state.
    """


@hookspec
def rosa_actions() -> dict[str, Any]:
    """Return actions usable in ``enter``/``exit``/transition ``actions`` and tree ``do``.

    Each value is a ``rosa.engine.actions.ActionSpec``: a function ``fn(ctx, **args)``
    and the JSON Schema of its arguments.
    """


@hookspec
def rosa_tree_nodes() -> dict[str, Any]:
    """Return behaviour-tree leaf types: ``{node type: rosa.engine.trees.NodeSpec}``.

    A NodeSpec holds the JSON Schema of the node's arguments and a factory
    ``make(args, build) -> py_trees.behaviour.Behaviour``.
    """


# -- run: called by the loop of a running workstation ----------------------------------

@hookspec
def rosa_start(context: PluginContext) -> None:
    """Open devices and start edge threads; the loop starts ticking after this returns."""


@hookspec
def rosa_subscriptions() -> dict[str, Subscriber] | list[str]:
    """Return what this plugin receives: ``{topic: fn(message)}``, e.g.
    ``{"robot_action": self.on_action}``; each message on the topic is handed to its
    function, on the loop when the bus is drained, within the watchdog's budget.

    A list of topics instead hands every message to :func:`rosa_message`.
    """


@hookspec
def rosa_message(topic: str, message: Any) -> None:
    """Receive one message on a topic :func:`rosa_subscriptions` lists."""


@hookspec
def rosa_tick(now: float) -> None:
    """Called once per loop tick, after the behaviours, with the clock's time."""


@hookspec
def rosa_stop() -> None:
    """Close devices and stop threads; called once when the workstation stops."""


@hookspec
def rosa_emergency_stop(reason: str) -> None:
    """Stop every motion now: a robot aborts its queue and halts.

    Called on every plugin, failed ones too, when the workstation cannot vouch for what it
    commanded (a plugin did not return within its watchdog budget); ``reason`` says why.
    Return at once; the workstation goes on without the failed plugin.
    """


# -- command line ---------------------------------------------------------------------

@hookspec
def rosa_cli_commands() -> dict[str, Any]:
    """Return subcommands for ``rosa-engine``: ``{name: fn(argv: list[str]) -> int}``.

    Asked of the plugins installed through the ``rosa.plugins`` entry points (no
    workstation is loaded); ``rosa-engine NAME ARGS...`` calls ``fn(ARGS)``.
    """


# -- personal data --------------------------------------------------------------------

@hookspec
def rosa_user_files(user_id: int) -> list[Any]:
    """Return the paths of the files this plugin keeps about the person with ``user_id``
    outside the user store (the speech plugin: their voice adaptation).

    Asked by ``rosa-engine users forget`` before a person is forgotten, of the installed
    plugins and of those of each workstation it is given; the files named are removed with
    the person, and a forget cut short is finished when the store is next opened.  A plugin
    names only its own files, so that no plugin knows another's file names.
    """


# -- observation ----------------------------------------------------------------------

@hookspec
def rosa_trace_panels() -> dict[str, Any]:
    """Return panels for the live view: ``{title: callable() -> rich renderable}``."""


# -- contracts: what a plugin produces and what it needs (checked while loading) --------

@hookspec
def rosa_intents() -> dict[str, Any]:
    """Return the intents this plugin can produce: ``{name: rosa.engine.contracts.IntentSpec}``.

    Each intent has one owner: what is said, a domain file (the speech domain's
    ``intents:``), published by the plugins that read it; a command no sentence says yet,
    the plugin that carries it out (``put_back``, the cube logic).  Behaviours and plugins
    read the vocabulary from the registry instead of copying names.  A scenario step or a
    guard that names an intent no loaded plugin declares is a load error.  Two plugins may
    declare the same intent alike.
    """


@hookspec
def rosa_intent_fields() -> list[str]:
    """Return expression paths whose value is an intent name, such as ``"pending.op"``
    (a command the dialogue keeps), so that ``pending.op == 'x'`` is checked like
    ``intent.name == 'x'``."""


@hookspec
def rosa_reads() -> dict[str, bool]:
    """Return the blackboard keys this plugin reads and does not declare itself:
    ``{key: needed}``.  A needed key that neither the workstation, a topic nor another
    plugin's :func:`rosa_blackboard` provides is a load error naming this plugin; a key
    that is not needed only goes without (``rosa-engine check`` says so)."""

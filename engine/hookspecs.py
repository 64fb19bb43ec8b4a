"""Every hook a RoSA plugin may implement, grouped by lifecycle.

Plugins are found through the entry-point group ``rosa.plugins`` or a dotted path
(``package.module:Class``) in a workstation file.  The named object is a class (or a
factory) called with no arguments once per workstation, so a plugin holds its state on its
instance and nothing is process-global.  Implementations are marked with
``rosa.engine.hookimpl`` and may take any subset of a hook's keyword arguments.

The engine calls each plugin's implementation on its own: a plugin that raises is reported
in the trace, marked failed and skipped from then on, and the workstation goes on.
"""

from __future__ import annotations

from typing import Any

import pluggy

PROJECT = "rosa"
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)


# -- declaration: called while a workstation loads, before any device is opened ----------

@hookspec
def rosa_config_schema() -> dict[str, Any]:
    """Return the JSON Schema of this plugin's ``config`` mapping in the workstation file.

    The engine checks the config against it before :func:`rosa_configure`; keys the schema
    does not name are refused unless it allows them.  No implementation: no config allowed.
    """


@hookspec
def rosa_configure(config: dict[str, Any], context: Any) -> None:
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
def rosa_start(context: Any) -> None:
    """Open devices and start edge threads; the loop starts ticking after this returns."""


@hookspec
def rosa_subscriptions() -> list[str]:
    """Return the topics whose messages this plugin receives through :func:`rosa_message`."""


@hookspec
def rosa_message(topic: str, message: Any) -> None:
    """Receive one message on a subscribed topic, on the loop, when the bus is drained."""


@hookspec
def rosa_tick(now: float) -> None:
    """Called once per loop tick, after the behaviours, with the clock's time."""


@hookspec
def rosa_stop() -> None:
    """Close devices and stop threads; called once when the workstation stops."""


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

"""Finding, loading and calling plugins, each in isolation.

Hooks are declared in :mod:`rosa.engine.hookspecs` and validated with pluggy when a
workstation loads (``check_pending``: a misspelt hook name is an error, not silence).  The
engine calls each plugin's implementation separately, with the keyword arguments it asks
for, so that one plugin's exception marks that plugin failed in the trace and the others,
and the loop, go on.
"""

from __future__ import annotations

import importlib
import importlib.metadata
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pluggy

from . import hookspecs
from .clock import SimClock
from .errors import ExitRequest, PluginError
from .runtime import Runtime
from .schema import suggest
from .trace import Trace
from .watchdog import Call, Watchdog, call_inline

ENTRY_POINT_GROUP = "rosa.plugins"
# the hooks a running loop calls, through the watchdog; the first two open and close devices
WATCHED = ("rosa_start", "rosa_stop", "rosa_tick", "rosa_message", "rosa_emergency_stop")
SLOW = ("rosa_start", "rosa_stop")
ENGINE_PACKAGE = __name__.rpartition(".")[0]      # rosa.engine


def installed_plugins() -> dict[str, importlib.metadata.EntryPoint]:
    """Plugins installed through the ``rosa.plugins`` entry-point group, by name."""
    return {ep.name: ep for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP)}


def resolve_plugin(use: str) -> Any:
    """The plugin factory named by an entry-point name or ``module.path[:Attribute]``."""
    eps = installed_plugins()
    if use in eps:
        try:
            return eps[use].load()
        except Exception as exc:
            raise PluginError(f"plugin '{use}' is installed but cannot be loaded: "
                              f"{type(exc).__name__}: {exc}") from None
    if ":" not in use and "." not in use:
        known = sorted(eps)
        listing = ", ".join(known) if known else "none"
        raise PluginError(f"unknown plugin '{use}'{suggest(use, known)}; installed plugins: "
                          f"{listing}; or give a dotted path such as package.module:Class")
    module_name, _, attr = use.partition(":")
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise PluginError(f"cannot import plugin module '{module_name}': {exc}") from None
    except Exception as exc:
        raise PluginError(f"plugin module '{module_name}' raised {type(exc).__name__} "
                          f"while importing: {exc}") from None
    attr = attr or "Plugin"
    try:
        return getattr(module, attr)
    except AttributeError:
        raise PluginError(f"module '{module_name}' has no '{attr}'") from None


@dataclass
class PluginContext:
    """What a plugin is handed in ``rosa_configure`` and ``rosa_start``: the engine's
    implementation of :class:`rosa.engine.hookspecs.PluginContext`."""

    name: str
    runtime: Runtime
    base: Path = Path(".")   # the workstation file's folder: relative config paths start here

    def path(self, value: str) -> Path:
        """A path from the plugin's config, relative to the workstation file."""
        p = Path(value).expanduser()
        return p if p.is_absolute() else (self.base / p).resolve()

    def shared(self, key: str, make: Callable[[], Any]) -> Any:
        """What this workstation's plugins share under ``key`` (made by the first to ask)."""
        held = self.runtime.shared
        if key not in held:
            held[key] = make()
        return held[key]

    @property
    def bus(self):
        return self.runtime.bus

    @property
    def clock(self):
        return self.runtime.clock

    @property
    def blackboard(self):
        return self.runtime.blackboard

    def publish(self, topic: str, message: Any) -> bool:
        """Publish as this plugin; on an actuator topic only if the workstation grants it."""
        return self.runtime.bus.publish(topic, message, f"plugin:{self.name}")

    @property
    def simulated(self) -> bool:
        return isinstance(self.runtime.clock, SimClock)

    @property
    def scripted(self) -> bool:
        return self.runtime.scripted

    @property
    def intents(self):
        return self.runtime.registry.intents

    def raise_event(self, name: str, data: Any = None) -> None:
        self.runtime.raise_event(name, data)

    def log(self, text: str) -> None:
        self.emit("log", text=text)

    def error(self, message: str) -> None:
        self.emit("error", message=message)

    def emit(self, kind: str, **data: Any) -> None:
        self.runtime.trace.emit(kind, f"plugin:{self.name}", **data)


# pluggy's hookimpl options that change how a hook is called; the engine calls each
# implementation on its own (isolation, the watchdog), in registration order, so it
# cannot honour them and refuses them rather than let them pass ``check`` and never run
UNHONOURED = ("wrapper", "hookwrapper", "tryfirst", "trylast")


def _refuse_unhonoured(name: str, pm: pluggy.PluginManager, plugin: Any) -> None:
    for caller in pm.get_hookcallers(plugin) or ():
        for impl in caller.get_hookimpls():
            if impl.plugin is not plugin:
                continue
            options = [o for o in UNHONOURED if getattr(impl, o, False)]
            if options:
                marks = ", ".join(f"{o}=True" for o in options)
                raise PluginError(
                    f"plugin '{name}': {caller.name} is marked @hookimpl({marks}), which the "
                    f"engine does not honour (it calls each plugin's {caller.name} on its own, "
                    f"in the order of the workstation's plugins); remove {marks}")


class PluginHost:
    """The plugins of one workstation; never shared between workstations."""

    def __init__(self, trace: Trace) -> None:
        self.trace = trace
        self.pm = pluggy.PluginManager(hookspecs.PROJECT)
        self.pm.add_hookspecs(hookspecs)
        self.plugins: dict[str, Any] = {}
        self.status: dict[str, str] = {}   # name -> "ok" | "failed: ..."
        self.failed: set[str] = set()
        # set by the engine while it runs (:meth:`watch`); until then calls run inline
        self.watchdog: Watchdog | None = None
        self.budget = 0.0          # seconds a watched call may take ...
        self.slow_budget = 0.0     # ... and rosa_start or rosa_stop
        self.own_budgets: dict[str, float] = {}   # plugin -> its rosa_call_budget

    def add(self, name: str, plugin: Any) -> None:
        if name in self.plugins:
            raise PluginError(f"two plugins are named '{name}'; give one a different 'name'")
        try:
            self.pm.register(plugin, name=name)
        except pluggy.PluginValidationError as exc:
            raise PluginError(f"plugin '{name}' is not valid: {exc}") from None
        try:
            _refuse_unhonoured(name, self.pm, plugin)
        except PluginError:
            self.pm.unregister(plugin)
            raise
        self.plugins[name] = plugin
        self.status[name] = "ok"

    def check(self) -> None:
        """Every hook implemented by a plugin must be a known hook."""
        try:
            self.pm.check_pending()
        except pluggy.PluginValidationError as exc:
            raise PluginError(f"{exc}; known hooks: "
                              f"{', '.join(n for n in dir(hookspecs) if n.startswith('rosa_'))}") from None

    def watch(self, watchdog: Watchdog | None, budget: float = 0.0, slow_budget: float = 0.0,
              own: dict[str, float] | None = None) -> None:
        """Run the loop's hook calls through ``watchdog`` (None: inline, unwatched); ``own``:
        the plugins that asked for a longer budget of their own (``rosa_call_budget``)."""
        self.watchdog, self.budget, self.slow_budget = watchdog, budget, slow_budget
        self.own_budgets = dict(own or {})

    def fail(self, name: str, where: str, exc: BaseException | str) -> None:
        """Isolate a plugin whose code raised (or overran): report it once, skip it from now on."""
        if name in self.failed:
            return
        self.failed.add(name)
        message = exc if isinstance(exc, str) else f"{type(exc).__name__}: {exc}"
        self.status[name] = f"failed in {where}: {message}"
        self.trace.emit("plugin", name, status="failed", where=where, message=message)

    def _impls(self, hook: str, only: str | None = None, include_failed: bool = False) -> Iterator[Any]:
        for impl in getattr(self.pm.hook, hook).get_hookimpls():   # registration order
            if impl.plugin_name in self.failed and not include_failed:
                continue
            if only is not None and impl.plugin_name != only:
                continue
            yield impl

    def call_each(self, hook: str, include_failed: bool = False, context: Any = None,
                  **kwargs: Any) -> list[tuple[str, Any]]:
        """Call every live plugin's implementation of ``hook`` in registration order
        (``include_failed``: the failed ones too, as ``rosa_stop`` must); ``context``:
        a function of the plugin name giving its ``context`` argument."""
        calls: list[Call] = []
        for impl in self._impls(hook, include_failed=include_failed):
            kw = kwargs if context is None else {**kwargs, "context": context(impl.plugin_name)}
            calls.append((impl.plugin_name, impl.function, [kw[a] for a in impl.argnames]))
        return self._run(hook, calls)

    def _run(self, hook: str, calls: list[Call], where: str | None = None) -> list[tuple[str, Any]]:
        """Make the calls (through the watchdog for the loop's hooks) and deal with what
        each did: a result, an exception (the plugin fails), an overrun (it fails and the
        robot stops) or an exit request (raised once every call has been made); ``where``:
        what the trace names for ``hook`` (a subscriber's function)."""
        where = where or hook
        watchdog = self.watchdog if hook in WATCHED else None
        default = self.slow_budget if hook in SLOW else self.budget

        def budget_of(name: str) -> float:
            return max(self.own_budgets.get(name, 0.0), default)

        if watchdog is not None:
            outcomes = watchdog.run(calls, budget_of)
        else:
            outcomes = [call_inline(c) for c in calls]
        results, exit_request, overran = [], None, []
        for o in outcomes:
            if o.ok:
                results.append((o.name, o.value))
            elif o.overran:
                self.fail(o.name, where, f"{where} took more than {budget_of(o.name):g} s")
                overran.append(o.name)
            elif isinstance(o.value, Exception):
                self.fail(o.name, where, o.value)
            elif isinstance(o.value, KeyboardInterrupt) and watchdog is None:
                raise o.value      # on the caller's thread it may be the user's Ctrl-C
            elif exit_request is None:
                exit_request = ExitRequest(o.name, where, o.value)
        if overran and hook != "rosa_emergency_stop":
            self.emergency_stop(f"plugin '{overran[0]}' did not return from {where} "
                                f"within {budget_of(overran[0]):g} s")
        if exit_request is not None:
            raise exit_request
        return results

    def emergency_stop(self, reason: str) -> None:
        """Every plugin that moves something stops it now (the robot aborts its queue),
        failed plugins too; the trace says why."""
        self.trace.emit("error", "engine", message=f"emergency stop: {reason}")
        self.call_each("rosa_emergency_stop", include_failed=True, reason=reason)

    def call_strict(self, name: str, hook: str, **kwargs: Any) -> list[Any]:
        """Call one plugin's hook while loading; its exception is a load error, not isolation."""
        out = []
        for impl in self._impls(hook, only=name):
            try:
                out.append(impl.function(*[kwargs[a] for a in impl.argnames]))
            except PluginError as exc:
                raise PluginError(f"plugin '{name}': {exc}") from None
            except Exception as exc:
                raise PluginError(f"plugin '{name}' raised {type(exc).__name__} in {hook}: {exc}") from None
        return out

    def implements(self, name: str, hook: str) -> bool:
        return any(True for _ in self._impls(hook, only=name))

    def subscribe(self, bus: Any) -> None:
        """Subscribe each live plugin to the topics its ``rosa_subscriptions`` names: a
        ``{topic: fn(message)}`` hands each message to its function, a list of topics to
        ``rosa_message``; either way through :meth:`_run`, so the watchdog covers them."""
        for name, result in self.call_each("rosa_subscriptions"):
            if isinstance(result, Mapping):
                if self.implements(name, "rosa_message"):
                    raise PluginError(f"plugin '{name}': rosa_message would never run, since "
                                      f"rosa_subscriptions gives a function per topic; hand "
                                      f"its work to those functions, or return a list of topics")
                for topic, fn in result.items():
                    if not callable(fn):
                        raise PluginError(f"plugin '{name}': rosa_subscriptions gives "
                                          f"{type(fn).__name__} for topic '{topic}', not a "
                                          f"function of the message")
                    bus.subscribe(topic, self._deliverer(name, fn, topic))
            else:
                for topic in result or ():
                    bus.subscribe(topic, self._deliverer(name, None, topic))

    def _deliverer(self, name: str, fn: Callable[[Any], None] | None, topic: str):
        """A bus subscriber that hands messages to ``fn`` of plugin ``name`` (None: to its
        ``rosa_message``), on the watchdog's worker as the hook itself."""
        impls = list(self._impls("rosa_message", only=name)) if fn is None else []
        where = None if fn is None else f"rosa_subscriptions ({topic}: {getattr(fn, '__name__', fn)})"

        def deliver(topic: str, message: Any) -> None:
            if name in self.failed:
                return
            if fn is not None:
                self._run("rosa_message", [(name, fn, [message])], where)
                return
            kwargs = {"topic": topic, "message": message}
            self._run("rosa_message", [(name, impl.function, [kwargs[a] for a in impl.argnames])
                                       for impl in impls])

        return deliver

    def culprit(self, exc: BaseException) -> tuple[str, str] | None:
        """The plugin whose code raised ``exc`` outside a hook (in an action, a condition
        or a tree node), and the function: the innermost frame of the traceback that runs
        on one of this host's plugin objects, or in a plugin's own package."""
        plugins = {n: p for n, p in self.plugins.items()
                   if not type(p).__module__.startswith(ENGINE_PACKAGE)}   # not the core's
        by_id = {id(p): n for n, p in plugins.items()}
        packages: dict[str, str] = {}
        for n, p in plugins.items():
            module = type(p).__module__
            packages.setdefault(module.rpartition(".")[0] or module, n)
        frames = []
        tb = exc.__traceback__
        while tb is not None:
            frames.append(tb.tb_frame)
            tb = tb.tb_next
        for frame in reversed(frames):
            where = f"{frame.f_globals.get('__name__', '?')}.{frame.f_code.co_qualname}"
            for value in frame.f_locals.values():
                if id(value) in by_id and value is plugins[by_id[id(value)]]:
                    return by_id[id(value)], where
            module = frame.f_globals.get("__name__", "")
            for package, n in packages.items():
                if module == package or module.startswith(package + "."):
                    return n, where
        return None



def plugin_commands(trace: Trace) -> dict[str, Any]:
    """``rosa-engine`` subcommands offered by installed plugins (``rosa_cli_commands``)."""
    host = PluginHost(trace)
    for name, ep in installed_plugins().items():
        try:
            host.add(name, ep.load()())
        except Exception:  # a broken installed plugin must not break the other commands
            continue
    commands: dict[str, Any] = {}
    for _, result in host.call_each("rosa_cli_commands"):
        commands.update(result or {})
    return commands

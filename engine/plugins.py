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
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pluggy

from . import hookspecs
from .errors import PluginError
from .runtime import Runtime
from .schema import suggest
from .trace import Trace

ENTRY_POINT_GROUP = "rosa.plugins"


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
    """What a plugin is handed in ``rosa_configure`` and ``rosa_start``."""

    name: str
    runtime: Runtime
    base: Path = Path(".")   # the workstation file's folder: relative config paths start here

    def path(self, value: str) -> Path:
        """A path from the plugin's config, relative to the workstation file."""
        p = Path(value).expanduser()
        return p if p.is_absolute() else (self.base / p).resolve()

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

    def raise_event(self, name: str, data: Any = None) -> None:
        self.runtime.raise_event(name, data)

    def log(self, text: str) -> None:
        self.runtime.trace.emit("log", f"plugin:{self.name}", text=text)


class PluginHost:
    """The plugins of one workstation; never shared between workstations."""

    def __init__(self, trace: Trace) -> None:
        self.trace = trace
        self.pm = pluggy.PluginManager(hookspecs.PROJECT)
        self.pm.add_hookspecs(hookspecs)
        self.plugins: dict[str, Any] = {}
        self.status: dict[str, str] = {}   # name -> "ok" | "failed: ..."
        self.failed: set[str] = set()

    def add(self, name: str, plugin: Any) -> None:
        if name in self.plugins:
            raise PluginError(f"two plugins are named '{name}'; give one a different 'name'")
        try:
            self.pm.register(plugin, name=name)
        except pluggy.PluginValidationError as exc:
            raise PluginError(f"plugin '{name}' is not valid: {exc}") from None
        self.plugins[name] = plugin
        self.status[name] = "ok"

    def check(self) -> None:
        """Every hook implemented by a plugin must be a known hook."""
        try:
            self.pm.check_pending()
        except pluggy.PluginValidationError as exc:
            raise PluginError(f"{exc}; known hooks: "
                              f"{', '.join(n for n in dir(hookspecs) if n.startswith('rosa_'))}") from None

    def fail(self, name: str, where: str, exc: BaseException) -> None:
        """Isolate a plugin whose code raised: report it once, skip it from now on."""
        if name in self.failed:
            return
        self.failed.add(name)
        message = f"{type(exc).__name__}: {exc}"
        self.status[name] = f"failed in {where}: {message}"
        self.trace.emit("plugin", name, status="failed", where=where, message=message)

    def _impls(self, hook: str, only: str | None = None, include_failed: bool = False) -> Iterator[Any]:
        for impl in getattr(self.pm.hook, hook).get_hookimpls():   # registration order
            if impl.plugin_name in self.failed and not include_failed:
                continue
            if only is not None and impl.plugin_name != only:
                continue
            yield impl

    def call_each(self, hook: str, include_failed: bool = False, **kwargs: Any) -> list[tuple[str, Any]]:
        """Call every live plugin's implementation of ``hook`` in registration order
        (``include_failed``: the failed ones too, as ``rosa_stop`` must)."""
        results = []
        for impl in self._impls(hook, include_failed=include_failed):
            try:
                result = impl.function(*[kwargs[a] for a in impl.argnames])
            except Exception as exc:
                self.fail(impl.plugin_name, hook, exc)
                continue
            results.append((impl.plugin_name, result))
        return results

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

    def deliverer(self, name: str):
        """A bus subscriber that hands messages to plugin ``name``'s ``rosa_message``."""
        impls = list(self._impls("rosa_message", only=name))

        def deliver(topic: str, message: Any) -> None:
            if name in self.failed:
                return
            for impl in impls:
                kwargs = {"topic": topic, "message": message}
                try:
                    impl.function(*[kwargs[a] for a in impl.argnames])
                except Exception as exc:
                    self.fail(name, "rosa_message", exc)

        return deliver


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

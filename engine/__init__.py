"""RoSA engine core: messages, bus, clock, YAML behaviours, plugin host, loop.

Nothing in this package imports a plugin; modalities arrive through the hooks in
:mod:`rosa.engine.hookspecs`.
"""

__version__ = "0.1.0"

from .hookspecs import PluginContext, Subscriber, hookimpl  # noqa: E402  (what plugins import)

__all__ = ["PluginContext", "Subscriber", "hookimpl", "__version__"]

"""RoSA engine core: messages, bus, clock, YAML behaviours, plugin host, loop.

Nothing in this package imports a plugin; modalities arrive through the hooks in
:mod:`rosa.engine.hookspecs`.
"""

# Importing the folder by its own name (``import engine.x`` from the repository root) would load a
# second copy of every class, which the engine's checks then refuse as "carries Say, got Say".
if not __name__.startswith("rosa."):
    raise ImportError(
        f"the folder {__path__[0]} was imported as {__name__!r}; import it as 'rosa.engine' "
        "(for example 'from rosa.engine.messages import ...'), which ./setup.sh installs "
        "(./setup.sh --test: editable, for working on it)"
    )

__version__ = "0.1.0"

from .hookspecs import PluginContext, Subscriber, hookimpl  # noqa: E402  (what plugins import)

__all__ = ["PluginContext", "Subscriber", "hookimpl", "__version__"]

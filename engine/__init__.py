"""RoSA engine core: messages, bus, clock, YAML behaviours, plugin host, loop.

Nothing in this package imports a plugin; modalities arrive through the hooks in
:mod:`rosa.engine.hookspecs`.
"""

__version__ = "0.1.0"

from .hookspecs import hookimpl  # noqa: E402  (the marker plugins decorate with)

__all__ = ["hookimpl", "__version__"]

"""Modality plugins for the RoSA engine (face, speech, gesture, robot, ...).

Each subpackage holds one modality and reaches the engine only through the hooks in
``rosa.engine.hookspecs``; the engine never imports anything from here.
"""

# Importing the folder by its own name (``import plugins.x`` from the repository root) would load a
# second copy of every class, which the engine's checks then refuse as "carries Say, got Say".
if not __name__.startswith("rosa."):
    raise ImportError(
        f"the folder {__path__[0]} was imported as {__name__!r}; import it as 'rosa.plugins' "
        "(for example 'from rosa.plugins.cubes.plugin import ...'), which ./setup.sh installs "
        "(./setup.sh --test: editable, for working on it)"
    )

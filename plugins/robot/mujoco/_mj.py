"""Import mujoco with an offscreen OpenGL platform if there is one, and without if not.

``MUJOCO_GL`` defaults to ``egl`` (headless rendering).  Where the platform it names cannot be
loaded (``MUJOCO_GL=osmesa`` without libOSMesa, say), mujoco's import itself fails in PyOpenGL;
then mujoco is imported again with rendering disabled, so the physics still runs, and
:data:`GL_PROBLEM` says why pictures cannot be made.
"""

from __future__ import annotations

import os
import sys

os.environ.setdefault("MUJOCO_GL", "egl")
GL_PROBLEM = ""
"""Why mujoco's OpenGL platform could not be loaded ("" if it could)."""

try:
    import mujoco
except ModuleNotFoundError:
    raise
except Exception as exc:       # PyOpenGL raises AttributeError and others, not ImportError
    GL_PROBLEM = f"MUJOCO_GL={os.environ.get('MUJOCO_GL')}: {type(exc).__name__}: {exc}"
    for name in [n for n in sys.modules if n.split(".")[0] in ("mujoco", "OpenGL")]:
        del sys.modules[name]
    os.environ["MUJOCO_GL"] = "disable"
    import mujoco

__all__ = ["GL_PROBLEM", "mujoco"]

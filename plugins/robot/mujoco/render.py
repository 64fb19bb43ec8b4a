"""Pictures of the simulation from the model's cameras, rendered offscreen.

Cameras (table frame): ``table_top`` looks straight down on the table, image up = table +y
(towards the robot); ``overview`` looks at the table obliquely from the user's side.
Offscreen rendering needs an OpenGL platform: EGL (``MUJOCO_GL=egl``, the default set by
:mod:`.model`; Debian packages ``libegl1`` and ``libgl1-mesa-dri``) or OSMesa
(``MUJOCO_GL=osmesa``, package ``libosmesa6``).  Without one, :meth:`Pictures.render` raises a
``RuntimeError`` that says so; it never takes the process down.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from ._mj import GL_PROBLEM, mujoco
from .sim import Sim

HOW = ("offscreen rendering needs EGL (MUJOCO_GL=egl, Debian packages libegl1 and "
       "libgl1-mesa-dri) or OSMesa (MUJOCO_GL=osmesa, package libosmesa6), set before mujoco "
       "is first imported")


class Pictures:
    """Renderers for one simulation, one per image size, made when first asked for."""

    def __init__(self, sim: Sim) -> None:
        self.sim = sim
        self._renderers: dict[tuple[int, int], mujoco.Renderer] = {}

    def render(self, camera: str = "overview", width: int = 640, height: int = 480) -> np.ndarray:
        m = self.sim.model
        if mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, camera) < 0:
            names = [m.camera(i).name for i in range(m.ncam)]
            raise ValueError(f"there is no camera {camera!r}; the cameras are {', '.join(names)}")
        if width > m.vis.global_.offwidth or height > m.vis.global_.offheight:
            raise ValueError(f"pictures can be at most {m.vis.global_.offwidth} x "
                             f"{m.vis.global_.offheight} pixels, asked for {width} x {height}")
        try:
            r = self._renderers.get((width, height))
            if r is None:
                r = self._renderers[(width, height)] = mujoco.Renderer(m, height, width)
            mujoco.mj_kinematics(m, self.sim.data)     # positions only: the physics is untouched
            mujoco.mj_camlight(m, self.sim.data)
            r.update_scene(self.sim.data, camera=camera)
            return r.render().copy()
        except Exception as exc:                  # mujoco.FatalError, GL errors
            why = GL_PROBLEM or f"{type(exc).__name__}: {exc}"
            raise RuntimeError(f"could not render the simulation: {HOW} ({why})") from None

    def save_png(self, path: str | Path, camera: str = "overview", width: int = 800,
                 height: int = 600) -> Path:
        img = self.render(camera, width, height)
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        if not cv2.imwrite(str(path), cv2.cvtColor(img, cv2.COLOR_RGB2BGR)):
            raise RuntimeError(f"could not write {path}")
        return path

    def close(self) -> None:
        for r in self._renderers.values():
            r.close()
        self._renderers.clear()

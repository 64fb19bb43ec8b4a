"""The running simulation: what can be read from it and how the controller drives it.

Everything here is in the table frame (= MuJoCo world), metres and radians.  The arm is
driven through position actuators with velocity feed-forward: the control of joint ``i`` is
``q_des + (kv / kp) * qd_des``, so the actuator force is ``kp (q_des - q) + kv (qd_des - qd)``.
The gripper's control is the target half-opening of the fingers (0 .. 0.08 m).
"""

from __future__ import annotations

import math

import numpy as np

from ._mj import mujoco as mj
from .model import Built, initial_state

HALF_CUBE = 0.025


def yaw_of(rot: np.ndarray) -> float:
    """Yaw of a cube (radians in (-pi/4, pi/4]) from its rotation matrix, whichever face is up."""
    axes = rot.T                                       # the cube's axes in the world
    a = min(axes, key=lambda v: abs(v[2]))             # the most horizontal one
    yaw = math.atan2(a[1], a[0])
    return (yaw + math.pi / 4) % (math.pi / 2) - math.pi / 4


class Sim:
    """Model, data and the addresses the backend reads and writes."""

    def __init__(self, built: Built) -> None:
        self.built = built
        self.model = built.model
        self.data = initial_state(built)
        m = self.model
        self.dt = float(m.opt.timestep)
        self.arm_qpos = np.array([m.joint(f"joint{i + 1}").qposadr[0] for i in range(6)])
        self.arm_qvel = np.array([m.joint(f"joint{i + 1}").dofadr[0] for i in range(6)])
        self.finger_qpos = np.array([m.joint(f"finger_{s}").qposadr[0] for s in ("left", "right")])
        self.finger_qvel = np.array([m.joint(f"finger_{s}").dofadr[0] for s in ("left", "right")])
        self.kv_over_kp = np.array([-m.actuator_biasprm[i, 2] / m.actuator_gainprm[i, 0]
                                    for i in range(6)])
        self.cube_bodies = {key: m.body(name).id for key, name in built.cubes.items()}
        self.cube_dofs = {key: m.joint(name).dofadr[0] for key, name in built.cubes.items()}
        self.tcp_site = m.site("tcp").id
        self.pad_geoms = (m.geom("pad_left").id, m.geom("pad_right").id)
        self.cube_of_body = {b: key for key, b in self.cube_bodies.items()}
        self.grip_target = float(self.data.ctrl[6])
        self._acc = np.zeros(m.nv)
        self._torque = np.zeros(m.nv)

    # --- reading -------------------------------------------------------------------------
    @property
    def time(self) -> float:
        return float(self.data.time)

    def q(self) -> np.ndarray:
        return self.data.qpos[self.arm_qpos].copy()

    def qd(self) -> np.ndarray:
        return self.data.qvel[self.arm_qvel].copy()

    def finger(self) -> float:
        """Current half-opening of the fingers (m)."""
        return float(self.data.qpos[self.finger_qpos].mean())

    def finger_speed(self) -> float:
        return float(np.abs(self.data.qvel[self.finger_qvel]).max())

    def tcp(self) -> tuple[np.ndarray, np.ndarray]:
        """TCP position and rotation matrix."""
        return (self.data.site_xpos[self.tcp_site].copy(),
                self.data.site_xmat[self.tcp_site].reshape(3, 3).copy())

    def cube(self, key: int) -> tuple[np.ndarray, np.ndarray]:
        """Centre and rotation matrix of cube ``key`` (its id in the scene file)."""
        b = self.cube_bodies[key]
        return self.data.xpos[b].copy(), self.data.xmat[b].reshape(3, 3).copy()

    def cubes(self) -> dict[int, np.ndarray]:
        return {key: self.data.xpos[b].copy() for key, b in self.cube_bodies.items()}

    def cube_speed(self, key: int) -> float:
        a = self.cube_dofs[key]
        return float(np.linalg.norm(self.data.qvel[a:a + 3]))

    def at_rest(self) -> bool:
        """Nothing moves (arm, fingers, cubes) faster than a fraction of a mm/s."""
        return bool(np.abs(self.data.qvel).max() < 2e-4)

    def in_hand(self, key: int) -> bool:
        """Whether cube ``key`` sits between the finger pads."""
        p, rot = self.tcp()
        c, _ = self.cube(key)
        local = rot.T @ (c - p)
        return bool(abs(local[0]) < 0.02 and abs(local[1]) < 0.012 and abs(local[2]) < 0.02)

    def between_fingers(self) -> int | None:
        """The cube between the finger pads, if any."""
        for key in self.cube_bodies:
            if self.in_hand(key):
                return key
        return None

    def gripped(self) -> int | None:
        """The cube (its id) both finger pads touch (the one the gripper holds), if any."""
        d, m = self.data, self.model
        touched: dict[int, set[int]] = {}
        for i in range(d.ncon):
            g1, g2 = int(d.contact[i].geom1), int(d.contact[i].geom2)
            for pad, other in ((g1, g2), (g2, g1)):
                key = self.cube_of_body.get(int(m.geom_bodyid[other]))
                if pad in self.pad_geoms and key is not None:
                    touched.setdefault(key, set()).add(pad)
        return next((k for k, pads in touched.items() if len(pads) == 2), None)

    # --- driving -------------------------------------------------------------------------
    def command(self, q: np.ndarray, qd: np.ndarray | None = None,
                qdd: np.ndarray | None = None) -> None:
        """Arm set point for the next steps, with velocity and acceleration feed-forward.

        The acceleration feed-forward is ``M(q) qdd`` (the arm's joint-space inertia, from
        the last step) applied as a joint torque, so the arm keeps up when it speeds up and
        slows down instead of lagging and overshooting."""
        self.data.ctrl[:6] = q if qd is None else q + self.kv_over_kp * qd
        self._acc[:] = 0.0
        if qdd is not None:
            self._acc[self.arm_qvel] = qdd
            mj.mj_mulM(self.model, self.data, self._torque, self._acc)
            self.data.qfrc_applied[self.arm_qvel] = self._torque[self.arm_qvel]
        else:
            self.data.qfrc_applied[self.arm_qvel] = 0.0

    def grip(self, half_opening: float) -> None:
        self.grip_target = min(0.08, max(0.0, half_opening))
        self.data.ctrl[6] = self.grip_target

    def step(self) -> None:
        mj.mj_step(self.model, self.data)

    def skip(self, n: int) -> None:
        """Let ``n`` steps of time pass without integrating (everything is at rest)."""
        self.data.time += n * self.dt

"""Kinematics of a UR5e-class arm: DH forward kinematics and analytic inverse kinematics.

Frames and units: metres and radians.  The *base frame* is the UR base frame (DH frame 0):
origin on the mounting surface on the base axis, z up, x along the arm's zero direction.  The
*table frame* (= MuJoCo world frame) relates to it by the scene's ``robot_base`` pose
(:class:`~rosa.plugins.scene.grid.Pose2D`, base on the table top).  The *flange* is DH frame 6;
the *TCP* is ``tool_length`` along the flange's z axis, between the gripper's finger pads.

A *top-down grasp* points the tool z axis straight down (table -z).  Its *yaw* ``psi`` (table
frame, radians) turns the tool about the vertical: tool x = (cos psi, sin psi, 0), and the
fingers, which slide along tool y, close along (sin psi, -cos psi, 0); at yaw 0 they close
along the table's y axis.  A cube's faces are 90 degrees apart, so yaws psi + k*pi/2 grip the
same cube and psi + pi grips it on the same two faces.

The inverse kinematics is the closed form of Hawkins, "Analytic inverse kinematics for the
Universal Robots UR-5/UR-10 arms" (2013): up to eight solutions, of which :func:`ArmIK.solve`
keeps the elbow-up ones within the joint limits (and without a joint under the table top),
and returns the one nearest the current configuration (each angle moved by whole turns to lie
nearest the current one).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# UR5e published DH parameters (metres, radians).
D = (0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996)
A = (0.0, -0.425, -0.3922, 0.0, 0.0, 0.0)
ALPHA = (math.pi / 2, 0.0, 0.0, math.pi / 2, -math.pi / 2, 0.0)
LIMIT = 2 * math.pi                      # +-360 degrees on every joint
VELOCITY = (math.pi,) * 6                # UR5e: 180 deg/s on every joint (data sheet)
ACCELERATION = (8.0,) * 6                # rad/s^2, a moderate UR programme value

HOME = np.radians([-200.0, -110.0, 100.0, -80.0, -90.0, -20.0])
"""Ready pose: tool down, wrist over the middle of the table (the scene's base yaw -90)."""
SLEEP = np.radians([-185.0, -120.0, 90.0, -60.0, -90.0, -5.0])
"""Idling pose: tool down, high (TCP about 0.43 m) over the far side of the table."""


def dh(theta: float, i: int) -> np.ndarray:
    """4x4 DH transform of joint ``i`` (0-based) at angle ``theta``."""
    ct, st = math.cos(theta), math.sin(theta)
    ca, sa = math.cos(ALPHA[i]), math.sin(ALPHA[i])
    return np.array([[ct, -st * ca, st * sa, A[i] * ct],
                     [st, ct * ca, -ct * sa, A[i] * st],
                     [0.0, sa, ca, D[i]],
                     [0.0, 0.0, 0.0, 1.0]])


def forward(q: np.ndarray) -> list[np.ndarray]:
    """Frames 1..6 (flange last) in the base frame for joint vector ``q``."""
    t = np.eye(4)
    frames = []
    for i in range(6):
        t = t @ dh(float(q[i]), i)
        frames.append(t)
    return frames


def top_down(xyz: np.ndarray, psi: float) -> np.ndarray:
    """4x4 pose, tool z down, yaw ``psi`` about the vertical, at ``xyz`` (any frame, z up)."""
    c, s = math.cos(psi), math.sin(psi)
    m = np.eye(4)
    m[:3, :3] = [[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, -1.0]]
    m[:3, 3] = xyz
    return m


def analytic(t06: np.ndarray) -> list[np.ndarray]:
    """Every joint solution (angles in (-pi, pi]) putting the flange at pose ``t06``."""
    d4, d6 = D[3], D[5]
    a2, a3 = A[1], A[2]
    p05 = t06 @ np.array([0.0, 0.0, -d6, 1.0])
    r = math.hypot(p05[0], p05[1])
    if r < d4 + 1e-9:
        return []
    psi = math.atan2(p05[1], p05[0])
    phi = math.acos(d4 / r)
    t60 = np.linalg.inv(t06)
    sols = []
    for th1 in (psi + phi + math.pi / 2, psi - phi + math.pi / 2):
        s1, c1 = math.sin(th1), math.cos(th1)
        c5 = (t06[0, 3] * s1 - t06[1, 3] * c1 - d4) / d6
        if abs(c5) > 1.0 + 1e-9:
            continue
        for th5 in (math.acos(max(-1.0, min(1.0, c5))), -math.acos(max(-1.0, min(1.0, c5)))):
            s5 = math.sin(th5)
            if abs(s5) < 1e-7:
                th6 = 0.0                                  # wrist singular: any th6 will do
            else:
                th6 = math.atan2((-t60[1, 0] * s1 + t60[1, 1] * c1) / s5,
                                 (t60[0, 0] * s1 - t60[0, 1] * c1) / s5)
            t14 = np.linalg.inv(dh(th1, 0)) @ t06 @ np.linalg.inv(dh(th5, 4) @ dh(th6, 5))
            p13 = t14 @ np.array([0.0, -d4, 0.0, 1.0]) - np.array([0.0, 0.0, 0.0, 1.0])
            n13 = math.hypot(p13[0], p13[1])
            c3 = (n13 ** 2 - a2 ** 2 - a3 ** 2) / (2 * a2 * a3)
            if abs(c3) > 1.0:
                continue
            for th3 in (math.acos(c3), -math.acos(c3)):
                th2 = -math.atan2(p13[1], -p13[0]) + math.asin(a3 * math.sin(th3) / n13)
                t34 = np.linalg.inv(dh(th3, 2)) @ np.linalg.inv(dh(th2, 1)) @ t14
                th4 = math.atan2(t34[1, 0], t34[0, 0])
                q = np.array([th1, th2, th3, th4, th5, th6])
                sols.append(np.arctan2(np.sin(q), np.cos(q)))
    return sols


def _nearest_turn(q: np.ndarray, ref: np.ndarray) -> np.ndarray | None:
    """``q`` with each angle moved by whole turns nearest ``ref``, or None off the limits."""
    out = q + 2 * math.pi * np.round((ref - q) / (2 * math.pi))
    out = np.where(out > LIMIT, out - 2 * math.pi, out)
    out = np.where(out < -LIMIT, out + 2 * math.pi, out)
    return out if np.all(np.abs(out) <= LIMIT + 1e-9) else None


def elbow_up(q: np.ndarray) -> bool:
    """Whether the elbow lies above the line from shoulder to wrist."""
    f = forward(q)
    s, e, w = f[0][:3, 3], f[1][:3, 3], f[2][:3, 3]
    v = w - s
    n = float(v @ v)
    if n < 1e-12:
        return False
    rel = e - s
    perp = rel - (rel @ v) / n * v
    return bool(perp[2] > 0.0)


@dataclass
class ArmIK:
    """Top-down inverse kinematics for an arm standing at ``base`` (4x4, base -> table).

    ``tool_length``: flange to TCP (metres).  ``min_radius``: the TCP keeps this far from the
    base axis horizontally, so the wrist does not hit the base column.  ``floor``: lowest
    height (table metres) any joint centre may take.
    """

    base: np.ndarray
    tool_length: float
    min_radius: float = 0.18
    floor: float = 0.04

    def __post_init__(self) -> None:
        self._inv = np.linalg.inv(self.base)
        self._tool = np.eye(4)
        self._tool[2, 3] = self.tool_length
        self._tool_inv = np.linalg.inv(self._tool)

    def tcp(self, q: np.ndarray) -> np.ndarray:
        """TCP pose (4x4) in the table frame for joints ``q``."""
        return self.base @ forward(q)[5] @ self._tool

    def reachable(self, target_xyz: tuple[float, float, float], yaw: float = 0.0,
                  current: np.ndarray | None = None) -> bool:
        """Whether a top-down grasp with TCP at ``target_xyz`` (table metres) has a solution."""
        return self.solve(target_xyz, yaw, current) is not None

    def solve(self, target_xyz: tuple[float, float, float] | np.ndarray, yaw: float,
              current: np.ndarray | None = None) -> np.ndarray | None:
        """Joints putting the TCP at ``target_xyz`` (table metres), tool down, table yaw ``yaw``.

        Of the elbow-up solutions within the limits, the one nearest ``current`` (default
        :data:`HOME`); None when there is none (out of reach, too close to the base).
        """
        ref = HOME if current is None else np.asarray(current, dtype=float)
        target = np.asarray(target_xyz, dtype=float)
        local = self._inv @ np.append(target, 1.0)
        if math.hypot(local[0], local[1]) < self.min_radius:
            return None
        t06 = self._inv @ top_down(target, yaw) @ self._tool_inv
        best, best_cost = None, math.inf
        for sol in analytic(t06):
            q = _nearest_turn(sol, ref)
            if q is None or not elbow_up(q):
                continue
            frames = forward(q)
            if min((self.base @ f)[2, 3] for f in frames[1:5]) < self.floor:
                continue
            err = np.linalg.norm(self.tcp(q)[:3, 3] - target)
            if err > 1e-6:
                continue
            cost = float(np.sum(np.abs(q - ref)) + 0.5 * abs(q[3] - ref[3]))
            if cost < best_cost:
                best, best_cost = q, cost
        return best

    def solve_yaws(self, target_xyz: tuple[float, float, float] | np.ndarray, yaws: list[float],
                   current: np.ndarray | None = None) -> tuple[np.ndarray, float] | None:
        """The first yaw of ``yaws`` that solves, tried in order of the joint motion it needs."""
        ref = HOME if current is None else np.asarray(current, dtype=float)
        found = []
        for yaw in yaws:
            q = self.solve(target_xyz, yaw, ref)
            if q is not None:
                found.append((float(np.max(np.abs(q - ref))), q, yaw))
        if not found:
            return None
        found.sort(key=lambda f: f[0])
        return found[0][1], found[0][2]

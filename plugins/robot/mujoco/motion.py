"""Joint trajectories: a polyline of joint vectors run with a minimum-jerk profile.

A :class:`Path` holds knots ``q_0 .. q_n`` (radians, one row per joint vector), spaced evenly
in the path parameter ``s`` in [0, 1].  Two knots are a joint-space move; many knots, each an
IK solution of a point on a straight line, are a Cartesian move.  ``s(t)`` follows the
minimum-jerk profile ``10 u^3 - 15 u^4 + 6 u^5`` (``u = t / T``), so velocity and acceleration
start and end at zero.  :func:`duration` picks ``T`` (seconds) from the joints' velocity and
acceleration limits scaled by the speed fraction, and for Cartesian moves from a tool speed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import kinematics as kin

PEAK_VELOCITY = 1.875        # max of ds/du of the minimum-jerk profile
PEAK_ACCELERATION = 5.7735   # max of d2s/du2
TOOL_SPEED = 0.5             # m/s at speed 1.0
MIN_DURATION = 0.2           # s


def min_jerk(u: float) -> tuple[float, float, float]:
    """Profile value and its first and second derivatives by ``u``, at ``u`` in [0, 1]."""
    u = min(1.0, max(0.0, u))
    return (u ** 3 * (10 - 15 * u + 6 * u * u), 30 * u * u * (1 - u) ** 2,
            60 * u * (1 - u) * (1 - 2 * u))


@dataclass(frozen=True)
class Path:
    """Knots (n x 6) and the duration (s) to run them."""

    knots: np.ndarray
    duration: float

    @property
    def end(self) -> np.ndarray:
        return self.knots[-1]

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Joint positions, velocities and accelerations ``t`` seconds after the start."""
        p, dp, ddp = min_jerk(t / self.duration)
        n = len(self.knots) - 1
        if n == 0:
            return self.knots[0].copy(), np.zeros(6), np.zeros(6)
        x = p * n
        k = min(int(x), n - 1)
        step = self.knots[k + 1] - self.knots[k]
        return (self.knots[k] + (x - k) * step, step * n * dp / self.duration,
                step * n * ddp / self.duration ** 2)


def duration(knots: np.ndarray, speed: float, length: float = 0.0) -> float:
    """Shortest minimum-jerk time for ``knots`` within the joint limits at ``speed``.

    ``length``: the tool's path length (m) of a Cartesian move, held to the tool speed.
    """
    knots = np.asarray(knots, dtype=float)
    if len(knots) < 2:
        return MIN_DURATION
    steps = np.abs(np.diff(knots, axis=0))
    n = len(steps)
    vel = np.asarray(kin.VELOCITY) * speed
    acc = np.asarray(kin.ACCELERATION) * speed
    t_vel = float(np.max(PEAK_VELOCITY * n * steps.max(axis=0) / vel))
    t_acc = float(np.max(np.sqrt(PEAK_ACCELERATION * steps.sum(axis=0) / acc)))
    t_tool = PEAK_VELOCITY * length / (TOOL_SPEED * speed)
    return max(MIN_DURATION, t_vel, t_acc, t_tool)


def joint_move(q0: np.ndarray, q1: np.ndarray, speed: float) -> Path:
    knots = np.array([q0, q1], dtype=float)
    return Path(knots, duration(knots, speed))


def line_points(p0: np.ndarray, p1: np.ndarray, spacing: float = 0.01) -> list[np.ndarray]:
    """Points from ``p0`` to ``p1`` (both included) at most ``spacing`` metres apart."""
    n = max(1, math.ceil(float(np.linalg.norm(p1 - p0)) / spacing))
    return [p0 + (p1 - p0) * i / n for i in range(n + 1)]

"""Motion plans for the robot program's modes, as steps run once per physics step.

A plan is a list of ``(detail, step)``: ``detail`` names the phase for the trace view, and a
step is a generator function that sets the arm's and the gripper's set points and ``yield``s
once per physics step.  Plans are made when an action begins and every IK waypoint is solved
then, so an unreachable target is refused before the arm moves (:class:`PlanError`, one
sentence).  A step may still raise :class:`PlanError` while it runs (a grasp that closed on
nothing, a cube that slipped out of the gripper).

Heights are TCP heights in table metres.  The *safe height* clears the tallest cube on the
table by :data:`CLEARANCE` under whatever hangs below the TCP (a held cube's half, or the
finger pads).  Moves between safe-height waypoints are joint-space; descents and lifts are
straight lines through IK points 1 cm apart.  Gripper yaw: the fingers close along the table's
y axis unless a neighbouring cube stands in the way there (then along x).  A held cube's yaw
and offset in the hand are corrected so it lands square on the grid point; they are measured
again when the final descent starts, because a cube creeps a millimetre or two in the pads
while it is carried (MuJoCo's soft contacts).  The cube is let go half a millimetre above
whatever it will stand on.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator

import numpy as np
from rosa.plugins.scene.grid import Grid

from . import kinematics as kin
from .kinematics import ArmIK
from .model import CUBE_GAP, FINGER_TRAVEL, PAD_HALF
from .motion import Path, duration, joint_move, line_points
from .sim import HALF_CUBE, Sim, yaw_of

Key = int                     # a cube id (its number in the scene file)
Step = Callable[[], Iterator[None]]
CLEARANCE = 0.05         # m between the lowest thing under the TCP and the tallest cube
MIN_SAFE = 0.14          # m, lowest safe TCP height
OPEN = 0.04              # half-opening for approach and release (80 mm)
FINGER_SPEED = 0.12      # m/s per finger
SETTLE = 0.15            # s to dwell before closing / after opening
STOP_DECELERATION = 40.0   # rad/s^2: peak joint deceleration of a stop (see Planner.stop)
MIN_STOP = 0.02          # s: the shortest stop, even from a crawl


class PlanError(Exception):
    """An action that cannot be done; the message is one sentence for the user."""


def wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


class Planner:
    """Plans for one arm; ``speed`` is the fraction of the joints' maximum speed."""

    def __init__(self, sim: Sim, ik: ArmIK, grid: Grid, speed: float) -> None:
        self.sim, self.ik, self.grid, self.speed = sim, ik, grid, speed

    # --- geometry ------------------------------------------------------------------------
    def safe_height(self, exclude: Key | None, holding: bool) -> float:
        tops = [c[2] + HALF_CUBE for k, c in self.sim.cubes().items()
                if k != exclude and c[2] < 0.5 and not self.sim.in_hand(k)]
        below = HALF_CUBE if holding else PAD_HALF[2]
        return max(MIN_SAFE, max(tops, default=0.0) + CLEARANCE + below)

    def _blocked(self, centre: np.ndarray, yaw: float, exclude: Key | None) -> bool:
        """Whether an open finger pad at ``yaw`` would touch another cube around ``centre``."""
        close_dir = np.array([math.sin(yaw), -math.cos(yaw)])
        along = np.array([math.cos(yaw), math.sin(yaw)])
        for k, c in self.sim.cubes().items():
            if k == exclude or self.sim.in_hand(k):
                continue
            d = c[:2] - centre[:2]
            if c[2] + HALF_CUBE < centre[2] - PAD_HALF[2] or c[2] - HALF_CUBE > centre[2] + 0.2:
                continue
            if abs(d @ close_dir) < HALF_CUBE + OPEN + 2 * PAD_HALF[1] + 0.003 and \
                    abs(d @ along) < HALF_CUBE + PAD_HALF[0] + 0.002:
                return True
        return False

    def yaws(self, centre: np.ndarray, face_yaw: float, exclude: Key | None) -> list[float]:
        """Gripper yaws for a cube at ``centre`` whose faces are at ``face_yaw``, best first."""
        y_close = [face_yaw, wrap(face_yaw + math.pi)]
        x_close = [wrap(face_yaw + math.pi / 2), wrap(face_yaw - math.pi / 2)]
        if self._blocked(centre, face_yaw, exclude) and not self._blocked(centre, x_close[0], exclude):
            return x_close + y_close
        return y_close + x_close

    def solve(self, p: np.ndarray, yaws: list[float], q: np.ndarray) -> tuple[np.ndarray, float] | None:
        """IK for the first pair of yaws (same closing axis) that has a solution."""
        for pair in (yaws[:2], yaws[2:]):
            found = self.ik.solve_yaws(p, pair, q)
            if found is not None:
                return found
        return None

    def line(self, q0: np.ndarray, p0: np.ndarray, p1: np.ndarray, yaw: float,
             yaw1: float | None = None) -> Path | None:
        """A straight TCP line from ``p0`` (joints ``q0``) to ``p1``, turning to ``yaw1``."""
        knots = [q0]
        points = line_points(p0, p1)
        turn = 0.0 if yaw1 is None else wrap(yaw1 - yaw)
        for i, p in enumerate(points[1:], 1):
            q = self.ik.solve(p, yaw + turn * i / (len(points) - 1), knots[-1])
            if q is None or np.max(np.abs(q - knots[-1])) > 0.3:
                return None
            knots.append(q)
        arr = np.array(knots)
        return Path(arr, duration(arr, self.speed, float(np.linalg.norm(p1 - p0))))

    def transit(self, q0: np.ndarray, q1: np.ndarray, z_safe: float) -> list[Path]:
        """Joint moves from ``q0`` to ``q1`` that keep the TCP at least near ``z_safe``."""
        path = joint_move(q0, q1, self.speed)
        low = min(self.ik.tcp(path.at(path.duration * i / 24)[0])[2, 3] for i in range(25))
        if low > z_safe - 0.01:
            return [path]
        mid_q = path.at(path.duration / 2)[0]
        p = self.ik.tcp(mid_q)[:3, 3]
        p[2] = z_safe + (z_safe - low)
        yaw = math.atan2(self.ik.tcp(q1)[1, 0], self.ik.tcp(q1)[0, 0])
        via = self.ik.solve(p, yaw, mid_q)
        if via is None:
            return [path]
        return [joint_move(q0, via, self.speed), joint_move(via, q1, self.speed)]

    def rise(self, q: np.ndarray, z_safe: float) -> tuple[list[Path], np.ndarray]:
        """A straight lift to ``z_safe`` if the TCP is below it (an empty list if not)."""
        t = self.ik.tcp(q)
        if t[2, 3] >= z_safe - 0.005:
            return [], q
        p0 = t[:3, 3]
        up = self.line(q, p0, np.array([p0[0], p0[1], z_safe]), math.atan2(t[1, 0], t[0, 0]))
        return ([up], up.end) if up is not None else ([], q)

    # --- steps ---------------------------------------------------------------------------
    def follow(self, path: Path, holding: Key | None = None) -> Step:
        def run() -> Iterator[None]:
            t0 = self.sim.time
            n = 0
            while True:
                t = self.sim.time - t0
                self.sim.command(*path.at(t))
                if holding is not None and n % 25 == 0 and not self.sim.in_hand(holding):
                    raise PlanError("the cube slipped out of the gripper")
                if t >= path.duration:
                    return
                n += 1
                yield
        return run

    def wait(self, seconds: float) -> Step:
        def run() -> Iterator[None]:
            t0 = self.sim.time
            while self.sim.time - t0 < seconds:
                yield
        return run

    def grip(self, target: float, on_nothing: str | None = None) -> Step:
        """Open to ``target``, or close until the fingers stall on a cube and squeeze it.

        Closing with nothing between the fingers raises ``on_nothing`` if given."""
        def run() -> Iterator[None]:
            sim = self.sim
            closing = target < sim.finger() - 1e-3
            ctrl, t0 = sim.grip_target, sim.time
            rate = FINGER_SPEED * sim.dt
            while True:
                ctrl = max(target, ctrl - rate) if closing else min(target, ctrl + rate)
                sim.grip(ctrl)
                elapsed = sim.time - t0
                if closing and elapsed > 0.05 and sim.finger_speed() < 0.002 \
                        and ctrl < sim.finger() - 0.004 and sim.finger() > 0.005:
                    sim.grip(sim.finger() - 0.025)              # stalled on a cube: squeeze
                    yield from self.wait(SETTLE)()
                    return
                if closing and sim.finger() < 0.004 and ctrl <= target:
                    if on_nothing:
                        raise PlanError(on_nothing)
                    return
                if not closing and sim.finger() > target - 0.002 and ctrl >= target:
                    return
                if elapsed > 2.0:
                    return
                yield
        return run

    def check(self, ok: Callable[[], bool], sentence: str) -> Step:
        def run() -> Iterator[None]:
            if not ok():
                raise PlanError(sentence)
            yield
        return run

    # --- plans ---------------------------------------------------------------------------
    def pick(self, key: Key, where: str) -> list[tuple[str, Step]]:
        """Grasp cube ``key`` where it stands and lift it to the safe height."""
        centre, rot = self.sim.cube(key)
        q0 = self.sim.q()
        z_safe = self.safe_height(None, holding=False)
        z_lift = self.safe_height(key, holding=True)
        rise, q = self.rise(q0, z_safe)
        above = np.array([centre[0], centre[1], max(z_safe, z_lift)])
        found = self.solve(above, self.yaws(centre, yaw_of(rot), key), q)
        if found is None:
            raise PlanError(f"the cube at {where} is out of reach")
        q_above, yaw = found
        down = self.line(q_above, above, centre, yaw)
        if down is None:
            raise PlanError(f"the cube at {where} is out of reach")
        up = Path(down.knots[::-1].copy(), down.duration)
        steps: list[tuple[str, Step]] = [("rising", self.follow(p)) for p in rise]
        steps.append(("opening", self.grip(OPEN)))
        steps += [("moving above the cube", self.follow(p)) for p in self.transit(q, q_above, z_safe)]
        steps += [("descending", self.follow(down)), ("settling", self.wait(SETTLE)),
                  ("closing", self.grip(0.0, f"the gripper closed on nothing at {where}")),
                  ("lifting", self.follow(up, holding=key)),
                  ("checking the grasp", self.check(lambda: self.sim.in_hand(key),
                                                    "the cube slipped out of the gripper"))]
        return steps

    def in_hand(self, key: Key) -> tuple[np.ndarray, float]:
        """Where the held cube sits in the hand: offset (tool frame) and yaw (mod 90 deg)."""
        p_tcp, r_tcp = self.sim.tcp()
        c, r_cube = self.sim.cube(key)
        turned = yaw_of(r_cube) - yaw_of(r_tcp)
        return r_tcp.T @ (c - p_tcp), (turned + math.pi / 4) % (math.pi / 2) - math.pi / 4

    def landing(self, key: Key, target: np.ndarray) -> np.ndarray:
        """Where the held cube's centre should be let go: on whatever stands under ``target``
        (half a millimetre above it), or at ``target`` if nothing near its level is there."""
        size = self.grid.cube
        half = (size - CUBE_GAP) / 2
        support = 0.0
        for k, c in self.sim.cubes().items():
            if k != key and np.all(np.abs(c[:2] - target[:2]) < size - 0.005) and c[2] < target[2]:
                support = max(support, c[2] + half)
        z = support + half + 0.0005
        return np.array([target[0], target[1], z if abs(z - target[2]) < 0.01 else target[2] + 0.001])

    def place(self, key: Key, target: np.ndarray, where: str) -> list[tuple[str, Step]]:
        """Carry the held cube ``key`` so its centre lands on ``target``, release, retreat.

        The descent is planned again when it starts, from where the cube then sits in the hand
        (it may have crept a millimetre or two in the pads on the way)."""
        offset, in_hand_yaw = self.in_hand(key)
        q0 = self.sim.q()
        z_safe = self.safe_height(key, holding=True)
        rise, q = self.rise(q0, z_safe)
        goal = self.landing(key, target)
        found = None
        yaws = self.yaws(target, 0.0, key)
        for pair in (yaws[:2], yaws[2:]):
            options = []
            for yaw in pair:
                cmd = wrap(yaw - in_hand_yaw)
                tcp_at = goal - kin.top_down(np.zeros(3), cmd)[:3, :3] @ offset
                above = np.array([tcp_at[0], tcp_at[1], z_safe])
                q_above = self.ik.solve(above, cmd, q)
                if q_above is not None and self.line(q_above, above, tcp_at, cmd) is not None:
                    options.append((float(np.max(np.abs(q_above - q))), q_above, yaw))
            if options:
                found = min(options, key=lambda o: o[0])[1:]
                break
        if found is None:
            raise PlanError(f"the place at {where} is out of reach")
        q_above, yaw = found
        retreat: list[Path] = []

        def descend() -> Iterator[None]:
            offset, turned = self.in_hand(key)
            cmd = wrap(yaw - turned)
            tcp_at = goal - kin.top_down(np.zeros(3), cmd)[:3, :3] @ offset
            start = self.ik.tcp(q_above)
            down = self.line(q_above, start[:3, 3], tcp_at, math.atan2(start[1, 0], start[0, 0]), cmd)
            if down is None:
                raise PlanError(f"the place at {where} is out of reach")
            retreat.append(Path(down.knots[::-1].copy(), down.duration))
            yield from self.follow(down, holding=key)()

        def up() -> Iterator[None]:
            yield from self.follow(retreat[0])()

        steps: list[tuple[str, Step]] = [("rising", self.follow(p, holding=key)) for p in rise]
        steps += [("moving above the place", self.follow(p, holding=key))
                  for p in self.transit(q, q_above, z_safe)]
        steps += [("descending", descend), ("settling", self.wait(0.1)),
                  ("releasing", self.grip(min(FINGER_TRAVEL, OPEN))), ("settling", self.wait(0.1)),
                  ("retreating", up)]
        return steps

    def joints(self, goal: np.ndarray, holding: Key | None) -> list[tuple[str, Step]]:
        """Rise to the safe height if low, then a joint move to ``goal``."""
        q0 = self.sim.q()
        z_safe = self.safe_height(holding, holding is not None)
        rise, q = self.rise(q0, z_safe)
        steps = [("rising", self.follow(p, holding)) for p in rise]
        return steps + [("moving", self.follow(joint_move(q, goal, self.speed), holding))]

    def nod(self, holding: Key | None) -> list[tuple[str, Step]]:
        """Greet: the gripper bobs straight up 6 cm and back down, about a second.  Up
        first, so a nod never reaches lower than where the arm already is."""
        q = self.sim.q()
        t = self.ik.tcp(q)
        p = t[:3, 3]
        up = self.line(q, p, p + [0.0, 0.0, 0.06], math.atan2(t[1, 0], t[0, 0]))
        if up is None:                              # at the top of the reach: nod the wrist
            tipped = q.copy()
            tipped[3] += 0.3
            up = Path(np.array([q, tipped]), 0.5)
        there = Path(up.knots, 0.5)
        back = Path(up.knots[::-1].copy(), 0.5)
        return [("nodding", self.follow(there, holding)), ("nodding", self.follow(back, holding))]

    def stop(self) -> list[tuple[str, Step]]:
        """Abort: a category-2 stop (IEC 60204-1: a controlled stop with the motors powered,
        the kind a cobot such as the UR5e makes on a protective stop): the arm decelerates
        along the path it was on, then holds where it came to rest.  Every joint's velocity
        falls by the same factor ``1 - 3 s^2 + 2 s^3`` (``s`` from 0 to 1 over the stop), so
        the TCP stays on its path and the deceleration rises and falls smoothly (a held cube
        is not jerked out of the pads).  The stop lasts as long as the fastest joint needs at
        :data:`STOP_DECELERATION` peak (the profile's peak is 1.5 times its mean), at least
        :data:`MIN_STOP`; so the stopping distance grows with the square of the speed, as a
        real arm's does at its deceleration limit, instead of every stop taking the same
        time.  The joint torques this takes stay within the UR5e's (benchmarks/robot_sim.py
        reports the peak).  The gripper holds its current set point."""
        sim = self.sim
        q0, v0 = sim.q(), sim.qd()
        tau = max(MIN_STOP, 1.5 * float(np.abs(v0).max()) / STOP_DECELERATION)

        def run() -> Iterator[None]:
            t0 = sim.time
            while True:
                s = min(1.0, (sim.time - t0) / tau)
                sim.command(q0 + v0 * tau * (s - s ** 3 + s ** 4 / 2), v0 * (1 - 3 * s * s + 2 * s ** 3),
                            v0 * (6 * s * s - 6 * s) / tau)
                if s >= 1.0:
                    sim.command(sim.q())          # hold where it came to rest, not creep back
                    return
                yield
        sim.grip(sim.grip_target)
        return [("stopping", run)]

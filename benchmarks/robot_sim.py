"""How fast and how reliably the mujoco robot backend works the WS1 table.

Run from the repository root::

    .venv/bin/python benchmarks/robot_sim.py               # a minute or two on 2 cores
    .venv/bin/python benchmarks/robot_sim.py --quick       # one pyramid, a few seconds
    .venv/bin/python benchmarks/robot_sim.py --markdown    # the table for benchmarks/RESULTS.md

Figures (the backend driven as the workstation loop drives it: ``begin``, then ``step`` at
30 Hz on a simulated clock, as fast as the machine allows):

1. Simulated seconds per wall second of a pick-place (black A from (10, 8, 1) to (12, 18, 1)),
   the median of 3 runs, each on a freshly started backend (model build not timed).
2. The 3-2-1 pyramid of study task 3 (paper section 6) in physics, from scenes/ws1_table.yaml:
   black A, B, C at (16, 20, 1), (18, 20, 1), (20, 20, 1); white E, M at (17, 20, 2),
   (19, 20, 2); black T at (18, 20, 3); then home and 2 s more.  A run succeeds when every
   action is done without a mismatch and every cube ends within 5 mm of its target.  Wall
   time per run (model build included) and successes out of the runs.  The simulation is
   deterministic, so runs after the first vary the start: cubes up to 1.5 mm off their grid
   points and turned up to 4 degrees, and the arm's speed, drawn from a seed per run.
3. IK success over every grid point of the table (41 x 25): a top-down grasp at level 1 and at
   level 3 (fingers along y or along x), with the analytic IK of the backend.
4. Stopping distance and time of an abort, per phase of a pick-place (black R from (22, 8, 1)
   to (20, 18, 1)) that moves the arm: approach, lift, carry, lower, retreat.  In each phase
   the abort comes at the tick of the TCP's top speed in that phase (found by a first run;
   the simulation is deterministic), as the workstation loop gives it: right after the step
   of the tick that hears "stop".  Measured at the physics' 2 ms steps: how far the TCP goes
   from there until it moves slower than 10 mm/s, how long that takes, and the largest joint
   torque meanwhile as a share of the UR5e's limits.  At speed 0.5, and at 1.0 unless
   ``--quick``.  (Grasp and release stop nothing but the fingers.)

It also saves ``docs/table.png`` (the initial table) and ``docs/pyramid.png`` (the finished
pyramid), both from the overview camera at 800 x 600, unless ``--no-pictures``.  The exit
status is 0 whatever the figures (a MISS is a figure); 1 only when the simulation cannot run.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import harness  # noqa: E402
import numpy as np
from harness import progress, verdict  # noqa: E402

os.environ.setdefault("MUJOCO_GL", "egl")

ROOT = Path(__file__).resolve().parent.parent
SCENE = ROOT / "scenes" / "ws1_table.yaml"
DOCS = ROOT / "docs"
TICK = 1 / 30
TARGET_SPEED = 5.0           # simulated seconds per wall second
STOP_TICKS = 2               # ticks to rest after the stop's tick, at speed 0.5
STOP_PHASES = {"approach": ("pick", "moving above the cube"), "lift": ("pick", "lifting"),
               "carry": ("place", "moving above the place"), "lower": ("place", "descending"),
               "retreat": ("place", "retreating")}
REST = 0.010                 # m/s: the TCP is at rest below this
PYRAMID = [((10, 8, 1), (16, 20, 1), ("A", "black")), ((14, 8, 1), (18, 20, 1), ("B", "black")),
           ((18, 8, 1), (20, 20, 1), ("C", "black")), ((14, 14, 1), (17, 20, 2), ("E", "white")),
           ((18, 14, 1), (19, 20, 2), ("M", "white")), ((30, 8, 1), (18, 20, 3), ("T", "black"))]


class Station:
    """A started backend and its simulated clock.

    ``jitter`` (a seed): the cubes start up to 1.5 mm off their grid points and turned up to
    4 degrees, and the arm runs at a speed drawn from 0.3-1.0, all drawn from that seed."""

    def __init__(self, jitter: int | None = None, speed: float = 0.5) -> None:
        from rosa.plugins.robot.mujoco.backend import MujocoBackend
        from rosa.plugins.scene.scenefile import load_scene_file
        scene = load_scene_file(SCENE)
        rng = np.random.default_rng(jitter)
        if jitter is not None:
            cubes = tuple(dataclasses.replace(c, position=(c.position[0] + rng.uniform(-0.06, 0.06),
                                                           c.position[1] + rng.uniform(-0.06, 0.06),
                                                           c.position[2])) for c in scene.cubes)
            scene, speed = dataclasses.replace(scene, cubes=cubes), float(rng.uniform(0.3, 1.0))
        self.speed = speed
        self.backend = MujocoBackend(scene, speed=speed)
        self.backend.start()
        if jitter is not None:
            self.turn_cubes(rng)
        self.t = 0.0
        self.problems: list[str] = []

    def turn_cubes(self, rng: np.random.Generator) -> None:
        from rosa.plugins.robot.mujoco._mj import mujoco
        sim = self.backend.sim
        for key in sim.cube_bodies:
            adr = sim.model.joint(sim.built.cubes[key]).qposadr[0]
            yaw = np.radians(rng.uniform(-4.0, 4.0))
            sim.data.qpos[adr + 3:adr + 7] = [np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]
        mujoco.mj_forward(sim.model, sim.data)

    def run(self, mode: str, position: tuple[int, int, int] | None = None) -> bool:
        from rosa.engine.messages import RobotAction
        self.backend.begin(RobotAction(mode=mode, position=position), self.t)
        end = self.t + 60.0
        while self.t < end:
            self.t += TICK
            p = self.backend.step(self.t)
            if p.error:
                self.problems.append(f"{mode} {position}: {p.error}")
                return False
            if p.done:
                self.problems += [f"{mode} {position}: {m}" for m in p.mismatch]
                return not p.mismatch
        self.problems.append(f"{mode} {position}: not finished after 60 s")
        return False

    def wait(self, seconds: float) -> None:
        for _ in range(round(seconds / TICK)):
            self.t += TICK
            self.backend.step(self.t)

    def phases(self, mode: str, position: tuple[int, int, int] | None,
               until: int | None = None) -> list[tuple[str, float]]:
        """Run an action tick by tick (up to tick ``until``): each tick's phase and TCP speed."""
        from rosa.engine.messages import RobotAction
        self.backend.begin(RobotAction(mode=mode, position=position), self.t)
        out, last = [], self.backend.sim.tcp()[0]
        while until is None or len(out) < until:
            self.t += TICK
            p = self.backend.step(self.t)
            tcp = self.backend.sim.tcp()[0]
            out.append((p.detail, float(np.linalg.norm(tcp - last)) / TICK))
            last = tcp
            if p.done or p.error:
                break
        return out

    def stop(self) -> dict:
        """Abort now; how far (m) and how long (s) the TCP moves until at rest, peak torque."""
        from rosa.plugins.robot.mujoco.model import TORQUE
        sim = self.backend.sim
        start = last = sim.tcp()[0]
        self.backend.abort(self.t)
        t0, rest, torque = self.t, None, 0.0
        for i in range(1, 500):
            self.backend.step(t0 + i * sim.dt)
            tcp = sim.tcp()[0]
            moving = float(np.linalg.norm(tcp - last)) / sim.dt > REST
            last = tcp
            force = sim.data.actuator_force[:6] + sim.data.qfrc_applied[sim.arm_qvel]
            torque = max(torque, float(np.max(np.abs(force) / np.asarray(TORQUE))))
            if moving:
                rest = None
            elif rest is None:
                rest = (i, tcp)
        self.t = t0 + 500 * sim.dt
        i, at = rest if rest is not None else (500, last)
        return {"mm": float(np.linalg.norm(at - start)) * 1000, "ms": i * sim.dt * 1000,
                "torque": torque, "held": self.backend.held}


def bench_speed(runs: int) -> dict:
    ratios = []
    for _ in range(runs):
        s = Station()
        wall = time.perf_counter()
        ok = s.run("pick", (10, 8, 1)) and s.run("place", (12, 18, 1))
        wall = time.perf_counter() - wall
        if not ok:
            raise RuntimeError("; ".join(s.problems))
        ratios.append(s.t / wall)
    return {"ratio": statistics.median(ratios), "sim": s.t, "all": ratios}


def bench_pyramid(runs: int, pictures: bool) -> dict:
    walls, good, worst, problems, speeds = [], 0, [], [], []
    for i in range(runs):
        wall = time.perf_counter()
        s = Station(None if i == 0 else i)
        speeds.append(s.speed)
        if i == 0 and pictures:
            s.backend.save_png(DOCS / "table.png", camera="overview", width=800, height=600)
        ok = all(s.run("pick", src) and s.run("place", dst) for src, dst, _ in PYRAMID)
        ok = s.run("home") and ok
        s.wait(2.0)
        g = s.backend.scene.grid
        cubes = s.backend.measured_cubes()
        off = max(float(np.linalg.norm(np.subtract(cubes[s.backend.scene.find(*key)], g.to_table(*dst))))
                  for _, dst, key in PYRAMID)
        walls.append(time.perf_counter() - wall)
        worst.append(off)
        if ok and off < 0.005:
            good += 1
        problems += [f"run {i + 1}: {p}" for p in s.problems]
        if i == 0 and pictures:
            s.backend.save_png(DOCS / "pyramid.png", camera="overview", width=800, height=600)
        if i == 0:
            sim = s.t
    return {"walls": walls, "good": good, "runs": runs, "worst": worst, "sim": sim,
            "problems": problems, "speeds": speeds}


def bench_stop(speeds: tuple[float, ...]) -> dict:
    source, target = (22, 8, 1), (20, 18, 1)
    out: dict = {}
    for speed in speeds:
        for name, (mode, detail) in STOP_PHASES.items():
            s = Station(speed=speed)
            if mode == "place" and not s.run("pick", source):
                raise RuntimeError("; ".join(s.problems))
            ticks = s.phases(mode, source if mode == "pick" else target)
            top = max((i for i, (d, _) in enumerate(ticks) if d == detail), key=lambda i: ticks[i][1])
            s = Station(speed=speed)
            if mode == "place":
                s.run("pick", source)
            s.phases(mode, source if mode == "pick" else target, until=top + 1)
            out[(speed, name)] = {"v": ticks[top][1] * 1000, **s.stop()}
    return out


def bench_ik() -> dict:
    from rosa.plugins.robot.mujoco.kinematics import ArmIK
    from rosa.plugins.robot.mujoco.model import TOOL_LENGTH
    from rosa.plugins.scene.scenefile import load_scene_file
    scene = load_scene_file(SCENE)
    g = scene.grid
    ik = ArmIK(scene.robot_base.matrix(), TOOL_LENGTH)
    out = {}
    for level in (1, 3):
        ok, n, missed = 0, 0, []
        wall = time.perf_counter()
        for x in range(g.columns + 1):
            for y in range(g.rows + 1):
                n += 1
                p = g.to_table(x, y, level)
                if ik.solve(p, 0.0) is not None or ik.solve(p, np.pi / 2) is not None:
                    ok += 1
                else:
                    missed.append((x, y))
        base = scene.robot_base
        near = sum(np.hypot(x * g.cell - base.x, y * g.cell - base.y) < ik.min_radius
                   for x, y in missed)
        out[level] = {"ok": ok, "n": n, "missed": missed, "near_base": int(near),
                      "us": (time.perf_counter() - wall) / n * 1e6}
    return out


def rows(r: dict) -> list[tuple[str, str, str, str]]:
    sp, py, ik = r["speed"], r["pyramid"], r["ik"]
    walls = py["walls"]
    out = [("1  pick-place, simulated s per wall s (30 Hz steps)",
            f"{sp['ratio']:.1f}x ({sp['sim']:.1f} s simulated)", f">= {TARGET_SPEED:g}x",
            verdict(sp["ratio"] >= TARGET_SPEED)),
           ("2  pyramid (task 3) in physics, wall time per run",
            f"{statistics.median(walls):.1f} s (min {min(walls):.1f}, max {max(walls):.1f}; "
            f"{py['sim']:.0f} s simulated at speed 0.5)", "-", "info"),
           ("2' pyramid runs that end with every cube within 5 mm",
            f"{py['good']} / {py['runs']} (worst cube {max(py['worst']) * 1000:.1f} mm)",
            "every run", verdict(py["good"] == py["runs"]))]
    for level in (1, 3):
        k = ik[level]
        out.append((f"3  IK, top-down grasp at level {level}, all {k['n']} grid points",
                    f"{100 * k['ok'] / k['n']:.1f} % ({k['ok']} / {k['n']})", "-", "info"))
    for speed in sorted({sp for sp, _ in r["stop"]}):
        stops = {n: v for (sp, n), v in r["stop"].items() if sp == speed}
        worst = max(v["ms"] for v in stops.values())
        out.append((f"4  abort at top speed, speed {speed:g}: TCP travel (mm) per phase",
                    ", ".join(f"{n} {v['mm']:.1f} ({v['v']:.0f} mm/s)" for n, v in stops.items()),
                    "-", "info"))
        out.append((f"4' abort, speed {speed:g}: time to rest (ms) per phase",
                    ", ".join(f"{n} {v['ms']:.0f}" for n, v in stops.items()),
                    f"<= {STOP_TICKS} ticks ({STOP_TICKS * TICK * 1000:.0f} ms)" if speed == 0.5 else "-",
                    verdict(worst <= STOP_TICKS * TICK * 1000) if speed == 0.5 else "info"))
    return out


def notes(r: dict) -> list[str]:
    ik, py = r["ik"], r["pyramid"]
    missed = ik[1]["missed"]
    out = [f"IK misses at level 1: {len(missed)} grid points, {ik[1]['near_base']} of them within "
           f"the backend's {r['min_radius'] * 100:.0f} cm keep-out radius around the robot's base "
           f"axis (x {min(m[0] for m in missed)}-{max(m[0] for m in missed)}, "
           f"y {min(m[1] for m in missed)}-{max(m[1] for m in missed)})" if missed else
           "IK misses at level 1: none",
           f"IK solve {ik[1]['us']:.0f} µs per grid point (both yaws tried on a miss)",
           f"pyramid runs: the first as the scene file says at speed 0.5, the others with the cubes "
           f"up to 1.5 mm off and 4 deg turned, at speeds "
           f"{', '.join(f'{v:.2f}' for v in py['speeds'][1:]) or '-'}; worst cube per run "
           f"{', '.join(f'{w * 1000:.1f}' for w in py['worst'])} mm",
           f"pick-place runs: {', '.join(f'{x:.1f}x' for x in r['speed']['all'])}; "
           f"run took {r['elapsed']:.1f} s"]
    torque = max(v["torque"] for v in r["stop"].values())
    held = sorted({n for (_, n), v in r["stop"].items() if v["held"] is not None},
                  key=list(STOP_PHASES).index)
    out.append(f"stops: the largest joint torque during a stop is {torque * 100:.0f} % of the "
               f"UR5e's limit; the gripper still holds the cube after the stop in "
               f"{', '.join(held) or 'no phase'}")
    if py["problems"]:
        out.append("pyramid problems: " + "; ".join(py["problems"][:5]))
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="one pyramid run, one pick-place")
    parser.add_argument("--runs", type=int, default=3, help="pyramid runs (default 3)")
    harness.main_options(parser)
    parser.add_argument("--no-pictures", action="store_true", help="do not write docs/*.png")
    args = parser.parse_args(argv)
    try:
        import mujoco  # noqa: F401
        from rosa.plugins.robot.mujoco.kinematics import ArmIK
    except ImportError as exc:
        print(f"robot_sim: cannot run: {exc} (pip install '.[robot]')", file=sys.stderr)
        return 1
    started = time.perf_counter()
    r: dict = {}
    try:
        progress("1. pick-place speed ...")
        r["speed"] = bench_speed(1 if args.quick else 3)
        progress("2. pyramid ...")
        r["pyramid"] = bench_pyramid(1 if args.quick else args.runs, not args.no_pictures)
        progress("3. IK over the grid ...")
        r["ik"] = bench_ik()
        progress("4. stopping distance ...")
        r["stop"] = bench_stop((0.5,) if args.quick else (0.5, 1.0))
    except RuntimeError as exc:
        print(f"robot_sim: cannot measure: {exc}", file=sys.stderr)
        return 1
    r["min_radius"] = ArmIK.__dataclass_fields__["min_radius"].default
    r["elapsed"] = time.perf_counter() - started
    harness.stamp(r, "mujoco", "numpy")
    harness.publish("robot_sim", args, r, rows(r), notes(r))
    return 0


if __name__ == "__main__":
    sys.exit(main())

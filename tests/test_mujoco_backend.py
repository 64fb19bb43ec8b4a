"""The mujoco robot backend moves real (simulated) cubes where the actions say.

Each test drives the backend directly: ``begin`` an action, then ``step`` with its own clock at
30 Hz, as the workstation loop does.  What is asserted is what a user would see: where the cubes
end up (within 5 mm of the grid position), what the gripper holds, the sentence an impossible
action gives.  No timing is asserted.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")       # before mujoco is first imported
pytest.importorskip("mujoco")
cv2 = pytest.importorskip("cv2")

from rosa.engine.messages import RobotAction  # noqa: E402
from rosa.plugins.robot.backend import HANDOVER, Progress  # noqa: E402
from rosa.plugins.robot.mujoco.backend import MujocoBackend  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
SCENE = ROOT / "scenes" / "ws1_table.yaml"
TICK = 1 / 30
MM = 0.001


class Driver:
    """A backend and the workstation clock that drives it."""

    def __init__(self, scene: Path | str = SCENE) -> None:
        self.backend = MujocoBackend(scene)
        self.backend.start()
        self.grid = self.backend.scene.grid
        self.t = 0.0

    def run(self, mode: str, position: tuple[float, float, float] | None = None,
            limit: float = 30.0) -> Progress:
        """Begin an action and step until it is done or fails."""
        self.backend.begin(RobotAction(mode=mode, position=position), self.t)
        end = self.t + limit
        while self.t < end:
            self.t += TICK
            progress = self.backend.step(self.t)
            if progress.done or progress.error:
                return progress
        pytest.fail(f"{mode} {position} neither finished nor failed in {limit} s")

    def move(self, source: tuple[int, int, int], target: tuple[int, int, int]) -> None:
        for mode, position in (("pick", source), ("place", target)):
            progress = self.run(mode, position)
            assert progress.done, f"{mode} {position}: {progress.error}"
            assert progress.mismatch == []

    def wait(self, seconds: float) -> list[Progress]:
        out = []
        for _ in range(round(seconds / TICK)):
            self.t += TICK
            out.append(self.backend.step(self.t))
        return out

    def cube(self, letter: str, color: str) -> np.ndarray:
        return np.array(self.backend.measured_cubes()[self.backend.scene.find(letter, color)])

    def off(self, letter: str, color: str, position: tuple[float, float, float]) -> float:
        """How far the cube's centre is from grid position ``position`` (metres)."""
        return float(np.linalg.norm(self.cube(letter, color) - self.grid.to_table(*position)))

    def gripper_empty(self) -> bool:
        return self.backend.held is None and self.backend.sim.between_fingers() is None


@pytest.fixture
def sim() -> Driver:
    return Driver()


def test_pick_place_moves_the_cube_and_leaves_the_others(sim):
    before = sim.backend.measured_cubes()
    sim.move((10, 8, 1), (12, 18, 1))
    assert sim.off("A", "black", (12, 18, 1)) < 5 * MM
    assert sim.gripper_empty()
    after = sim.backend.measured_cubes()
    for key, centre in before.items():
        if key != sim.backend.scene.find("A", "black"):
            assert np.linalg.norm(np.subtract(after[key], centre)) < 5 * MM, key


def test_place_on_top_of_another_cube(sim):
    sim.move((14, 8, 1), (10, 8, 2))            # black B onto black A
    assert sim.off("B", "black", (10, 8, 2)) < 5 * MM
    assert sim.off("A", "black", (10, 8, 1)) < 5 * MM


@pytest.mark.slow
def test_bridging_place_on_two_neighbours(sim):
    sim.move((10, 8, 1), (12, 8, 1))            # black A beside black B at (14, 8): touching
    sim.move((14, 14, 1), (13, 8, 2))           # white E on both, halfway (the pyramid rule)
    sim.wait(2.0)
    assert sim.off("E", "white", (13, 8, 2)) < 5 * MM
    assert sim.off("A", "black", (12, 8, 1)) < 5 * MM
    assert sim.off("B", "black", (14, 8, 1)) < 5 * MM


@pytest.mark.slow
def test_give_puts_the_cube_in_the_tray_and_take_brings_it_back(sim):
    assert sim.run("pick", (30, 8, 1)).done
    given = sim.run("give")
    assert given.done and given.mismatch == []
    tray = np.array([HANDOVER[0], HANDOVER[1], sim.grid.cube / 2])
    assert np.linalg.norm(sim.cube("T", "black") - tray) < 5 * MM
    assert sim.gripper_empty()
    assert sim.run("take").done
    assert sim.backend.held == sim.backend.scene.find("T", "black")
    placed = sim.run("place", (30, 8, 1))
    assert placed.done and placed.mismatch == []
    assert sim.off("T", "black", (30, 8, 1)) < 5 * MM


def test_abort_stops_the_arm_and_the_action_does_not_complete(sim):
    sim.backend.begin(RobotAction(mode="pick", position=(30, 8, 1)), sim.t)
    sim.wait(0.6)                                # on its way above the cube
    assert np.abs(sim.backend.joint_speeds()).max() > 0.1
    sim.backend.abort(sim.t)
    sim.wait(0.2)
    assert np.abs(sim.backend.joint_speeds()).max() < 0.01
    later = sim.wait(3.0)
    assert not any(p.error for p in later)
    done = [p for p in later if p.done]                # the stop, once, with where cubes are
    assert len(done) == 1 and done[0].cubes[sim.backend.scene.find("T", "black")] == (30, 8, 1)
    assert sim.off("T", "black", (30, 8, 1)) < 1 * MM
    assert sim.gripper_empty()
    assert sim.run("home").done                  # and the robot takes new actions after


def test_unreachable_and_impossible_actions_say_why(tmp_path):
    scene = tmp_path / "near_base.yaml"
    scene.write_text(SCENE.read_text().replace("position: [30, 8, 1]", "position: [20, 23, 1]"))
    sim = Driver(scene)
    start = sim.backend.measured_cubes()
    refused = sim.run("pick", (20, 23, 1))
    assert refused.error == "the cube at (20, 23) is out of reach"
    assert sim.run("pick", (0, 0, 1)).error == "there is no cube at (0, 0, 1)"
    assert sim.run("place", (12, 18, 1)).error == "the gripper is empty: there is no cube to place"
    assert sim.run("take").error == "there is no cube in the hand-over tray"
    now = sim.backend.measured_cubes()
    assert all(np.linalg.norm(np.subtract(now[k], start[k])) < 0.5 * MM for k in start)  # nothing moved
    assert sim.run("pick", (10, 8, 1)).done
    assert sim.run("place", (17, 23, 1)).error == "the place at (17, 23) is out of reach"
    assert sim.run("place", (14, 8, 1)).error == "the place at (14, 8) is taken by the black B"


def test_home_sleep_greet_and_toggle_gripper(sim):
    from rosa.plugins.robot.mujoco.kinematics import HOME, SLEEP
    before = sim.backend.measured_cubes()
    for mode, pose in (("sleep", SLEEP), ("greet", None), ("home", HOME)):
        assert sim.run(mode).done
        if pose is not None:
            assert np.abs(sim.backend.sim.q() - pose).max() < 0.01
    assert sim.run("toggle_gripper").done
    assert sim.backend.sim.finger() < 0.005              # closed on nothing
    assert sim.run("toggle_gripper").done
    assert sim.backend.sim.finger() > 0.035              # open again
    after = sim.backend.measured_cubes()
    assert all(np.linalg.norm(np.subtract(after[k], before[k])) < 0.5 * MM for k in before)


@pytest.mark.slow
def test_same_actions_at_same_times_give_the_same_cubes():
    def once() -> dict:
        sim = Driver()
        sim.move((10, 8, 1), (12, 18, 1))
        sim.run("greet")
        return sim.backend.measured_cubes()
    assert once() == once()


@pytest.mark.slow
def test_render_makes_a_picture(sim, tmp_path):
    try:
        path = sim.backend.save_png(tmp_path / "table.png", camera="overview", width=400, height=300)
    except RuntimeError as exc:                  # the error says what to install
        pytest.skip(f"no offscreen OpenGL on this machine: {exc}")
    image = cv2.imread(str(path))
    assert image.shape == (300, 400, 3)
    assert image.std() > 20                      # not a blank frame
    top = sim.backend.render("table_top", 320, 240)
    assert top.shape == (240, 320, 3) and top.std() > 20


def test_render_failure_is_a_clear_error(sim, monkeypatch):
    from rosa.plugins.robot.mujoco import render

    def broken(*args, **kwargs):
        raise render.mujoco.FatalError("gladLoadGL error")
    monkeypatch.setattr(render.mujoco, "Renderer", broken)
    with pytest.raises(RuntimeError, match="EGL"):
        sim.backend.render("overview", 64, 48)


@pytest.mark.slow
def test_three_study_tasks():
    """Paper section 6, in physics, each from the table of scenes/ws1_table.yaml."""
    # 1. hand the user a block
    sim = Driver()
    assert sim.run("pick", (30, 8, 1)).done and sim.run("give").done
    tray = np.array([HANDOVER[0], HANDOVER[1], sim.grid.cube / 2])
    assert np.linalg.norm(sim.cube("T", "black") - tray) < 5 * MM

    # 2. spell ROSA in a row, alternating colours;  3. the 3-2-1 pyramid, black-white-black
    rosa = [(("R", "black"), (22, 8, 1), (12, 18, 1)), (("O", "white"), (22, 14, 1), (16, 18, 1)),
            (("S", "black"), (26, 8, 1), (20, 18, 1)), (("A", "white"), (10, 14, 1), (24, 18, 1))]
    pyramid = [(("A", "black"), (10, 8, 1), (16, 20, 1)), (("B", "black"), (14, 8, 1), (18, 20, 1)),
               (("C", "black"), (18, 8, 1), (20, 20, 1)), (("E", "white"), (14, 14, 1), (17, 20, 2)),
               (("M", "white"), (18, 14, 1), (19, 20, 2)), (("T", "black"), (30, 8, 1), (18, 20, 3))]
    for task in (rosa, pyramid):
        sim = Driver()
        for _, source, target in task:
            sim.move(source, target)
        assert sim.run("home").done
        sim.wait(2.0)                            # still standing 2 s later
        for (letter, color), _, target in task:
            assert sim.off(letter, color, target) < 5 * MM, (letter, color, target)


@pytest.mark.slow
def test_benchmark_script_runs_and_prints_its_figures():
    import subprocess
    import sys
    result = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "robot_sim.py"), "--quick",
                             "--no-pictures"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    for figure in ("pick-place, simulated s per wall s", "pyramid (task 3)", "IK, top-down grasp",
                   "abort at top speed"):
        assert figure in result.stdout, result.stdout

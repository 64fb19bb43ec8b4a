"""Calibration of projector and robot to the table (paper 5.1): fits, refusals, the YAML file."""

from __future__ import annotations

import math
from pathlib import Path

import cv2
import numpy as np
import pytest
from rosa.engine.errors import ConfigError
from rosa.plugins.scene.calibfile import load_calibration, save_calibration
from rosa.plugins.scene.calibration import (
    CalibrationError,
    Limits,
    fit_from_points,
    fit_projector,
    fit_robot,
    grid_point,
)
from rosa.plugins.scene.grid import Grid, Pose2D
from rosa.plugins.scene.scenefile import load_scene_file

REPO = Path(__file__).resolve().parent.parent
GRID = Grid(columns=40, rows=24)
# A projector above the table: pixel [0, 0] on the origin, slight roll and keystone.
H_TRUE = np.array([[1795.0, 14.0, 0.0], [9.0, 1740.0, 0.0], [0.018, -0.045, 1.0]])
GRID_POINTS = [(1, 1), (20, 1), (39, 1), (1, 12), (20, 12), (39, 12), (1, 23), (20, 23), (39, 23)]
BASE = Pose2D(0.50, 0.72, -90.0)
TOUCHED = [(8, 4), (32, 4), (20, 12), (6, 20), (34, 20)]


def project(h: np.ndarray, table: list) -> np.ndarray:
    return cv2.perspectiveTransform(np.asarray(table, float).reshape(-1, 1, 2), h).reshape(-1, 2)


def projector_pairs(noise_px: float = 0.0, seed: int = 1, points=GRID_POINTS) -> list:
    table = [grid_point(GRID, *g) for g in points]
    pixels = project(H_TRUE, table) + np.random.default_rng(seed).normal(0, noise_px, (len(table), 2))
    return list(zip(pixels.tolist(), table))


def robot_pairs(base: Pose2D = BASE, noise_m: float = 0.0003, seed: int = 2, points=TOUCHED) -> list:
    inv = np.linalg.inv(base.matrix())
    rng = np.random.default_rng(seed)
    pairs = []
    for g in points:
        t = np.array(grid_point(GRID, *g, z=0.0))
        r = (inv @ np.append(t, 1.0))[:3] + rng.normal(0, noise_m, 3)
        pairs.append((r.tolist(), t.tolist()))
    return pairs


def refused(fit, *pairs_and_kwargs, **kwargs) -> str:
    with pytest.raises(CalibrationError) as info:
        fit(*pairs_and_kwargs, **kwargs)
    return str(info.value)


# -- projector ----------------------------------------------------------------------------

def test_homography_round_trip_within_half_a_pixel_and_residual_reported():
    cal = fit_from_points(grid=GRID, projector=projector_pairs(noise_px=0.3)).projector
    probe = [grid_point(GRID, x, y) for x in range(0, 41, 5) for y in range(0, 25, 4)]
    truth = project(H_TRUE, probe)
    assert np.abs(cal.to_pixels(probe) - truth).max() < 0.5
    assert np.abs(cal.to_pixels(cal.to_table(truth)) - truth).max() < 1e-6
    assert cal.to_pixels((0.5, 0.3)).shape == (2,)
    assert 0.05 < cal.rms_px < 0.6
    # 0.3 px on a projector of ~1780 px per metre is about 0.17 mm on the table.
    assert cal.rms_mm == pytest.approx(cal.rms_px / 1780 * 1000, rel=0.3)


def test_fewer_than_four_projector_points_are_refused():
    pairs = projector_pairs()[:3]
    msg = refused(fit_projector, [p for p, _ in pairs], [t for _, t in pairs])
    assert "at least 4 correspondences, got 3" in msg


@pytest.mark.parametrize("points", [
    [(1, 1), (10, 1), (20, 1), (39, 1), (30, 1)],          # all on one row
    [(1, 1), (20, 1), (39, 1), (20, 23)],                  # three of the four on one row
])
def test_collinear_projector_points_are_refused(points):
    msg = refused(fit_from_points, grid=GRID, projector=projector_pairs(points=points))
    assert "lie on one line" in msg and "no three in a line" in msg


def test_duplicated_projector_point_is_refused_and_named():
    pairs = projector_pairs()
    pairs[4] = (pairs[4][0], pairs[1][1])
    with pytest.raises(CalibrationError) as info:
        fit_from_points(grid=GRID, projector=pairs)
    assert "points[1] and points[4] are the same table point (0.500, 0.025) m" in str(info.value)
    assert info.value.point == 4


def test_big_projector_residual_is_refused_naming_the_worst_point():
    pairs = projector_pairs(noise_px=0.3)
    pairs[5] = ((pairs[5][0][0] + 25, pairs[5][0][1]), pairs[5][1])
    msg = refused(fit_from_points, grid=GRID, projector=pairs)
    assert "the projector fit's RMS residual is" in msg and "above the 3 px limit" in msg
    assert "points[5]" in msg
    # A looser limit accepts the same points.
    assert fit_from_points(grid=GRID, projector=pairs, limits=Limits(projector_px=20)).projector


def test_mirrored_projector_is_refused():
    pairs = [((1920 - p[0], p[1]), t) for p, t in projector_pairs()]
    assert "flips the image" in refused(fit_from_points, grid=GRID, projector=pairs)


def test_near_singular_homography_is_refused():
    table = [grid_point(GRID, *g) for g in [(0, 0), (40, 0), (40, 24), (0, 24)]]
    pixels = [(0, 0), (1900, 0), (1900, 40), (0, 40)]      # the table squashed to a strip
    assert "near-singular" in refused(fit_projector, pixels, table)


# -- robot --------------------------------------------------------------------------------

@pytest.mark.parametrize("seed", [2, 3, 4])
def test_rigid_fit_recovers_the_base_pose_within_a_millimetre_and_a_tenth_of_a_degree(seed):
    cal = fit_from_points(grid=GRID, robot=robot_pairs(seed=seed)).robot
    base = cal.base
    assert math.hypot(base.x - BASE.x, base.y - BASE.y) < 0.001
    assert abs(base.yaw - BASE.yaw) < 0.1
    assert 0.05 < cal.rms_mm < 0.6 and cal.tilt_deg < 0.2
    p = np.array([0.3, 0.4, 0.05])
    assert np.allclose(cal.robot_to_table(cal.table_to_robot(p)), p)
    assert np.allclose(cal.robot_to_table(cal.robot), cal.table, atol=0.001)


def test_robot_fit_refusals():
    pairs = robot_pairs()
    rb, tb = [r for r, _ in pairs], [t for _, t in pairs]
    assert "at least 3 touched points, got 2" in refused(fit_robot, rb[:2], tb[:2])
    line = robot_pairs(points=[(4, 4), (12, 4), (20, 4), (36, 4)])
    assert "lie on one line" in refused(fit_robot, [r for r, _ in line], [t for _, t in line])
    assert "points[0] and points[3] are the same table point" in refused(
        fit_robot, rb[:3] + [rb[3]], tb[:3] + [tb[0]])
    bad = [list(r) for r in rb]
    bad[2][0] += 0.015                              # a touch 15 mm off
    msg = refused(fit_robot, bad, tb)
    assert msg.startswith("the robot fit's RMS residual is ")
    assert "mm, above the 2 mm limit: check the touched points (the worst is points[2]" in msg


def test_tilted_robot_base_is_refused():
    tilt = np.eye(4)
    c, s = math.cos(math.radians(3)), math.sin(math.radians(3))
    tilt[1:3, 1:3] = [[c, -s], [s, c]]
    pairs = robot_pairs(noise_m=0.0)
    rb = [(tilt @ np.append(r, 1))[:3] for r, _ in pairs]
    assert "tilted 3.0°" in refused(fit_robot, rb, [t for _, t in pairs])


# -- the file -----------------------------------------------------------------------------

def test_save_and_load_round_trip(tmp_path):
    cal = fit_from_points(grid=GRID, projector=projector_pairs(0.3), robot=robot_pairs(),
                          date="2024-05-14", name="bench")
    path = tmp_path / "cal" / "bench.yaml"
    save_calibration(path, cal)
    back = load_calibration(path)
    assert (back.name, back.date, back.grid, back.file) == ("bench", "2024-05-14", GRID, str(path))
    assert np.allclose(back.projector.homography, cal.projector.homography, rtol=1e-8)
    assert np.allclose(back.robot.matrix, cal.robot.matrix, atol=1e-9)
    assert back.projector.rms_px == pytest.approx(cal.projector.rms_px, abs=1e-6)
    assert back.robot.base.yaw == pytest.approx(cal.robot.base.yaw, abs=1e-6)
    assert "grid: [20, 12]" in path.read_text()        # grid points are written as such


def test_shipped_ws1_calibration_matches_the_scene():
    cal = load_calibration(REPO / "calibration" / "ws1.yaml")
    scene = load_scene_file(REPO / "scenes" / "ws1_table.yaml")
    assert cal.grid == scene.grid
    base, want = cal.robot.base, scene.robot_base
    assert math.hypot(base.x - want.x, base.y - want.y) < 0.001 and abs(base.yaw - want.yaw) < 0.1
    assert cal.robot.rms_mm < 1.0 and cal.projector.rms_px < 1.0
    corners = [(0, 0), (1.0, 0), (1.0, 0.6), (0, 0.6)]       # the image covers the table
    px = cal.projector.to_pixels(corners)
    assert (px >= -0.5).all() and (px[:, 0] < 1920).all() and (px[:, 1] < 1080).all()


def edited(tmp_path, old: str, new: str) -> Path:
    text = (REPO / "calibration" / "ws1.yaml").read_text()
    assert old in text
    path = tmp_path / "ws1.yaml"
    path.write_text(text.replace(old, new, 1))
    return path


def line_of(path: Path, needle: str) -> int:
    return next(i for i, line in enumerate(path.read_text().splitlines(), 1) if needle in line)


def load_error(path: Path) -> str:
    with pytest.raises(ConfigError) as info:
        load_calibration(path)
    return str(info.value)


def test_malformed_file_names_file_and_line(tmp_path):
    path = edited(tmp_path, "  rms_px:", "  rms_pix:")
    msg = load_error(path)
    assert msg.startswith(f"{path}:{line_of(path, 'rms_pix')}: projector.rms_pix: unknown key")
    path = edited(tmp_path, "grid: [20, 12]}", "grid: [20, twelve]}")
    assert f"{path}:{line_of(path, 'twelve')}: projector.points[4].grid[1]: expected a number" \
        in load_error(path)


def test_hand_edited_matrix_and_bad_points_in_the_file_are_caught(tmp_path):
    text = (REPO / "calibration" / "ws1.yaml").read_text()
    row = text.split("  homography:")[1].splitlines()[1]
    path = edited(tmp_path, row, row.replace("[1", "[2", 1))
    msg = load_error(path)
    assert msg.startswith(f"{path}:{line_of(path, 'homography:')}: projector.homography: ")
    assert "does not match what the points give" in msg
    path = edited(tmp_path, "grid: [32, 4]}", "grid: [8, 4]}")     # a robot point given twice
    msg = load_error(path)
    assert msg.startswith(f"{path}:{line_of(path, 'robot: [0.62017')}: robot.points[1]: ")
    assert "points[0] and points[1] are the same table point" in msg


def test_unquoted_date_is_read_as_text(tmp_path):
    path = edited(tmp_path, 'date: "2024-05-14"', "date: 2024-05-14")
    assert load_calibration(path).date == "2024-05-14"

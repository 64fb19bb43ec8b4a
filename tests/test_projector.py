"""Projector feedback (paper 5.1.3, Figure 5) drawn through the calibration's homography."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from rosa.engine.messages import CubeMessage, ProjectorFrame, ProjectorItem, Selection, Spot
from rosa.plugins.scene.calibration import Calibration, ProjectorCalibration, fit_from_points, grid_point
from rosa.plugins.scene.grid import Grid
from rosa.plugins.scene.projector import (
    FRAME_LINE,
    POINTER_RADIUS,
    ProjectorError,
    frame_for,
    render_frame,
    save_png,
    square,
    summary,
)

GRID = Grid(columns=40, rows=24)
GREEN, WHITE, RED, BLACK = (0, 255, 0), (255, 255, 255), (0, 0, 255), (0, 0, 0)
STRAIGHT = np.array([[1800.0, 0.0, 0.0], [0.0, 1800.0, 0.0], [0.0, 0.0, 1.0]])
# A projector off to one side and tilted: strong keystone, rotation and shear.
SKEWED = np.array([[1500.0, 250.0, 120.0], [-120.0, 1300.0, 80.0], [0.25, 0.3, 1.0]])


def calibrated(h: np.ndarray) -> ProjectorCalibration:
    table = [grid_point(GRID, x, y) for x in (0, 20, 40) for y in (0, 12, 24)]
    pixels = cv2.perspectiveTransform(np.array(table).reshape(-1, 1, 2), h).reshape(-1, 2)
    return fit_from_points(grid=GRID, projector=list(zip(pixels.tolist(), table))).projector


def render(cal: ProjectorCalibration, *items: ProjectorItem) -> np.ndarray:
    return render_frame(ProjectorFrame(items), cal, GRID)


def at(image: np.ndarray, uv) -> tuple[int, ...]:
    return tuple(int(c) for c in image[int(round(uv[1])), int(round(uv[0]))])


def pixels_by_distance(image: np.ndarray, polygon: np.ndarray, margin: float = 1.5):
    """Colours of the pixels well inside and well outside ``polygon`` (pixels), near it."""
    x0, y0 = np.floor(polygon.min(axis=0)).astype(int) - 6
    x1, y1 = np.ceil(polygon.max(axis=0)).astype(int) + 6
    contour = polygon.astype(np.float32).reshape(-1, 1, 2)
    inside, outside = set(), set()
    for v in range(y0, y1 + 1):
        for u in range(x0, x1 + 1):
            d = cv2.pointPolygonTest(contour, (float(u), float(v)), True)
            if d > margin:
                inside.add(tuple(int(c) for c in image[v, u]))
            elif d < -margin:
                outside.add(tuple(int(c) for c in image[v, u]))
    return inside, outside


def colours(image: np.ndarray) -> set[tuple[int, int, int]]:
    """Every BGR colour in the image."""
    codes = np.unique(image.astype(np.int32) @ np.array([1 << 16, 1 << 8, 1]))
    return {(int(c >> 16), int(c >> 8) & 255, int(c) & 255) for c in codes}


def bbox(image: np.ndarray, colour) -> tuple[int, int, int, int]:
    vs, us = np.nonzero(np.all(image == colour, axis=2))
    return us.min(), vs.min(), us.max(), vs.max()


@pytest.mark.parametrize("h", [STRAIGHT, SKEWED], ids=["straight", "skewed"])
def test_cube_highlight_is_green_exactly_on_the_projected_footprint(h):
    cal = calibrated(h)
    image = render(cal, ProjectorItem("cube_highlight", cell=(18, 8)))
    footprint = cal.to_pixels(square(GRID, (18, 8), GRID.cube / 2))
    inside, outside = pixels_by_distance(image, footprint)
    assert inside == {GREEN} and outside == {BLACK}
    assert at(image, cal.to_pixels(grid_point(GRID, 18, 8))) == GREEN
    # As many green pixels as the polygon's area, give or take its border pixels.
    contour = footprint.astype(np.float32)
    green = np.all(image == GREEN, axis=2).sum()
    assert abs(green - cv2.contourArea(contour)) < cv2.arcLength(contour, True)


def test_skewed_projector_lands_where_the_corners_project():
    cal = calibrated(SKEWED)
    image = render(cal, ProjectorItem("cube_highlight", cell=(30, 18)))
    corners = cal.to_pixels(square(GRID, (30, 18), GRID.cube / 2))
    centre = corners.mean(axis=0)
    for corner in corners:                   # 2 px inside each corner green, 2 px out black
        d = (centre - corner) / np.linalg.norm(centre - corner)
        assert at(image, corner + 2.5 * d) == GREEN and at(image, corner - 2.5 * d) == BLACK
    u0, v0, u1, v1 = bbox(image, GREEN)
    assert abs(u0 - corners[:, 0].min()) <= 1 and abs(u1 - corners[:, 0].max()) <= 1
    assert abs(v0 - corners[:, 1].min()) <= 1 and abs(v1 - corners[:, 1].max()) <= 1
    # The straight projector puts the same cube somewhere else entirely.
    straight = calibrated(STRAIGHT).to_pixels(grid_point(GRID, 30, 18))
    assert np.linalg.norm(straight - centre) > 50


@pytest.mark.parametrize("h", [STRAIGHT, SKEWED], ids=["straight", "skewed"])
def test_cell_frame_is_a_white_ring_around_the_cell(h):
    cal = calibrated(h)
    image = render(cal, ProjectorItem("cell_frame", cell=(20, 12)))
    inner = cal.to_pixels(square(GRID, (20, 12), GRID.cube / 2))
    outer = cal.to_pixels(square(GRID, (20, 12), GRID.cube / 2 + FRAME_LINE))
    inside, _ = pixels_by_distance(image, inner)
    _, outside = pixels_by_distance(image, outer)
    assert inside == {BLACK} and outside == {BLACK}
    for i in range(4):                       # the middle of each side of the ring is white
        mid = (inner[i] + inner[(i + 1) % 4] + outer[i] + outer[(i + 1) % 4]) / 4
        assert at(image, mid) == WHITE


def test_pointer_dot_at_the_projected_spot_point():
    cal = calibrated(STRAIGHT)
    image = render(cal, ProjectorItem("pointer", point=(0.4137, 0.2261)))
    u, v = cal.to_pixels((0.4137, 0.2261))
    assert at(image, (u, v)) == RED
    u0, v0, u1, v1 = bbox(image, RED)
    assert abs((u0 + u1) / 2 - u) <= 1 and abs((v0 + v1) / 2 - v) <= 1
    assert (u1 - u0) == pytest.approx(2 * POINTER_RADIUS * 1800, abs=2)
    assert colours(image) == {RED, BLACK}


@pytest.mark.parametrize("h", [STRAIGHT, SKEWED], ids=["straight", "skewed"])
def test_dwell_frame_narrows_as_progress_grows(h):
    cal = calibrated(h)
    boxes = {}
    for progress in (0.0, 0.4, 0.8, 1.0):
        image = render(cal, ProjectorItem("dwell_frame", cell=(20, 12), progress=progress))
        boxes[progress] = bbox(image, WHITE)
    widths = {p: b[2] - b[0] for p, b in boxes.items()}
    assert widths[0.0] > widths[0.4] > widths[0.8] > widths[1.0]
    if h is STRAIGHT:                        # 3 footprints at 0, 1.4 at 0.8, one at 1
        for p, scale in ((0.0, 3.0), (0.8, 1.4), (1.0, 1.0)):
            assert widths[p] == pytest.approx((GRID.cube * scale + 2 * FRAME_LINE) * 1800, abs=2)
    centre = cal.to_pixels(grid_point(GRID, 20, 12))
    for u0, v0, u1, v1 in boxes.values():   # narrowing onto the cell, not drifting
        assert u0 < centre[0] < u1 and v0 < centre[1] < v1


def test_frame_for_a_dwelling_spot_and_a_selected_cube():
    spot = Spot(point=(0.41, 0.22, 0.0), cell=(16, 9), dwell=0.6, timestamp=3.5)
    frame = frame_for(spot, selected=CubeMessage("A", "black", (18.0, 8.0, 1.0)))
    assert [i.kind for i in frame.items] == ["cube_highlight", "dwell_frame", "pointer"]
    assert frame.timestamp == 3.5
    assert summary(frame) == "projector: cube (18, 8) green, dwell (16, 9) 60 %, pointer at (0.41, 0.22) m"
    still = frame_for(spot, dwell=0.0)
    assert [i.kind for i in still.items] == ["cell_frame", "pointer"]
    done = frame_for(spot, dwell=1.0, selection=Selection(cell=(16, 9)))
    assert [i.kind for i in done.items] == ["cell_frame", "pointer"]
    assert summary(ProjectorFrame()) == "projector: dark"


def test_rendered_frame_for_figure_5(tmp_path):
    cal = calibrated(SKEWED)
    spot = Spot(point=(0.41, 0.22, 0.0), cell=(16, 9), dwell=0.6)
    image = render_frame(frame_for(spot, selected=(10, 8)), cal, GRID, size=(1280, 720))
    assert image.shape == (720, 1280, 3)
    assert at(image, cal.to_pixels(grid_point(GRID, 10, 8))) == GREEN
    assert at(image, cal.to_pixels((0.41, 0.22))) == RED
    path = save_png(image, tmp_path / "out" / "figure5.png")
    assert np.array_equal(cv2.imread(str(path)), image)


def test_colours_default_per_kind_and_unknown_colours_are_refused():
    cal = calibrated(STRAIGHT)
    image = render(cal, ProjectorItem("cell_frame", cell=(20, 12), color="#ff8000"))
    assert (0, 128, 255) in colours(image)
    with pytest.raises(ProjectorError, match="cannot draw a pointer in colour 'mauve'"):
        render(cal, ProjectorItem("pointer", point=(0.5, 0.3), color="mauve"))
    with pytest.raises(ProjectorError, match="no projector part"):
        render_frame(ProjectorFrame(), Calibration(grid=GRID, name="bench"), GRID)

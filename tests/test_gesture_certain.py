"""Certain cells (plugins/gesture/spot.py CertainCells, through the Pointer): from a tracker as
noisy as a webcam's pose model, the grid frame a user sees appears only once the steady
hold's mean is certain of its cell, then never flips while the hand holds still; a real move
to the neighbouring cell is followed; the laser dot follows the point throughout; the
Kinect's defaults are unchanged."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import write, write_alive_chart
from rosa.engine.clock import SimClock
from rosa.engine.errors import ConfigError
from rosa.engine.messages import KINECT_JOINTS, Spot
from rosa.engine.workstation import load_workstation
from rosa.plugins.gesture.config import settings
from rosa.plugins.gesture.hold import HoldParams
from rosa.plugins.gesture.kinematic import Person, corrected_aim
from rosa.plugins.gesture.pointer import Pointer, PointingConfig
from rosa.plugins.gesture.spot import CertainCells, Dwell
from rosa.plugins.scene.grid import Grid
from rosa.plugins.scene.projector import frame_for

GRID = Grid(columns=40, rows=24)
ALICE = Person(0.5, -0.30)
NAMES = list(KINECT_JOINTS)
RIGHT = {"Left": "open", "Right": "finger"}
RATE = 15.0                      # a camera's bodies a second
SD = 0.012                       # metres per joint and axis, afresh each frame (a webcam's ~1.3 cm)
CERTAIN = PointingConfig(filter=None, hysteresis=0.3, dwell=2.0, hold=HoldParams(settle=4), certainty=2.0)


def pointing(cells: list[tuple[float, float]], seconds: float, seed: int, config: PointingConfig = CERTAIN):
    """The aims of a person holding still at each of ``cells`` (grid units) for ``seconds``,
    moving from one to the next at once, with independent jitter on every joint."""
    rng = np.random.default_rng(seed)
    pointer, aims, k = Pointer(config, GRID), [], 0
    for cell in cells:
        target = (cell[0] * GRID.cell, cell[1] * GRID.cell, 0.0)
        pose = ALICE.pointing(corrected_aim(ALICE, target, config.ray, straight=0.97), straight=0.97)
        for _ in range(int(seconds * RATE)):
            jitter = rng.normal(0.0, SD, (len(NAMES), 3))
            joints = {n: pose[n] + jitter[i] for i, n in enumerate(NAMES)}
            aims.append(pointer.update(joints, RIGHT, k / RATE))
            k += 1
    return aims


def test_the_raw_spot_jitters_by_more_than_half_a_cell_a_frame_as_from_a_webcam():
    aims = pointing([(20, 12)], 4.0, seed=0, config=PointingConfig(filter=None))
    points = np.array([a.point[:2] for a in aims]) / GRID.cell
    assert np.std(points, axis=0).min() > 0.5


@pytest.mark.parametrize("seed", range(6))
def test_on_a_noisy_still_hand_the_cell_appears_once_certain_and_never_flips(seed):
    target = (8 + 5 * seed, 4 + 3 * seed)
    aims = pointing([target], 4.0, seed)
    cells = [a.cell for a in aims]
    first = next(k for k, c in enumerate(cells) if c is not None)
    assert first > 0                                       # not at once: it waits for certainty
    assert set(cells[first:]) == {target}                  # then the right cell, and only it
    assert [a.cell for a in aims if a.selected] == [target]
    # the dwell counts from the hold's start: the selection comes at the dwell, not after
    # the wait for certainty plus the dwell
    assert next(k for k, a in enumerate(aims) if a.selected) / RATE <= CERTAIN.dwell + 0.2


@pytest.mark.parametrize("seed", range(4))
def test_a_hand_held_on_the_border_of_two_cells_shows_one_and_keeps_it(seed):
    cells = [a.cell for a in pointing([(20.5, 12.5)], 4.0, 10 + seed)]
    shown = [c for c in cells if c is not None]
    assert shown and set(shown) <= {(20, 12), (21, 12), (20, 13), (21, 13)}
    first = cells.index(shown[0])
    assert set(cells[first:]) == {shown[0]}


@pytest.mark.parametrize("seed", range(4))
def test_a_real_move_to_the_neighbouring_cell_is_followed_and_selected(seed):
    aims = pointing([(20, 12), (21, 12)], 3.0, 20 + seed)
    later = aims[int(3.0 * RATE):]
    cells = [a.cell for a in later]
    assert cells[-1] == (21, 12)
    assert [a.cell for a in later if a.selected] == [(21, 12)]
    # the frame leaves the first cell (its hold ended), then shows the second and keeps it
    first = cells.index((21, 12))
    assert set(cells[first:]) == {(21, 12)} and set(cells[:first]) <= {(20, 12), None}


def test_the_laser_dot_follows_the_point_while_no_cell_is_certain():
    aims = pointing([(20, 12)], 4.0, seed=1)
    early = [a for a in aims if a.cell is None]
    assert early and all(a.dwell == 0.0 and not a.selected for a in early)
    assert len({a.point for a in early}) == len(early)     # the dot moves with every frame
    frame = frame_for(Spot(point=early[-1].point, cell=None))
    assert [item.kind for item in frame.items] == ["pointer"]


def test_the_kinect_defaults_have_no_certainty_and_a_camera_config_can_set_it():
    assert settings({}).pointing.certainty is None and PointingConfig().certainty is None
    assert settings({"source": 0, "certainty": 3}).pointing.certainty == 3.0
    assert settings({"source": 0, "certainty": False}).pointing.certainty is None
    aims = pointing([(20, 12)], 2.0, seed=2, config=PointingConfig())
    assert all(a.cell is not None for a in aims)           # the smoothed point's cell at once


def test_certainty_without_the_steady_hold_is_refused_with_file_line_and_what_to_do(tmp_path):
    write_alive_chart(tmp_path)
    ws = write(tmp_path, "ws.yaml", """
        workstation: ws
        plugins:
          - use: gesture
            config: {certainty: 2, hold: false}
        charts: [c.yaml]
        """)
    with pytest.raises(ConfigError, match=r"ws.yaml:3: .*certainty needs the steady hold.*give hold"):
        load_workstation(ws, SimClock())


def _hold_frames(cc: CertainCells, dwell: Dwell, frames: list[tuple], dt: float = 1 / RATE):
    """(cell or None, sure, progress, selected) a frame for (mean, stderr, start, held) frames."""
    out = []
    for k, (mean, se, start, held) in enumerate(frames):
        cell, shown, sure, since = cc(np.array(mean, float), np.array([se, se]), np.array(start, float),
                                      np.array(held), k * dt)
        c = (int(cell[0]), int(cell[1])) if shown else None
        out.append((c, bool(sure), *dwell(c, k * dt, float(since) if shown else None, bool(sure))))
    return out


def test_a_hold_started_again_on_the_same_cell_keeps_it_shown_and_selects_once_sure():
    # a hold certain of (5, 5); its change test starts it again (the mean it began with was
    # off by the move's last samples) while the new mean stays on the cell: the frame does
    # not blink, the dwell is not cut, and the selection waits until the new hold is certain
    first = [((5.1, 5.0), 0.05, 0.0, True)] * 10
    again = [((5.3, 4.9), 0.4, 0.7, False)] * 15 + [((5.2, 5.0), 0.08, 0.7, True)] * 3
    seen = _hold_frames(CertainCells(0.3, 2.0), Dwell(1.0), first + again)
    assert [c for c, *_ in seen] == [(5, 5)] * len(seen)
    assert [k for k, (*_, sel) in enumerate(seen) if sel] == [25]       # the first sure frame after 1 s
    assert not any(sure for _, sure, *_ in seen[10:25])
    # while it is not sure the frame does not narrow on, so it never looks selected
    assert max(p for _, _, p, _ in seen[10:25]) == seen[9][2] < 1.0


def test_a_cell_selected_before_its_hold_started_again_is_not_selected_twice():
    first = [((5.0, 5.0), 0.05, 0.0, True)] * 20
    again = [((5.2, 5.0), 0.4, 1.4, False)] * 5 + [((5.1, 5.0), 0.05, 1.4, True)] * 20
    seen = _hold_frames(CertainCells(0.3, 2.0), Dwell(1.0), first + again)
    assert sum(sel for *_, sel in seen) == 1 and all(c == (5, 5) for c, *_ in seen)


def test_a_hold_started_again_away_from_the_cell_hides_it_and_a_certain_neighbour_takes_over():
    first = [((5.0, 5.0), 0.05, 0.0, True)] * 5
    away = [((6.2, 5.0), 0.5, 0.4, False)] * 3                 # beyond the cell's reach: hidden
    seen = _hold_frames(CertainCells(0.3, 2.0), Dwell(2.0), first + away)
    assert [c for c, *_ in seen] == [(5, 5)] * 5 + [None] * 3
    # kept while the new mean is within reach, hidden once it leaves it
    drift = [((5.5, 5.0), 0.5, 0.4, False)] * 3 + [((5.9, 5.0), 0.5, 0.4, False)]
    seen = _hold_frames(CertainCells(0.3, 2.0), Dwell(2.0), first + drift)
    assert [c for c, *_ in seen] == [(5, 5)] * 8 + [None]
    # within reach but the new hold certain of the neighbour: the neighbour, its dwell from
    # the new hold's start (0.4 s), not the first cell's
    near = [((5.75, 5.0), 0.5, 0.4, False)] * 3 + [((5.75, 5.0), 0.01, 0.4, True)] * 10
    seen = _hold_frames(CertainCells(0.3, 2.0), Dwell(0.5), first + near)
    assert [c for c, *_ in seen] == [(5, 5)] * 8 + [(6, 5)] * 10
    # the neighbour appears at 8 / 15 s, with 0.13 s of its dwell since 0.4 s; 0.5 s at 0.9 s
    assert [k for k, (*_, sel) in enumerate(seen) if sel] == [14]
def test_the_laser_dot_steadies_on_the_holds_mean_before_a_cell_may_be_certain():
    config = PointingConfig(filter=None, hysteresis=0.3, dwell=2.0, hold=HoldParams(settle=20, show=4),
                            certainty=2.0)
    aims = pointing([(20, 12)], 3.0, seed=3, config=config)
    points = np.array([a.point[:2] for a in aims]) / GRID.cell
    steps = np.linalg.norm(np.diff(points, axis=0), axis=-1)
    # the raw point jumps by more than half a cell a frame; once the dot is the mean of 4
    # samples and more it moves by a fraction of that, while no cell shows before 20 samples
    assert np.median(steps[:3]) > 0.5 and steps[6:20].max() < np.median(steps[:3]) / 2
    assert all(a.cell is None for a in aims[:19])


def test_after_a_pause_the_dwell_counts_again_from_the_pause_not_from_the_hold():
    # the robot moves while the user keeps pointing: gesture input is paused (paper 5.8);
    # when it ends, the cell is shown again but selected only after a whole dwell
    rng = np.random.default_rng(5)
    pointer, target = Pointer(CERTAIN, GRID), (20 * GRID.cell, 12 * GRID.cell, 0.0)
    pose = ALICE.pointing(corrected_aim(ALICE, target, CERTAIN.ray, straight=0.97), straight=0.97)
    selected = []
    for k in range(int(8.0 * RATE)):
        t = k / RATE
        jitter = rng.normal(0.0, SD, (len(NAMES), 3))
        aim = pointer.update({n: pose[n] + jitter[i] for i, n in enumerate(NAMES)}, RIGHT, t,
                             paused=t < 4.0)
        if aim is not None and aim.selected:
            selected.append(t)
    assert selected and selected[0] >= 4.0 + CERTAIN.dwell - 1e-9

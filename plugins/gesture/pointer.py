"""One body's pointing: which arm points, where its ray meets the table, the smoothed point,
its grid cell with hysteresis and the dwell on it (paper 5.1.2, 5.6, Figure 5).

A camera's pose model moves the whole body by centimetres from one frame to the next (its
placement in depth, ``benchmarks/pose.py``); a person pointing stands still, so with an
``anchor`` filter the ray is moved with that arm's shoulder smoothed on its own, slowly,
which takes the body's shift off the origin and leaves the arm's direction as it is.  The
shoulder is smoothed on every frame the body is seen, pointing or not.

An arm points when its hand state is one of ``hand_states`` (the Kinect's "lasso", here
``finger``, as the paper uses), or, from a tracker that gives no hand state (``none``), when
the arm is stretched: the hand tip at least ``extended`` of the arm's length from the
shoulder.  Its ray must also meet the table top within the grid (``margin`` cells beyond its
edge still count).  When both arms point, the one already pointing keeps it, else the
straighter.  A pointing lost for less than ``lost`` seconds (the tracker missed a frame or
two) keeps the filter, the cell and the dwell; a longer loss starts them again.

With ``certainty`` (and a ``hold``) the cell is not the smoothed point's but the one the
steady hold's mean is certain of (``spot.CertainCells``, ``certainty`` standard errors to
either side inside the cell widened by ``hysteresis``): until then the aim has no cell (the
laser-pointer dot alone), and the dwell counts from the hold's start, or from the end of a
pause if that came later.  A hold started again whose mean stays on the cell keeps it shown,
selectable once the new hold is certain of it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from rosa.plugins.scene.grid import Grid

from .filters import OneEuroParams, Smoother
from .hold import HoldParams, SteadyHold
from .rays import SIDES, Joints, hit_plane, joint_name, ray
from .spot import Cells, CertainCells, Dwell


@dataclass(frozen=True)
class PointingConfig:
    # ray, filter and hysteresis: what benchmarks/pointing.py chooses on its dev split
    ray: str = "fused"
    filter: OneEuroParams | None = field(default_factory=lambda: OneEuroParams(
        min_cutoff=1.0, beta=4.0, d_cutoff=1.0, median=3))                 # None: raw points
    dwell: float = 1.0            # seconds on one cell until it is selected
    hysteresis: float = 0.4       # cells beyond a cell's own half-width before the spot leaves it
    hand_states: tuple[str, ...] = ("finger",)
    extended: float = 0.9         # with hand state "none": tip-to-shoulder share of arm length
    lost: float = 0.3             # seconds without pointing that keep the dwell going
    margin: float = 0.5           # cells beyond the grid's edge that still count as the table
    anchor: OneEuroParams | None = None   # the shoulder's own filter (None: the ray as it is)
    hold: HoldParams | None = None        # the steady hold's mean while the point holds still
    certainty: float | None = None        # with hold: standard errors the mean must be in its cell by


# a camera's bodies (MediaPipe Pose, the hand model's hands, the camera side's steadied
# placement): the shoulder anchor (none: the placement is steadied already), hysteresis, dwell,
# steady hold and certain cells chosen by benchmarks/pointing.py on its dev split with the pose
# and hand models' measured jitter in image mode (the camera side's default pose_mode), at a
# camera's frame rate; with certain cells the table point's filter moves the laser dot alone,
# chosen there as the one whose dot keeps closest to where the arm points during a move
CAMERA_POINTING = PointingConfig(
    filter=OneEuroParams(min_cutoff=1.0, beta=4.0, d_cutoff=1.0, median=3), hysteresis=0.3,
    dwell=3.0, anchor=None, hold=HoldParams(drift=0.5, threshold=12.0, settle=20, show=12), certainty=2.0)


@dataclass(frozen=True)
class Aim:
    """Where one body points on this frame."""

    side: str                     # "Left" or "Right"
    point: tuple[float, float, float]   # smoothed, table metres, on the table top
    cell: tuple[int, int] | None  # None: no cell shown yet (the dot alone)
    dwell: float                  # 0..1
    selected: bool                # the dwell completed on this frame


def straightness(joints: Joints, side: str) -> float:
    """Shoulder-to-tip distance over the arm's length through the elbow (1: straight)."""
    names = [joint_name(p, side) for p in ("Shoulder", "Elbow", "HandTip")]
    if any(n not in joints for n in names):
        return 0.0
    s, e, t = (np.asarray(joints[n], dtype=float) for n in names)
    length = np.linalg.norm(e - s) + np.linalg.norm(t - e)
    return float(np.linalg.norm(t - s) / length) if length > 0 else 0.0


class Pointer:
    """The pointing pipeline of one tracked body."""

    def __init__(self, config: PointingConfig, grid: Grid) -> None:
        self.config, self.grid = config, grid
        self.filter = Smoother(config.filter) if config.filter is not None else None
        self.hold = SteadyHold(config.hold) if config.hold is not None else None
        self.cells = Cells(config.hysteresis)
        self.certain = (CertainCells(config.hysteresis, config.certainty)
                        if config.certainty is not None and self.hold is not None else None)
        self.dwell = Dwell(config.dwell)
        self.anchors = {side: Smoother(config.anchor) for side in SIDES} if config.anchor else {}
        self.shoulders: dict[str, np.ndarray] = {}      # this frame's smoothed shoulders
        self.side: str | None = None
        self.seen: float | None = None          # when it last pointed
        self.pausing = False                    # the last frame was paused
        self.resumed: float | None = None       # the first frame after a pause: no dwell counts before it

    def reset(self) -> None:
        if self.filter is not None:
            self.filter.reset()
        if self.hold is not None:
            self.hold.reset()
        self.cells.reset()
        if self.certain is not None:
            self.certain.reset()
        self.dwell.reset()
        self.side = None

    def _hit(self, side: str, joints: Joints, hand: np.ndarray | None, state: str) -> np.ndarray | None:
        c = self.config
        if state not in c.hand_states and not (state == "none" and straightness(joints, side) >= c.extended):
            return None
        r = ray(c.ray, side, joints, hand)
        if r is None:
            return None
        if side in self.shoulders:
            r = (r[0] + self.shoulders[side] - np.asarray(joints[joint_name("Shoulder", side)], dtype=float),
                 r[1])
        hit, ok = hit_plane(*r)
        if not bool(ok):
            return None
        gx, gy = self.grid.from_table(float(hit[0]), float(hit[1]))
        m = c.margin
        if not (-m <= gx <= self.grid.columns + m and -m <= gy <= self.grid.rows + m):
            return None
        return hit

    def _cell(self, xy: np.ndarray, now: float) -> tuple[tuple[int, int] | None, float | None, bool]:
        """This frame's cell (None: none certain yet), since when the dwell counts on it
        (None: from now, if it is new) and whether it is sure (may be selected)."""
        if self.certain is None or self.hold is None:
            c = self.cells(np.asarray(self.grid.from_table(float(xy[0]), float(xy[1]))))
            return (int(c[0]), int(c[1])), None, True
        h = self.hold
        cell, shown, sure, since = self.certain(h.mean() / self.grid.cell, h.stderr() / self.grid.cell,
                                                h.start, h.held(), now)
        if not bool(shown):
            return None, None, False
        return (int(cell[0]), int(cell[1])), float(since), bool(sure)

    def update(self, joints: Joints, states: Mapping[str, str], now: float,
               hands: Mapping[str, np.ndarray] | None = None, paused: bool = False) -> Aim | None:
        """This frame's aim (None: not pointing at the table).  ``states``: the hand state
        per side ("Left", "Right"); ``paused``: the dwell does not run (the robot moves)."""
        self.shoulders = {side: f(np.asarray(joints[name], dtype=float), now)
                          for side, f in self.anchors.items()
                          if (name := joint_name("Shoulder", side)) in joints}
        hits = {side: h for side in SIDES
                if (h := self._hit(side, joints, (hands or {}).get(side), states.get(side, "none")))
                is not None}
        if not hits:
            if self.seen is None or now - self.seen > self.config.lost:
                self.reset()
            return None
        side = self.side if self.side in hits else max(hits, key=lambda s: straightness(joints, s))
        if side != self.side or (self.seen is not None and now - self.seen > self.config.lost):
            self.reset()
            self.side = side
        self.seen = now
        raw = xy = hits[side][:2]
        if self.filter is not None:
            xy = self.filter(xy, now)
        if self.hold is not None:
            xy = self.hold(raw, now, xy)
        cell, since, sure = self._cell(xy, now)
        if paused:
            self.dwell.reset()
            self.pausing = True
            return Aim(side, (float(xy[0]), float(xy[1]), 0.0), cell, 0.0, False)
        if self.pausing:
            self.pausing, self.resumed = False, now
        if since is not None and self.resumed is not None:
            since = max(since, self.resumed)
        progress, selected = self.dwell(cell, now, since, sure)
        return Aim(side, (float(xy[0]), float(xy[1]), 0.0), cell, progress, selected)

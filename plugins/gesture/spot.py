"""The *Spot*'s grid cell with hysteresis, and the dwell that turns it into a *Selection*.

Paper 5.1.2: "the spot jumps to the nearest grid position".  Snapping alone flickers when the
hand holds still near the border of two cells, since the jitter of the skeleton carries the
point back and forth across it.  :class:`Cells` keeps the current cell until the point is
more than ``0.5 + margin`` cells from its grid point along x or y (a square around it a
``margin`` wider on every side than the cell's own), and only then snaps to the nearest.  A
jitter smaller than the margin never changes the cell; a move to the next cube (two cells
away) is taken at once.

:class:`CertainCells`: from a tracker as noisy as a webcam's pose model, the point jitters by
more than a cell from frame to frame, and even a steady hold's mean (``hold.SteadyHold``) is
near a border for its first samples.  So the cell is shown only once the hold's mean is
certain enough to lie in it: its confidence region (``z`` standard errors to either side)
inside the cell widened by ``margin``, as :class:`Cells`' hysteresis widens it.  A cell once
shown changes only when the region lies wholly outside that widened cell and inside the
next one's (the mean, sure of it, has drifted on), or when the hold ends: a next hold whose
mean stays in the widened cell keeps it shown, and it is *sure* (selectable) again once that
hold is certain of it, or moves to another cell that hold is certain of; a next hold whose
mean leaves the widened cell hides it (the point moved: no cell until a hold is certain).
Until a cell is shown the laser-pointer dot alone follows the point.

:class:`Dwell` (Figure 5): the frame narrows while the spot stays on one cell, and after
``seconds`` on it the cell is selected, once; another cell starts it again.  It counts from
``since`` where the caller knows when the evidence for the cell began (a hold's start), so
that the wait for certainty is part of the dwell, not added to it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


class Cells:
    """Grid cells with hysteresis over ``(..., 2)`` points in grid units."""

    def __init__(self, margin: float) -> None:
        self.margin = margin
        self.cell: np.ndarray | None = None

    def reset(self) -> None:
        self.cell = None

    def __call__(self, grid_xy: np.ndarray) -> np.ndarray:
        """The cell (integer grid point, ``(..., 2)``) for points in grid units."""
        g = np.asarray(grid_xy, dtype=float)
        nearest = np.floor(g + 0.5).astype(int)
        if self.cell is None or self.cell.shape != nearest.shape:
            self.cell = nearest
        else:
            leave = np.abs(g - self.cell).max(axis=-1) > 0.5 + self.margin
            self.cell = np.where(leave[..., None], nearest, self.cell)
        return self.cell.copy()


class CertainCells:
    """The cells a steady hold's mean is certain of, over ``(..., 2)`` points in grid units.

    A hold that starts again while a cell is shown (its change test found that the mean it
    began with was off: the samples at the end of the move that brought the hand there, or a
    drift) keeps that cell shown while its new mean stays within the cell's reach (the cell
    widened by the hysteresis), so that the frame does not blink off and on while the hand
    holds still; but the cell is only *sure* again once the new hold is certain of it, and
    until then the dwell cannot complete on it (:class:`Dwell`'s ``sure``).  A new mean
    beyond the reach, or certain of another cell, hides or moves the cell as for a first
    hold."""

    def __init__(self, margin: float, z: float) -> None:
        self.margin, self.z = margin, z
        self.reset()

    def reset(self) -> None:
        self.cell: np.ndarray | None = None     # (..., 2) the cell shown, where shown
        self.shown = np.zeros(0, dtype=bool)    # (...)
        self.sure = np.zeros(0, dtype=bool)     # (...) shown and certain in the hold it is in
        self.start = np.zeros(0)                # (...) the start of the hold it was last seen in
        self.since = np.zeros(0)                # (...) when the evidence for the cell began

    def __call__(self, mean: np.ndarray, stderr: np.ndarray, start: np.ndarray, held: np.ndarray,
                 now: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The cell (integer grid point, ``(..., 2)``), whether it is shown and whether it is
        sure (``(...)`` each), and since when it is supported (the hold's start where it
        appeared in the hold, ``now`` where the mean drifted on to it), for a hold's ``mean``
        and ``stderr`` in grid units, its ``start`` and whether it is ``held`` (has its
        settle samples)."""
        g, se = np.asarray(mean, dtype=float), np.asarray(stderr, dtype=float)
        start = np.asarray(start, dtype=float)
        nearest = np.floor(g + 0.5).astype(int)
        reach, spread = 0.5 + self.margin, self.z * se
        if self.cell is None or self.cell.shape != nearest.shape:
            self.cell = nearest
            self.shown, self.sure = (np.zeros(nearest.shape[:-1], dtype=bool) for _ in range(2))
            self.start, self.since = start.copy(), start.copy()
        held = np.asarray(held, dtype=bool)
        certain = held & (np.abs(g - nearest) + spread <= reach).all(axis=-1)
        mine = (nearest == self.cell).all(axis=-1)
        # shown and sure in the hold that goes on; shown in a new hold (or one not sure yet)
        kept = self.shown & self.sure & held & (start == self.start)
        off = np.abs(g - self.cell)                    # the mean's distance from the shown cell
        pending = self.shown & ~kept & (off <= reach).all(axis=-1)
        beyond = (off - spread > reach).any(axis=-1)
        moved = kept & certain & beyond                # the mean, sure of it, drifted on
        again = pending & certain                      # the new hold is certain: of it, or of another
        appear = ~(kept | pending) & certain
        take = moved | (again & ~mine) | appear
        self.cell = np.where(take[..., None], nearest, self.cell)
        self.since = np.where(appear | (again & ~mine), start, np.where(moved, now, self.since))
        self.sure = kept | again | appear
        self.shown, self.start = kept | pending | appear, start.copy()
        return self.cell.copy(), self.shown.copy(), self.sure.copy(), self.since.copy()


@dataclass
class Dwell:
    """How long the spot has stayed on one cell, as progress 0..1, and the selection at 1."""

    seconds: float
    cell: tuple[int, int] | None = None
    since: float = 0.0
    done: bool = False
    reached: float = 0.0          # the progress on the last frame the cell was sure

    def reset(self) -> None:
        self.cell, self.done, self.reached = None, False, 0.0

    def __call__(self, cell: tuple[int, int] | None, now: float,
                 since: float | None = None, sure: bool = True) -> tuple[float, bool]:
        """The dwell progress on ``cell`` at ``now`` (counted from ``since`` when the cell is
        new, default ``now``), and whether it is selected now (once).  ``None``: no cell is
        shown, nothing dwells.  Not ``sure`` (:class:`CertainCells`: shown while a new hold
        makes sure of it): the time goes on counting, but the progress shown stays where it
        was when the cell was last sure (the frame does not look selected when it is not),
        and the selection waits until it is sure."""
        if cell != self.cell:
            self.cell, self.since, self.done, self.reached = cell, now if since is None else since, False, 0.0
        if cell is None:
            return 0.0, False
        held = max(0.0, now - self.since)
        # frames 1/30 s apart add up to a hair short of a whole second
        progress = 1.0 if held + 1e-9 >= self.seconds else held / self.seconds
        if not sure:
            return min(progress, self.reached), False
        self.reached = progress
        if progress >= 1.0 and not self.done:
            self.done = True
            return 1.0, True
        return progress, False

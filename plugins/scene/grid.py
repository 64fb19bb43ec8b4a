"""Table grid geometry (paper 5.1): 2.5 cm grid, 5 cm cubes, table and robot frames.

The table frame has its origin where projector pixel [0, 0] meets the table, x along the
table, y across it (away from the user), z up, in metres.  A *grid position* ``(x, y)`` is a
grid point, ``(x * cell, y * cell)`` in metres; a cube stands *centred* on a grid point, so a
5 cm cube covers the 2 × 2 cells around its point and two cubes side by side have points two
apart.  The level ``z`` of a ``CubeMessage`` position counts from 1 on the table; the centre
of a cube at level ``z`` is ``(z - 0.5) * cube_size`` above the table.  A cube bridging two
neighbours (the pyramid) stands on the grid point halfway between them, one level up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Grid:
    cell: float = 0.025          # metres between grid points
    columns: int = 40            # grid points run 0..columns along x
    rows: int = 28               # and 0..rows along y
    cube: float = 0.05           # cube edge, metres

    @property
    def span(self) -> int:
        """Grid units per cube edge (2 for 5 cm cubes on a 2.5 cm grid)."""
        return round(self.cube / self.cell)

    def contains(self, x: float, y: float) -> bool:
        """Whether a cube centred on ``(x, y)`` lies wholly on the table."""
        half = self.span / 2
        return half <= x <= self.columns - half and half <= y <= self.rows - half

    def to_table(self, x: float, y: float, z: float = 1) -> tuple[float, float, float]:
        """Grid position and level -> centre of the cube there, table metres."""
        return (x * self.cell, y * self.cell, (z - 0.5) * self.cube)

    def from_table(self, px: float, py: float) -> tuple[float, float]:
        """Table metres -> grid units (not snapped)."""
        return (px / self.cell, py / self.cell)

    def snap(self, px: float, py: float) -> tuple[int, int]:
        """Table metres -> the nearest grid point (the paper's Spot 'jumps' there)."""
        gx, gy = self.from_table(px, py)
        return (int(math.floor(gx + 0.5)), int(math.floor(gy + 0.5)))

    def level_of(self, height: float) -> int:
        """Height of a cube's centre above the table -> its level (1 = on the table)."""
        return max(1, int(round(height / self.cube + 0.5)))


@dataclass(frozen=True)
class Pose2D:
    """The robot base in the table frame: position in metres and yaw in degrees."""

    x: float
    y: float
    yaw: float = 0.0

    def matrix(self) -> np.ndarray:
        """4×4 transform from the robot base frame to the table frame."""
        c, s = math.cos(math.radians(self.yaw)), math.sin(math.radians(self.yaw))
        m = np.eye(4)
        m[:2, :2] = [[c, -s], [s, c]]
        m[0, 3], m[1, 3] = self.x, self.y
        return m


def table_to_base(base_to_table: np.ndarray, point: tuple[float, float, float]) -> np.ndarray:
    """A table-frame point expressed in the robot base frame."""
    p = np.append(np.asarray(point, dtype=float), 1.0)
    return (np.linalg.inv(base_to_table) @ p)[:3]


def base_to_table(base_to_table_m: np.ndarray, point: tuple[float, float, float]) -> np.ndarray:
    p = np.append(np.asarray(point, dtype=float), 1.0)
    return (base_to_table_m @ p)[:3]

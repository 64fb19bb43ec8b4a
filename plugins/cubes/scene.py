"""The virtual cubes on the table (paper 5.3.1): letter, colour and position of each.

A cube is known by its letter and colour.  Its position is a grid position ``(x, y, level)``
(see ``rosa.plugins.scene.grid``), or one of the paper's special positions ``IN_GRIPPER``
``(0, 0, -1)`` and ``WITH_USER`` ``(0, 0, 99)``.  The initial positions are kept for "put
everything back".
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field

from rosa.engine.messages import IN_GRIPPER, WITH_USER, CubeMessage, RobotAction

from ..scene.grid import Grid

Key = tuple[str, str]                 # (letter, colour)
Pos = tuple[float, float, float]


def key_of(cube: CubeMessage) -> Key:
    return (cube.letter or "", cube.color or "")


def name(key: Key) -> str:
    return f"{key[1]} {key[0]}"


def where(pos: Pos) -> str:
    if pos == IN_GRIPPER:
        return "in the gripper"
    if pos == WITH_USER:
        return "with you"
    x, y, z = pos
    return f"at ({x:g}, {y:g})" + (f" on level {z:g}" if z > 1 else "")


def on_table(pos: Pos) -> bool:
    return pos != IN_GRIPPER and pos != WITH_USER


@dataclass
class CubeScene:
    grid: Grid
    cubes: dict[Key, Pos] = field(default_factory=dict)
    initial: dict[Key, Pos] = field(default_factory=dict)

    @classmethod
    def from_cubes(cls, grid: Grid, cubes: Iterable[CubeMessage]) -> CubeScene:
        positions = {key_of(c): tuple(float(v) for v in c.position) for c in cubes}
        return cls(grid, dict(positions), dict(positions))

    def copy(self) -> CubeScene:
        return CubeScene(self.grid, dict(self.cubes), self.initial)

    def __iter__(self) -> Iterator[tuple[Key, Pos]]:
        return iter(sorted(self.cubes.items()))

    def messages(self) -> tuple[CubeMessage, ...]:
        return tuple(CubeMessage(letter=k[0], color=k[1], position=p) for k, p in self)

    # -- queries --------------------------------------------------------------------
    def in_gripper(self) -> Key | None:
        return next((k for k, p in self.cubes.items() if p == IN_GRIPPER), None)

    def with_user(self) -> list[Key]:
        return sorted(k for k, p in self.cubes.items() if p == WITH_USER)

    def overlaps(self, x: float, y: float, level: float, exclude: Key | None = None) -> list[Key]:
        """Cubes at ``level`` whose footprint overlaps a cube centred on ``(x, y)``."""
        span = self.grid.span
        return sorted(k for k, (cx, cy, cz) in self._table(exclude)
                      if cz == level and abs(cx - x) < span and abs(cy - y) < span)

    def covering(self, x: float, y: float, exclude: Key | None = None) -> list[Key]:
        """Cubes whose footprint covers grid point ``(x, y)``, highest first."""
        half = self.grid.span / 2
        hits = [(cz, k) for k, (cx, cy, cz) in self._table(exclude)
                if abs(cx - x) <= half and abs(cy - y) <= half]
        return [k for _, k in sorted(hits, reverse=True)]

    def on_top_of(self, key: Key) -> list[Key]:
        """Cubes resting on ``key`` (directly, or bridging it and a neighbour)."""
        x, y, z = self.cubes[key]
        return self.overlaps(x, y, z + 1)

    def resting_level(self, x: float, y: float, exclude: Key | None = None) -> int:
        """The level a cube dropped on ``(x, y)`` would come to rest at."""
        span = self.grid.span
        levels = [cz for k, (cx, cy, cz) in self._table(exclude)
                  if abs(cx - x) < span and abs(cy - y) < span]
        return int(max(levels, default=0)) + 1

    def supports(self, x: float, y: float, level: float, exclude: Key | None = None) -> bool:
        """Whether a cube at ``(x, y, level)`` stands: on the table, directly on one cube,
        or across two touching neighbours (paper 5.3.3: the pyramid)."""
        if level == 1:
            return True
        below = {(cx, cy) for k, (cx, cy, cz) in self._table(exclude) if cz == level - 1}
        if (x, y) in below:
            return True
        half = self.grid.span / 2
        return ({(x - half, y), (x + half, y)} <= below) or ({(x, y - half), (x, y + half)} <= below)

    def _table(self, exclude: Key | None) -> list[tuple[Key, Pos]]:
        return [(k, p) for k, p in self.cubes.items() if on_table(p) and k != exclude]

    # -- changes --------------------------------------------------------------------
    def apply(self, action: RobotAction) -> None:
        """Update the scene as the robot reports an action done (its ``cube`` field)."""
        if action.cube is not None and action.cube.letter and action.cube.color \
                and isinstance(action.cube.position, tuple):
            self.cubes[key_of(action.cube)] = tuple(action.cube.position)

    def move(self, key: Key, pos: Pos) -> None:
        self.cubes[key] = tuple(float(v) for v in pos)

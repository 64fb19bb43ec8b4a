"""The virtual cubes on the table (paper 5.3.1): letter, colour and position of each.

A cube is known by its id (its number in the scene file, from 1), so two cubes of the same
letter and colour are told apart; the letter and colour are what it shows.  Its position is a
grid position ``(x, y, level)`` (see ``rosa.plugins.scene.grid``), or one of the paper's
special positions ``IN_GRIPPER`` ``(0, 0, -1)`` and ``WITH_USER`` ``(0, 0, 99)``.  The initial
positions are kept for "put everything back".
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field

from rosa.engine.messages import IN_GRIPPER, WITH_USER, CubeMessage, RobotAction

from ..scene.grid import Grid
from ..scene.layout import overlap, stands_on

Key = int                             # the cube's id
Kind = tuple[str, str]                # (letter, colour)
Pos = tuple[float, float, float]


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
    kinds: dict[Key, Kind] = field(default_factory=dict)

    @classmethod
    def from_cubes(cls, grid: Grid, cubes: Iterable[CubeMessage]) -> CubeScene:
        """The scene of ``cubes``; one without an id gets its place in the list, from 1."""
        cubes = list(cubes)
        ids = [c.id if c.id is not None else i + 1 for i, c in enumerate(cubes)]
        positions = {k: tuple(float(v) for v in c.position) for k, c in zip(ids, cubes)}
        kinds = {k: (c.letter or "", c.color or "") for k, c in zip(ids, cubes)}
        return cls(grid, dict(positions), dict(positions), kinds)

    def copy(self) -> CubeScene:
        return CubeScene(self.grid, dict(self.cubes), self.initial, self.kinds)

    def order(self, key: Key) -> tuple[str, str, Key]:
        """Sort key: by letter, colour, then id (so listings read alphabetically)."""
        return (*self.kinds[key], key)

    def sorted(self, keys: Iterable[Key]) -> list[Key]:
        return sorted(keys, key=self.order)

    def name(self, key: Key) -> str:
        letter, color = self.kinds[key]
        return f"{color} {letter}"

    def twins(self, key: Key) -> list[Key]:
        """The other cubes with the same letter and colour as ``key``."""
        return [k for k, kind in self.kinds.items() if kind == self.kinds[key] and k != key]

    def __iter__(self) -> Iterator[tuple[Key, Pos]]:
        return iter((k, self.cubes[k]) for k in self.sorted(self.cubes))

    def message(self, key: Key) -> CubeMessage:
        letter, color = self.kinds[key]
        return CubeMessage(letter=letter, color=color, position=self.cubes[key], id=key)

    def messages(self) -> tuple[CubeMessage, ...]:
        return tuple(self.message(k) for k, _ in self)

    def find(self, msg: CubeMessage) -> Key | None:
        """The cube a report names: by id, else by letter and colour if only one has them."""
        if msg.id is not None:
            letter, color = self.kinds.get(msg.id, (None, None))
            agrees = letter is not None and msg.letter in (None, letter) and msg.color in (None, color)
            return msg.id if agrees else None
        hits = [k for k, kind in self.kinds.items() if kind == (msg.letter, msg.color)]
        return hits[0] if len(hits) == 1 else None

    # -- queries --------------------------------------------------------------------
    def in_gripper(self) -> Key | None:
        return next((k for k, p in self.cubes.items() if p == IN_GRIPPER), None)

    def with_user(self) -> list[Key]:
        return self.sorted(k for k, p in self.cubes.items() if p == WITH_USER)

    def overlaps(self, x: float, y: float, level: float, exclude: Key | None = None) -> list[Key]:
        """Cubes at ``level`` whose footprint overlaps a cube centred on ``(x, y)``."""
        return self.sorted(k for k, (cx, cy, cz) in self._table(exclude)
                           if cz == level and overlap(self.grid, (cx, cy), (x, y)))

    def covering(self, x: float, y: float, exclude: Key | None = None) -> list[Key]:
        """Cubes whose footprint covers grid point ``(x, y)``, highest first."""
        half = self.grid.span / 2
        hits = [(cz, self.order(k), k) for k, (cx, cy, cz) in self._table(exclude)
                if abs(cx - x) <= half and abs(cy - y) <= half]
        return [k for _, _, k in sorted(hits, reverse=True)]

    def on_top_of(self, key: Key) -> list[Key]:
        """Cubes resting on ``key`` (directly, or bridging it and a neighbour)."""
        x, y, z = self.cubes[key]
        return self.overlaps(x, y, z + 1)

    def resting_level(self, x: float, y: float, exclude: Key | None = None) -> int:
        """The level a cube dropped on ``(x, y)`` would come to rest at."""
        levels = [cz for k, (cx, cy, cz) in self._table(exclude) if overlap(self.grid, (cx, cy), (x, y))]
        return int(max(levels, default=0)) + 1

    def supports(self, x: float, y: float, level: float, exclude: Key | None = None) -> bool:
        """Whether a cube at ``(x, y, level)`` stands: on the table, directly on one cube,
        or across two touching neighbours (paper 5.3.3: the pyramid)."""
        if level == 1:
            return True
        below = {(cx, cy) for k, (cx, cy, cz) in self._table(exclude) if cz == level - 1}
        return stands_on(self.grid, x, y, below)

    def _table(self, exclude: Key | None) -> list[tuple[Key, Pos]]:
        return [(k, p) for k, p in self.cubes.items() if on_table(p) and k != exclude]

    # -- changes --------------------------------------------------------------------
    def apply(self, action: RobotAction) -> None:
        """Update the scene as the robot reports an action done (its ``cube`` field)."""
        if action.cube is not None and isinstance(action.cube.position, tuple):
            key = self.find(action.cube)
            if key is not None:
                self.cubes[key] = tuple(action.cube.position)

    def move(self, key: Key, pos: Pos) -> None:
        self.cubes[key] = tuple(float(v) for v in pos)

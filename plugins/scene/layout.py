"""Where cubes can stand on the grid: the rules a scene file's layout and a robot move obey.

A cube stands centred on a whole grid point, on one of the levels 1 (the table) to
:data:`MAX_LEVEL`.  Two cubes on one level overlap when their centres are less than a cube
edge (``grid.span`` grid units) apart in both x and y: with 5 cm cubes on a 2.5 cm grid, a
cube one grid point beside another would stand half inside it.  A cube above level 1 stands
directly on one cube or across two touching neighbours (the pyramid, paper 5.3.3); anything
else floats or overhangs and falls.

:func:`check_layout` refuses a scene file's layout that breaks one of these rules, with the
reason, naming the file and line of the cube at fault.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

from rosa.engine.errors import ConfigError, Where
from rosa.engine.messages import CubeMessage

from .grid import Grid

MAX_LEVEL = 5
"""The highest level a cube may stand on (and the robot stacks to)."""

XY = tuple[float, float]


def overlap(grid: Grid, a: XY, b: XY) -> bool:
    """Whether cubes centred on grid positions ``a`` and ``b`` on one level overlap."""
    return abs(a[0] - b[0]) < grid.span and abs(a[1] - b[1]) < grid.span


def stands_on(grid: Grid, x: float, y: float, below: set[XY]) -> bool:
    """Whether a cube at ``(x, y)`` is held up by cubes centred on ``below`` (one level down):
    directly on one of them, or across two neighbours in a row."""
    if (x, y) in below:
        return True
    half = grid.span / 2
    return ({(x - half, y), (x + half, y)} <= below) or ({(x, y - half), (x, y + half)} <= below)


def _name(cube: CubeMessage) -> str:
    return f"{cube.color} {cube.letter}"


def _at(cube: CubeMessage) -> str:
    x, y, z = cube.position
    return f"at ({x:g}, {y:g})" + (f" on level {z:g}" if z != 1 else "")


def check_cube(grid: Grid, cube: CubeMessage, where: Where) -> None:
    """One cube's own position: a whole level from 1 to MAX_LEVEL, a grid point, on the table."""
    x, y, z = cube.position
    if z != int(z):
        raise ConfigError(where, f"the {_name(cube)} has level {z:g}: a level is a whole number "
                                 "(1 on the table, 2 on one cube, ...)")
    if not 1 <= z <= MAX_LEVEL:
        raise ConfigError(where, f"the {_name(cube)} has level {z:g}: a cube in a scene stands on "
                                 f"the table or on other cubes, levels 1 to {MAX_LEVEL}")
    if x != int(x) or y != int(y):
        raise ConfigError(where, f"the {_name(cube)} at ({x:g}, {y:g}) is not on a grid point: a "
                                 "cube stands centred on whole grid positions")
    if not grid.contains(x, y):
        raise ConfigError(where, f"the {_name(cube)} at ({x:g}, {y:g}) is off the table (a cube's "
                                 f"centre lies within {grid.span / 2:g}..{grid.columns - grid.span / 2:g}"
                                 f" × {grid.span / 2:g}..{grid.rows - grid.span / 2:g})")


def check_layout(grid: Grid, cubes: Sequence[CubeMessage], places: Sequence[Where]) -> None:
    """Refuse cubes that overlap on one level, or that float or overhang above level 1.

    ``places[i]`` is where ``cubes[i]`` is written; each cube's own position has passed
    :func:`check_cube`.  Overlaps are found through buckets a cube edge wide, so a large
    file is checked in linear time."""
    span = grid.span
    buckets: dict[tuple[float, int, int], list[int]] = {}
    for i, cube in enumerate(cubes):
        x, y, z = cube.position
        bx, by = math.floor(x / span), math.floor(y / span)
        for j in _near(buckets, z, bx, by):
            other = cubes[j]
            if overlap(grid, (x, y), other.position[:2]):
                raise ConfigError(places[i], _overlap_reason(grid, cube, other, j, places[j]))
        buckets.setdefault((z, bx, by), []).append(i)
    levels: dict[float, set[XY]] = {}
    for cube in cubes:
        levels.setdefault(cube.position[2], set()).add(tuple(cube.position[:2]))
    for i, cube in enumerate(cubes):
        x, y, z = cube.position
        if z == 1:
            continue
        below = levels.get(z - 1, set())
        if stands_on(grid, x, y, below):
            continue
        under = [p for p in below if overlap(grid, (x, y), p)]
        if not under:
            raise ConfigError(places[i], f"the {_name(cube)} {_at(cube)} floats: there is no cube "
                                         f"under it on level {z - 1:g}")
        raise ConfigError(places[i], f"the {_name(cube)} {_at(cube)} would overhang and fall: a cube "
                                     "stands directly on one cube or across two neighbours")


def _near(buckets: dict, z: float, bx: int, by: int) -> Iterable[int]:
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            yield from buckets.get((z, bx + dx, by + dy), ())


def _overlap_reason(grid: Grid, cube: CubeMessage, other: CubeMessage, j: int, where: Where) -> str:
    ref = f"cubes[{j}]" + (f", line {where.line}" if where.line else "")
    if cube.position == other.position:
        return (f"the {_name(cube)} is in the same place as the {_name(other)} ({ref}), {_at(cube)}: "
                "two cubes cannot be in one place")
    return (f"the {_name(cube)} {_at(cube)} overlaps the {_name(other)} {_at(other)} ({ref}): "
            f"{grid.cube * 100:g} cm cubes on a {grid.cell * 100:g} cm grid stand at least "
            f"{grid.span} grid points apart")

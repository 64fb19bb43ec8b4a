"""A table's description in YAML: grid, robot base, and the cubes' initial layout.

::

    scene: ws1 table
    grid: {cell: 0.025, columns: 40, rows: 28, cube: 0.05}
    robot_base: {x: 0.5, y: 0.86, yaw: -90}      # table metres, degrees
    cubes:
      - {letter: R, color: black, position: [6, 6, 1]}

Both the cube logic and the robot's simulation read the same file, so the virtual cubes and
the simulated ones start in the same places.  Cubes may repeat a letter and colour (two black
O to spell ROBOT); each cube's ``id`` is its number in the list, from 1.  A layout no table
could hold (two cubes in one place, a fractional level, a cube floating or overhanging, off
the grid) is refused with the reason (:mod:`.layout`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from rosa.engine.errors import ConfigError, MessageError, Where
from rosa.engine.messages import CubeMessage
from rosa.engine.schema import Validator
from rosa.engine.yamlfile import read_yaml

from .grid import Grid, Pose2D
from .layout import check_cube, check_layout

NUMBER = {"type": "number"}
SCHEMA = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "RoSA scene (table, robot base, cubes)",
    "type": "object",
    "additionalProperties": False,
    "required": ["scene", "cubes"],
    "properties": {
        "scene": {"type": "string"},
        "description": {"type": "string"},
        "grid": {
            "type": "object", "additionalProperties": False,
            "properties": {"cell": {"type": "number", "exclusiveMinimum": 0},
                           "columns": {"type": "integer", "minimum": 2},
                           "rows": {"type": "integer", "minimum": 2},
                           "cube": {"type": "number", "exclusiveMinimum": 0}},
        },
        "robot_base": {
            "type": "object", "additionalProperties": False, "required": ["x", "y"],
            "properties": {"x": NUMBER, "y": NUMBER, "yaw": NUMBER},
        },
        "cubes": {
            "type": "array",
            "items": {
                "type": "object", "additionalProperties": False,
                "required": ["letter", "color", "position"],
                "properties": {
                    "letter": {"type": "string"},
                    "color": {"enum": ["black", "white"]},
                    "position": {"type": "array", "items": {"type": "number"},
                                 "minItems": 3, "maxItems": 3},
                },
            },
        },
    },
}


@dataclass(frozen=True)
class SceneFile:
    """A loaded scene file.  Each cube has its ``id``: its number in the file, from 1, which
    tells two cubes of the same letter and colour apart everywhere (cube logic, robot, view)."""

    name: str
    file: str
    grid: Grid
    robot_base: Pose2D
    cubes: tuple[CubeMessage, ...]

    def cube(self, cube_id: int) -> CubeMessage:
        """The cube ``cube_id`` where the scene file puts it."""
        return self.cubes[cube_id - 1]

    def label(self, cube_id: int) -> str:
        """'black O' (for messages)."""
        cube = self.cube(cube_id)
        return f"{cube.color} {cube.letter}"

    def find(self, letter: str, color: str, nth: int | None = None) -> int:
        """The id of the cube with ``letter`` and ``color``; where there are several, ``nth``
        says which, counting from 1 in the file's order.  ValueError saying why if none."""
        ids = [c.id for c in self.cubes if (c.letter, c.color) == (letter, color)]
        if not ids:
            raise ValueError(f"the scene has no {color} {letter}")
        if nth is None:
            if len(ids) > 1:
                raise ValueError(f"the scene has {len(ids)} {color} {letter}: say which, counting "
                                 f"from 1 in the scene file (1 to {len(ids)})")
            return ids[0]
        if not 1 <= nth <= len(ids):
            raise ValueError(f"the scene has {len(ids)} {color} {letter}, not a number {nth}")
        return ids[nth - 1]


def load_scene_file(path: str | Path) -> SceneFile:
    """Read and check a scene file: every cube stands on the grid, none overlaps another,
    none floats or overhangs (:mod:`.layout`); a ConfigError names the file and line."""
    data = read_yaml(path)
    root = Where(str(path), getattr(data, "line", 1))
    Validator(SCHEMA).validate(data, root)
    grid = Grid(**dict(data.get("grid") or {}))
    if grid.span < 1:
        raise ConfigError(root.child("grid", data.line_of("grid")),
                          f"a cube of {grid.cube:g} m is narrower than half a grid cell ({grid.cell:g} m)")
    base = data.get("robot_base") or {"x": grid.columns * grid.cell / 2,
                                      "y": grid.rows * grid.cell + 0.15}
    cubes, places = [], []
    cw = root.child("cubes", data.line_of("cubes"))
    for i, raw in enumerate(data["cubes"]):
        at = cw.child(i, data["cubes"].line_of(i))
        try:
            cube = CubeMessage(letter=raw["letter"], color=raw["color"],
                               position=tuple(raw["position"]), id=i + 1)
        except MessageError as exc:
            raise ConfigError(at, str(exc)) from None
        check_cube(grid, cube, at)
        cubes.append(cube)
        places.append(at)
    check_layout(grid, cubes, places)
    return SceneFile(data["scene"], str(path), grid, Pose2D(**dict(base)), tuple(cubes))

"""A table's description in YAML: grid, robot base, and the cubes' initial layout.

::

    scene: ws1 table
    grid: {cell: 0.025, columns: 40, rows: 28, cube: 0.05}
    robot_base: {x: 0.5, y: 0.86, yaw: -90}      # table metres, degrees
    cubes:
      - {letter: R, color: black, position: [6, 6, 1]}

Both the cube logic and the robot's simulation read the same file, so the virtual cubes and
the simulated ones start in the same places.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from rosa.engine.errors import ConfigError, MessageError, Where
from rosa.engine.messages import CubeMessage
from rosa.engine.schema import Validator
from rosa.engine.yamlfile import read_yaml

from .grid import Grid, Pose2D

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
    name: str
    file: str
    grid: Grid
    robot_base: Pose2D
    cubes: tuple[CubeMessage, ...]


def load_scene_file(path: str | Path) -> SceneFile:
    data = read_yaml(path)
    root = Where(str(path), getattr(data, "line", 1))
    Validator(SCHEMA).validate(data, root)
    grid = Grid(**dict(data.get("grid") or {}))
    base = data.get("robot_base") or {"x": grid.columns * grid.cell / 2,
                                      "y": grid.rows * grid.cell + 0.15}
    cubes = []
    seen: dict[tuple[str, str], int] = {}
    cw = root.child("cubes", data.line_of("cubes"))
    for i, raw in enumerate(data["cubes"]):
        at = cw.child(i, data["cubes"].line_of(i))
        try:
            cube = CubeMessage(letter=raw["letter"], color=raw["color"], position=tuple(raw["position"]))
        except MessageError as exc:
            raise ConfigError(at, str(exc)) from None
        key = (cube.letter, cube.color)
        if key in seen:
            raise ConfigError(at, f"two {cube.color} cubes {cube.letter}: cubes are told apart by "
                                  f"letter and colour (the other is cubes[{seen[key]}])")
        seen[key] = i
        x, y, _ = cube.position
        if not grid.contains(x, y):
            raise ConfigError(at, f"cube {cube.color} {cube.letter} at ({x:g}, {y:g}) is off the "
                                  f"table (grid 0..{grid.columns} × 0..{grid.rows})")
        cubes.append(cube)
    return SceneFile(data["scene"], str(path), grid, Pose2D(**dict(base)), tuple(cubes))

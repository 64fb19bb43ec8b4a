"""The cube plugin's panel in the live view: the table as a grid of letters, and the cubes in
the gripper and with the user beside it."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

from rich.console import Group
from rich.text import Text

GRID_CELLS = (24, 16)   # the table grid shown at least, in 2.5 cm cells (x, y)
GRID_CHARS = (28, 8)    # the most characters the grid may take (columns, rows)
LABEL = 10              # width of the labels beside the grid
CUBE_STYLES = {"black": "bold white on black", "white": "black on white"}


def _line(*parts: str | Text | tuple[str, str]) -> Text:
    return Text.assemble(*parts, no_wrap=True, overflow="ellipsis")


def _cube(raw: Any) -> tuple[str, Any, tuple[int, int, int]] | None:
    """Letter, colour and grid position of a CubeMessage or a dict; None when not placed."""
    get = raw.get if isinstance(raw, Mapping) else lambda k: getattr(raw, k, None)
    try:
        x, y, z = (int(v) for v in get("position"))
    except (TypeError, ValueError):     # no position, or "spot"
        return None
    return str(get("letter") or "?")[:1], get("color"), (x, y, z)


def scene_grid(cubes: Iterable[Any], chars: tuple[int, int] = GRID_CHARS
               ) -> tuple[list[Text], list[Text], list[Text]]:
    """The table as character rows (top row first), and the cubes in the gripper and with
    the user.  A 5 cm cube spans 2x2 cells from its lower-left cell; the top of a stack is
    drawn, with its level beside the letter."""
    placed, gripper, user = [], [], []
    for raw in cubes:
        if (cube := _cube(raw)) is None:
            continue
        letter, color, (x, y, z) = cube
        style = CUBE_STYLES.get(color or "", "reverse")
        if z < 0:
            gripper.append(Text(letter, style))
        elif z >= 99:
            user.append(Text(letter, style))
        else:
            placed.append((z, x, y, letter, style))
    cols = max([GRID_CELLS[0]] + [x + 2 for _, x, _, _, _ in placed])
    rows = max([GRID_CELLS[1]] + [y + 2 for _, _, y, _, _ in placed])
    sx, sy = -(-cols // chars[0]), -(-rows // chars[1])       # cells per character
    w, h = -(-cols // sx), -(-rows // sy)
    grid: list[list[tuple[str, str]]] = [[("·", "dim")] * w for _ in range(h)]
    for z, x, y, letter, style in sorted(placed, key=lambda c: c[0]):   # the top cube last
        cx, cy = x // sx, y // sy
        for gy in range(max(cy, 0), min((y + 1) // sy + 1, h)):
            for gx in range(max(cx, 0), min((x + 1) // sx + 1, w)):
                char = " "
                if (gx, gy) == (cx, cy):
                    char = letter
                elif gy == cy and gx == cx + 1 and z > 1:
                    char = str(z) if z < 10 else "+"
                grid[gy][gx] = (char, style)
    return [_line(*row) for row in reversed(grid)], gripper, user


def table_panel(scene: Any) -> Group | Text:
    """The grid with the cubes in the gripper and with the user labelled beside it."""
    if scene is None:
        return Text("no scene", "dim")
    grid, gripper, user = scene_grid(scene)
    labels = [Text()] * max(0, len(grid) - 2) + [
        Text("gripper ", "dim") + Text(" ").join(gripper), Text("user ", "dim") + Text(" ").join(user)]
    rows = max(len(grid), len(labels))
    labels, grid = labels + [Text()] * (rows - len(labels)), grid + [Text()] * (rows - len(grid))
    for i, label in enumerate(labels):
        labels[i] = label.copy()
        labels[i].truncate(LABEL, pad=True)
    return Group(*(_line(label, row) for label, row in zip(labels, grid)))

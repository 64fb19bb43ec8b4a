"""Images the simulation is painted with, drawn with OpenCV at build time (nothing downloaded).

- :func:`cube_face`: one face of a letter cube, the letter in the opposite colour with a thin
  bevel line, used for all six faces of the cube's ``cube`` texture.
- :func:`grid_image`: the table top over the grid, with the 2.5 cm grid lines and a thread
  hole at every grid point (paper 5.1), every fourth line darker; pixel (0, 0) is the grid's
  far left corner, so the image maps onto the grid with image rows running down table y.

Images are RGB ``uint8`` arrays; :func:`png` encodes one as PNG bytes for MuJoCo's assets.
"""

from __future__ import annotations

import cv2
import numpy as np
from rosa.plugins.scene.grid import Grid

BLACK = (28, 28, 30)
WHITE = (236, 234, 228)


def cube_face(letter: str, color: str, size: int = 128) -> np.ndarray:
    """A face of the ``color`` cube with ``letter`` (RGB, ``size`` x ``size``)."""
    bg, fg = (BLACK, WHITE) if color == "black" else (WHITE, BLACK)
    img = np.full((size, size, 3), bg, dtype=np.uint8)
    edge = max(2, size // 40)
    cv2.rectangle(img, (edge, edge), (size - 1 - edge, size - 1 - edge),
                  tuple(int(0.5 * a + 0.5 * b) for a, b in zip(bg, fg)), max(1, size // 64))
    font, thick = cv2.FONT_HERSHEY_DUPLEX, max(2, size // 16)
    scale = 1.0
    (w, h), _ = cv2.getTextSize(letter, font, scale, thick)
    scale = 0.62 * size / max(w, h)
    (w, h), base = cv2.getTextSize(letter, font, scale, thick)
    org = ((size - w) // 2, (size + h) // 2)
    cv2.putText(img, letter, org, font, scale, fg, thick, cv2.LINE_AA)
    return img


def grid_image(grid: Grid, px_per_cell: int = 16) -> np.ndarray:
    """The grid area of the table, ``columns`` x ``rows`` cells (RGB)."""
    w, h = grid.columns * px_per_cell + 1, grid.rows * px_per_cell + 1
    img = np.full((h, w, 3), (128, 132, 136), dtype=np.uint8)     # brushed metal
    noise = np.random.default_rng(0).integers(-6, 7, size=(h, w, 1))  # fixed seed: deterministic
    img = np.clip(img.astype(int) + noise, 0, 255).astype(np.uint8)
    for i in range(grid.columns + 1):
        x = i * px_per_cell
        cv2.line(img, (x, 0), (x, h - 1), (90, 94, 98) if i % 4 else (60, 62, 66), 1)
    for j in range(grid.rows + 1):
        y = j * px_per_cell
        cv2.line(img, (0, y), (w - 1, y), (90, 94, 98) if j % 4 else (60, 62, 66), 1)
    r = max(1, px_per_cell // 6)
    for i in range(grid.columns + 1):
        for j in range(grid.rows + 1):
            cv2.circle(img, (i * px_per_cell, j * px_per_cell), r, (40, 40, 44), -1, cv2.LINE_AA)
    return img[::-1].copy()       # image row 0 at table y = rows (MuJoCo's v runs up table y)


def png(img: np.ndarray) -> bytes:
    """RGB array -> PNG bytes."""
    ok, buf = cv2.imencode(".png", cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
    if not ok:
        raise RuntimeError("OpenCV could not encode a texture as PNG")
    return buf.tobytes()

"""Frames that say their own number, and a video of them: the vision tests check which frame
a reader got by its grey level (JPEG in a video keeps it within a few)."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def shade(k: int) -> np.ndarray:
    """Frame ``k``: a 64 x 48 picture whose grey level is 10 k."""
    return np.full((48, 64, 3), 10 * k, np.uint8)


def number(frame: np.ndarray) -> int:
    """The number of a frame made by :func:`shade`."""
    return round(float(frame.mean()) / 10)


def write_video(path: Path, frames: int, fps: float = 10.0) -> Path:
    """A motion-JPEG video of ``frames`` numbered frames at ``fps``."""
    import cv2

    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), fps, (64, 48))
    for k in range(frames):
        writer.write(shade(k))
    writer.release()
    return path

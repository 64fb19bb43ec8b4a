"""Where a camera plugin's frames come from: a camera, a stream, a video, images.

A source is named in the workstation file (``source:``): a camera by its OpenCV device index
(``0``) or a stream URL (``rtsp://...``, ``http://...``), a video file, a folder of images
(shown in name order, ``fps`` a second), one image, or ``none``.  Every source answers
:meth:`Source.frame_at`: the RGB frame shown ``t`` seconds after the start.  A file or a
folder can answer that for any ``t``, so on a simulated clock frame ``k`` is the one at
``t = k / fps`` and every run sees the same frames; a camera shows only what it sees now
(``live``), so it is read on the wall clock alone.  A source that cannot be opened, or
stops giving frames, is one :class:`SourceError` sentence.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from rosa.engine.errors import RosaError

IMAGE_SUFFIXES = frozenset({".png", ".jpg", ".jpeg", ".bmp", ".webp", ".tif", ".tiff", ".ppm", ".pgm"})
FAILED_READS = 30      # a camera that fails this many reads in a row is gone (about a second)
RECENT = 16            # a file's frames kept decoded: two plugins reading it at their own rates
                       # (:mod:`.shared`) ask for frames a little apart, never decoded twice


class SourceError(RosaError):
    """A frame source cannot be opened or read: one sentence naming it."""


def _cv2() -> Any:
    try:
        import cv2
    except ImportError as exc:
        raise SourceError(f"reading a camera or video needs OpenCV ({exc}): "
                          "pip install 'rosa-engine[vision]'") from None
    return cv2


def _quietly(cv2: Any, open_it: Callable[[], Any]) -> Any:
    """``open_it()`` with OpenCV's own warnings held back (a missing camera is our one
    sentence, not its log lines on the terminal under the live view)."""
    log = getattr(getattr(cv2, "utils", None), "logging", None)
    if log is None:
        return open_it()
    level = log.getLogLevel()
    log.setLogLevel(log.LOG_LEVEL_ERROR)
    try:
        return open_it()
    finally:
        log.setLogLevel(level)


@dataclass(frozen=True)
class SourceSpec:
    """A parsed ``source:``: ``kind`` is device, url, video, images or none; ``target`` the
    device index, URL or path."""

    kind: str
    target: int | str | Path | None = None

    def __str__(self) -> str:
        if self.kind == "device":
            return f"camera {self.target}"
        if self.kind == "none":
            return "no source"
        return str(self.target)

    @property
    def live(self) -> bool:
        """A camera or stream: frames exist only as they come."""
        return self.kind in ("device", "url")


def parse_source(value: int | str, path: Callable[[str], Path]) -> SourceSpec:
    """The source a config names; ``path`` resolves a relative path (to the workstation
    file).  A path is a folder of images, an image (by its suffix) or a video file."""
    if isinstance(value, int) and not isinstance(value, bool):
        return SourceSpec("device", value)
    text = str(value).strip()
    if text == "none":
        return SourceSpec("none")
    if text.isdigit():
        return SourceSpec("device", int(text))
    if "://" in text:
        return SourceSpec("url", text)
    resolved = path(text)
    if resolved.is_dir():
        return SourceSpec("images", resolved)
    if resolved.suffix.lower() in IMAGE_SUFFIXES:
        return SourceSpec("images", resolved)
    return SourceSpec("video", resolved)


class Recent(OrderedDict[int, np.ndarray]):
    """A file's last :data:`RECENT` frames by index."""

    def keep(self, k: int, frame: np.ndarray) -> None:
        self[k] = frame
        while len(self) > RECENT:
            self.popitem(last=False)


class Source(Protocol):
    live: bool
    name: str

    def frame_at(self, t: float) -> np.ndarray | None:
        """The RGB frame (H, W, 3, uint8) shown ``t`` seconds after the start, or None
        when the source has ended."""
        ...

    def close(self) -> None: ...


class CameraSource:
    """A camera or stream through OpenCV; each call returns the newest frame."""

    live = True

    def __init__(self, spec: SourceSpec) -> None:
        cv2 = _cv2()
        self.name = str(spec)
        self.cap = _quietly(cv2, lambda: cv2.VideoCapture(spec.target))
        if not self.cap.isOpened():
            self.cap.release()
            raise SourceError(f"cannot open {self.name}: no such device, or another program "
                              "uses it (give another index or a video file as source:)")
        self.cap.set(cv2.CAP_PROP_BUFFERSIZE, 1)     # the newest frame, not a stale one
        self.failures = 0
        self.cvt = cv2.cvtColor
        self.code = cv2.COLOR_BGR2RGB

    def frame_at(self, t: float) -> np.ndarray | None:
        ok, bgr = self.cap.read()
        if not ok or bgr is None:
            self.failures += 1
            if self.failures >= FAILED_READS:
                raise SourceError(f"{self.name} stopped giving frames (unplugged?)")
            return None
        self.failures = 0
        return self.cvt(bgr, self.code)

    def close(self) -> None:
        self.cap.release()


class VideoSource:
    """A video file; frame ``k`` is shown at ``k / fps`` (the file's own rate, or ``fps``
    where the file does not say); ``loop`` starts it again at its end."""

    live = False

    def __init__(self, spec: SourceSpec, fps: float | None = None, loop: bool = False) -> None:
        cv2 = _cv2()
        path = Path(str(spec.target))
        self.name = str(path)
        if not path.is_file():
            raise SourceError(f"{path}: no such video file")
        self.cv2 = cv2
        self.path, self.loop = path, loop
        self.cap = self._open()
        own = self.cap.get(cv2.CAP_PROP_FPS)
        self.fps = float(own) if own and own > 0 and math.isfinite(own) else float(fps or 25.0)
        count = int(self.cap.get(cv2.CAP_PROP_FRAME_COUNT) or 0)
        self.count = count if count > 0 else None
        self.pos = 0                        # index of the next frame grab() gives
        self.recent: Recent = Recent()

    def _open(self) -> Any:
        cap = self.cv2.VideoCapture(str(self.path))
        if not cap.isOpened():
            cap.release()
            raise SourceError(f"{self.path}: cannot read this video (not a video, or a "
                              "format OpenCV cannot decode)")
        return cap

    def frame_at(self, t: float) -> np.ndarray | None:
        k = math.floor(max(t, 0.0) * self.fps + 1e-6)
        if self.loop and self.count:
            k %= self.count
        if k in self.recent:
            return self.recent[k]
        if k < self.pos:                    # looped round: read from the start again
            self.cap.release()
            self.cap, self.pos = self._open(), 0
        while self.pos <= k:
            if not self.cap.grab():
                if self.loop and self.pos > 0 and self.count is None:
                    self.count = self.pos       # the file did not say how long it is
                    return self.frame_at(t)
                return None
            self.pos += 1
        ok, bgr = self.cap.retrieve()
        if not ok:
            return None
        frame = self.cv2.cvtColor(bgr, self.cv2.COLOR_BGR2RGB)
        self.recent.keep(k, frame)
        return frame

    def close(self) -> None:
        self.cap.release()


class ImageSource:
    """The images of a folder in name order (or one image), ``fps`` a second; ``loop``
    starts again after the last, else the last stays up for one frame and the source ends."""

    live = False

    def __init__(self, spec: SourceSpec, fps: float = 1.0, loop: bool = False) -> None:
        self.cv2 = _cv2()
        path = Path(str(spec.target))
        self.name = str(path)
        if path.is_dir():
            self.files = sorted(p for p in path.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES)
            if not self.files:
                raise SourceError(f"{path}: no images in this folder (expected "
                                  f"{', '.join(sorted(IMAGE_SUFFIXES))})")
        elif path.is_file():
            self.files = [path]
        else:
            raise SourceError(f"{path}: no such image or folder")
        self.fps, self.loop = fps, loop or len(self.files) == 1 and not path.is_dir()
        self.recent: Recent = Recent()

    def frame_at(self, t: float) -> np.ndarray | None:
        k = math.floor(max(t, 0.0) * self.fps + 1e-6)
        if self.loop:
            k %= len(self.files)
        elif k >= len(self.files):
            return None
        if k in self.recent:
            return self.recent[k]
        bgr = self.cv2.imread(str(self.files[k]), self.cv2.IMREAD_COLOR)
        if bgr is None:
            raise SourceError(f"{self.files[k]}: cannot read this image")
        frame = self.cv2.cvtColor(bgr, self.cv2.COLOR_BGR2RGB)
        self.recent.keep(k, frame)
        return frame

    def close(self) -> None:
        self.recent.clear()


def open_source(spec: SourceSpec, fps: float | None = None, loop: bool = False) -> Source | None:
    """Open what ``spec`` names (None for ``none``); :class:`SourceError` if it cannot be."""
    if spec.kind == "none":
        return None
    if spec.live:
        return CameraSource(spec)
    if spec.kind == "video":
        return VideoSource(spec, fps, loop)
    return ImageSource(spec, fps or 1.0, loop)

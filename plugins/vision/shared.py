"""One opened frame source per camera or file in a workstation, read by every camera plugin
that names it: :func:`open_shared`.

Most camera drivers let one program stream a device once, so the face and gesture plugins
cannot each open ``source: 0``.  Each asks the workstation (``PluginContext.shared``) for
the :class:`SharedFrames` of its source and reads it through a :class:`Reader` of its own:
the first reader opens the source, the last to close closes it.  A camera is read by one
capture thread that keeps the newest frame; each reader gets the newest one it has not had
yet, so two plugins analysing at different rates both see the camera as it is now.  A file
is read under a lock, the frame for a time being the same whoever asks, and frame 0 is shown
at one time for every reader (:meth:`Reader.origin`), so that the face plugin's boxes and
the gesture plugin's bodies at one time are about one frame.

The objects live on the workstation (its ``shared`` store), not in the process, so two
workstations in one process each open their own.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

import numpy as np

from .sources import Source, SourceSpec, open_source

WAIT = 1.0          # seconds a reader of a camera waits for a frame before it has none


def source_key(spec: SourceSpec, fps: float | None, loop: bool) -> str:
    """Who shares: every reader of one camera or stream; of a file, those that play it
    alike (the same ``fps`` and ``loop``)."""
    key = f"rosa.vision.source:{spec.kind}:{spec.target}"
    return key if spec.live else f"{key}:{fps}:{loop}"


class SharedFrames:
    """One source and its readers: opened by the first :meth:`reader`, closed when the last
    reader closes (and opened again by a later one)."""

    def __init__(self, spec: SourceSpec, fps: float | None, loop: bool,
                 opener: Callable[..., Source | None] = open_source) -> None:
        self.spec, self.fps, self.loop, self.opener = spec, fps, loop, opener
        self.source: Source | None = None
        self.readers = 0
        self.opened = 0                     # times the source was opened (what tests check)
        self.started: float | None = None   # when frame 0 is shown (a file)
        self.lock = threading.Lock()
        self.fresh = threading.Condition(self.lock)
        self.newest: np.ndarray | None = None
        self.count = 0                      # camera: frames captured so far
        self.failure: BaseException | None = None
        self.thread: threading.Thread | None = None
        self.stopping = threading.Event()

    def reader(self) -> Reader:
        """A reader of this source, opening it if nobody reads it yet (SourceError if it
        cannot be opened)."""
        with self.lock:
            if self.source is None:
                source = self.opener(self.spec, self.fps, self.loop)
                if source is None:
                    raise ValueError(f"{self.spec} is no source to read")
                self.source, self.opened = source, self.opened + 1
                self.started, self.failure, self.newest, self.count = None, None, None, 0
            self.readers += 1
            return Reader(self, self.source.live, self.source.name)

    def _capture(self, source: Source) -> None:
        try:
            while not self.stopping.is_set():
                frame = source.frame_at(0.0)
                if frame is None:
                    continue
                with self.fresh:
                    self.newest, self.count = frame, self.count + 1
                    self.fresh.notify_all()
        except Exception as exc:            # handed to every reader, never lost with the thread
            with self.fresh:
                self.failure = exc
                self.fresh.notify_all()

    def newest_after(self, count: int) -> tuple[np.ndarray | None, int]:
        """A camera's newest frame once it is newer than frame ``count`` (None after
        :data:`WAIT` seconds without one), and its number."""
        with self.fresh:
            if self.thread is None and self.source is not None:
                self.stopping.clear()
                self.thread = threading.Thread(target=self._capture, args=(self.source,),
                                               name="rosa-camera-capture", daemon=True)
                self.thread.start()
            self.fresh.wait_for(lambda: self.count > count or self.failure is not None, WAIT)
            if self.failure is not None:
                raise self.failure
            if self.count <= count:
                return None, count
            return self.newest, self.count

    def frame_at(self, t: float) -> np.ndarray | None:
        """A file's frame at ``t`` seconds after frame 0."""
        with self.lock:
            if self.source is None:
                return None
            return self.source.frame_at(t)

    def origin(self, now: float) -> float:
        """When frame 0 is shown: ``now`` for the first reader to ask, that time for the rest."""
        with self.lock:
            if self.started is None:
                self.started = now
            return self.started

    def release(self) -> None:
        """One reader less; the last one closes the source."""
        with self.lock:
            self.readers -= 1
            if self.readers > 0 or self.source is None:
                return
            source, thread, self.source, self.thread = self.source, self.thread, None, None
        self.stopping.set()
        if thread is not None:
            thread.join(timeout=5)
        source.close()


class Reader:
    """One plugin's reading of a shared source, a :class:`~.sources.Source` itself."""

    def __init__(self, frames: SharedFrames, live: bool, name: str) -> None:
        self.frames, self.live, self.name = frames, live, name
        self.seen = 0
        self.closed = False

    def frame_at(self, t: float) -> np.ndarray | None:
        if self.live:
            frame, self.seen = self.frames.newest_after(self.seen)
            return frame
        return self.frames.frame_at(t)

    def origin(self, now: float) -> float:
        """When this source's frame 0 is shown on the workstation clock: the first
        reader's start (``now`` if this one is the first)."""
        return self.frames.origin(now)

    def close(self) -> None:
        if not self.closed:
            self.closed = True
            self.frames.release()


def open_shared(shared: Callable[[str, Callable[[], Any]], Any], spec: SourceSpec,
                fps: float | None = None, loop: bool = False) -> Reader | None:
    """A reader of what ``spec`` names, shared with the workstation's other readers of it
    (``shared`` is ``PluginContext.shared``); None for ``none``; SourceError if it cannot be
    opened."""
    if spec.kind == "none":
        return None
    frames = shared(source_key(spec, fps, loop), lambda: SharedFrames(spec, fps, loop))
    return frames.reader()

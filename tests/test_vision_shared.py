"""One webcam for every camera plugin of a workstation (rosa.plugins.vision.shared): two
plugins configured with the same video file open it once and both see its frames, the same
frame for the same time; a camera whose driver lets it be opened once gives both plugins
frames; a second workstation in the same process opens its own."""

from __future__ import annotations

import threading
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from helpers import engine_for, step, write

cv2 = pytest.importorskip("cv2")

from numbered_video import number, write_video  # noqa: E402
from rosa.engine import PluginContext, hookimpl  # noqa: E402
from rosa.plugins.vision import sources as vision_sources  # noqa: E402
from rosa.plugins.vision.shared import SharedFrames, open_shared  # noqa: E402
from rosa.plugins.vision.sources import SourceSpec, parse_source  # noqa: E402


class Watcher:
    """A camera plugin as the face and gesture plugins read frames: its source through the
    workstation's shared readers, frame ``k`` at ``k / rate`` after the source's frame 0."""

    def __init__(self) -> None:
        self.seen: list[tuple[float, int]] = []          # (time, the frame's number)
        self.reader: Any = None

    @hookimpl
    def rosa_config_schema(self) -> dict:
        return {"type": "object", "properties": {"source": {"type": "string"},
                                                 "rate": {"type": "number"}}}

    @hookimpl
    def rosa_configure(self, config: dict, context: PluginContext) -> None:
        self.spec = parse_source(config["source"], context.path)
        self.rate = float(config["rate"])

    @hookimpl
    def rosa_start(self, context: PluginContext) -> None:
        self.reader = open_shared(context.shared, self.spec)
        self.t0, self.next = self.reader.origin(context.clock.now()), 0

    @hookimpl
    def rosa_tick(self, now: float) -> None:
        while self.t0 + self.next / self.rate <= now + 1e-9:
            frame = self.reader.frame_at(self.next / self.rate)
            if frame is not None:
                self.seen.append((round(self.next / self.rate, 3), number(frame)))
            self.next += 1

    @hookimpl
    def rosa_stop(self) -> None:
        self.reader.close()


@pytest.fixture
def captures(monkeypatch):
    """Every cv2.VideoCapture opened, by what it opened."""
    opened: list[Any] = []
    real = cv2.VideoCapture

    def counting(target: Any, *args: Any) -> Any:
        opened.append(target)
        return real(target, *args)

    monkeypatch.setattr(cv2, "VideoCapture", counting)
    return opened


def station(tmp_path: Path, name: str, video: Path) -> Any:
    ws = write(tmp_path, f"{name}.yaml", f"""
        workstation: {name}
        plugins:
          - use: test_vision_shared:Watcher
            name: faces
            config: {{source: "{video}", rate: 10}}
          - use: test_vision_shared:Watcher
            name: bodies
            config: {{source: "{video}", rate: 5}}
        """)
    return engine_for(ws)


def test_two_plugins_on_one_video_open_it_once_and_both_see_its_frames(tmp_path, captures):
    video = write_video(tmp_path / "v.avi", 20)
    engine, _, clock = station(tmp_path, "ws", video)
    engine.start()
    step(engine, clock, 1.0)
    faces, bodies = (engine.loaded.host.plugins[n] for n in ("faces", "bodies"))
    assert captures == [str(video)]                             # one reader of the file
    assert len(faces.seen) >= 10 and len(bodies.seen) >= 5
    for t, k in faces.seen:                                     # frame k at k / 10 s
        assert k == round(t * 10)
    assert set(bodies.seen) <= set(faces.seen)                  # the same frame at one time
    engine.stop()
    assert not engine.runtime.shared["rosa.vision.source:video:" + str(video) + ":None:False"].readers


def test_each_workstation_in_a_process_opens_its_own(tmp_path, captures):
    video = write_video(tmp_path / "v.avi", 20)
    one, _, clock1 = station(tmp_path, "one", video)
    two, _, clock2 = station(tmp_path, "two", video)
    one.start()
    two.start()
    step(one, clock1, 0.5)
    step(two, clock2, 0.5)
    assert captures == [str(video), str(video)]
    assert two.loaded.host.plugins["faces"].seen == one.loaded.host.plugins["faces"].seen
    one.stop()
    two.stop()


class OnceCamera:
    """A camera driver that, like most, lets the device be opened by one reader at a time;
    frame n is the n-th it captured."""

    open = 0

    def __init__(self, spec: SourceSpec) -> None:
        if OnceCamera.open:
            raise vision_sources.SourceError(f"cannot open {spec}: another program uses it")
        OnceCamera.open += 1
        self.live, self.name, self.n = True, str(spec), 0

    def frame_at(self, t: float) -> np.ndarray:
        time.sleep(0.01)                    # a frame every 10 ms
        self.n += 1
        return np.full((2, 2, 3), self.n, np.int32)

    def close(self) -> None:
        OnceCamera.open -= 1


def test_two_readers_of_a_camera_that_opens_once_both_get_new_frames():
    OnceCamera.open = 0
    frames = SharedFrames(SourceSpec("device", 0), None, False,
                          opener=lambda spec, fps, loop: OnceCamera(spec))
    face, gesture = frames.reader(), frames.reader()
    got: dict[str, list[int]] = {"face": [], "gesture": []}

    def read(name: str, reader: Any, pause: float) -> None:
        for _ in range(8):
            frame = reader.frame_at(0.0)
            assert frame is not None
            got[name].append(int(frame[0, 0, 0]))
            time.sleep(pause)                # analysing at its own rate

    threads = [threading.Thread(target=read, args=("face", face, 0.0)),
               threading.Thread(target=read, args=("gesture", gesture, 0.03))]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(10)
    assert len(got["face"]) == len(got["gesture"]) == 8
    assert len(set(got["gesture"])) == 8          # never the same frame twice
    assert OnceCamera.open == 1
    face.close()
    assert gesture.frame_at(0.0) is not None      # the other still reads it
    gesture.close()
    assert OnceCamera.open == 0                   # the last one closed the camera


class NoFinder:
    """A finder that finds nobody (what is tested is which frames are read)."""

    def find(self, *args: Any) -> list:
        return []

    def forget(self, keep: set[int]) -> None:
        pass

    def close(self) -> None:
        pass


def test_the_gesture_camera_on_the_wall_clock_reads_a_shared_file_from_its_first_readers_start(tmp_path):
    from rosa.plugins.gesture.camera import CameraSettings, CameraSource

    video = write_video(tmp_path / "v.avi", 25, fps=5.0)
    held: dict[str, Any] = {}
    shared = lambda key, make: held.setdefault(key, make())    # noqa: E731
    first = open_shared(shared, SourceSpec("video", video))
    started = time.monotonic() - 2.0            # the face plugin started reading 2 s ago
    first.origin(started)
    reader = open_shared(shared, SourceSpec("video", video))
    asked: list[float] = []
    frame_at = reader.frame_at
    reader.frame_at = lambda t: asked.append(t) or frame_at(t)  # type: ignore[method-assign]
    camera = CameraSource(reader, NoFinder(), CameraSettings(rate=20), time.monotonic, threaded=True)
    camera.start(time.monotonic())
    time.sleep(0.3)
    camera.close()
    first.close()
    assert asked and min(asked) >= 1.9          # the frames of now, as the face plugin sees them

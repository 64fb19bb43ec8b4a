"""Frame sources (rosa.plugins.vision, which the camera plugins share): a video file and an
image folder give frame k at k / fps, whatever the order they are asked in; what cannot be
opened is one sentence."""

from __future__ import annotations

import threading
import time
from pathlib import Path

import numpy as np
import pytest

cv2 = pytest.importorskip("cv2")

from numbered_video import number, shade, write_video  # noqa: E402
from rosa.plugins.vision.sources import (  # noqa: E402
    SourceError,
    SourceSpec,
    open_source,
    parse_source,
)
from rosa.plugins.vision.worker import FrameWorker  # noqa: E402


def test_a_video_gives_the_frame_shown_at_each_time(tmp_path):
    source = open_source(SourceSpec("video", write_video(tmp_path / "v.avi", 20)))
    assert [number(source.frame_at(t)) for t in (0.0, 0.05, 0.1, 0.55, 1.9)] == [0, 0, 1, 5, 19]
    assert number(source.frame_at(0.3)) == 3          # asked for an earlier time: read again
    assert source.frame_at(2.5) is None               # after its end
    source.close()


def test_a_looping_video_starts_again(tmp_path):
    source = open_source(SourceSpec("video", write_video(tmp_path / "v.avi", 20)), loop=True)
    assert [number(source.frame_at(t)) for t in (1.9, 2.0, 2.35, 4.1)] == [19, 0, 3, 1]
    source.close()


def test_an_image_folder_is_shown_in_name_order_at_its_fps(tmp_path):
    for k in (2, 0, 1):
        cv2.imwrite(str(tmp_path / f"img_{k}.png"), shade(k))
    (tmp_path / "notes.txt").write_text("not an image")
    source = open_source(SourceSpec("images", tmp_path), fps=2.0)
    assert [number(source.frame_at(t)) for t in (0.0, 0.6, 1.2, 1.4)] == [0, 1, 2, 2]
    assert source.frame_at(1.5) is None
    looping = open_source(SourceSpec("images", tmp_path), fps=2.0, loop=True)
    assert number(looping.frame_at(1.5)) == 0


def test_frames_are_rgb(tmp_path):
    bgr = np.zeros((48, 64, 3), np.uint8)
    bgr[..., 2] = 200                                   # red, as OpenCV writes it
    cv2.imwrite(str(tmp_path / "red.png"), bgr)
    frame = open_source(SourceSpec("images", tmp_path / "red.png")).frame_at(5.0)
    assert frame.shape == (48, 64, 3) and frame[0, 0].tolist() == [200, 0, 0]


def test_a_source_names_a_camera_a_url_a_folder_an_image_or_a_video(tmp_path):
    def at(text: str) -> Path:
        return tmp_path / text

    (tmp_path / "frames").mkdir()
    assert parse_source(0, at) == SourceSpec("device", 0)
    assert parse_source("1", at) == SourceSpec("device", 1)
    assert parse_source("rtsp://cam.local/stream", at).kind == "url"
    assert parse_source("none", at).kind == "none"
    assert parse_source("frames", at) == SourceSpec("images", tmp_path / "frames")
    assert parse_source("me.JPG", at).kind == "images"
    assert parse_source("walk.mp4", at) == SourceSpec("video", tmp_path / "walk.mp4")


@pytest.mark.parametrize("spec, message", [
    (SourceSpec("device", 57), "cannot open camera 57: no such device, or another program uses it"),
    (SourceSpec("video", Path("/nowhere/walk.mp4")), "/nowhere/walk.mp4: no such video file"),
    (SourceSpec("images", Path("/nowhere/frames")), "/nowhere/frames: no such image or folder"),
])
def test_what_cannot_be_opened_is_one_sentence(spec, message):
    with pytest.raises(SourceError) as err:
        open_source(spec)
    assert str(err.value).startswith(message)


def test_a_file_that_is_no_video_is_one_sentence(tmp_path):
    (tmp_path / "walk.mp4").write_text("not a video")
    with pytest.raises(SourceError, match="walk.mp4: cannot read this video"):
        open_source(SourceSpec("video", tmp_path / "walk.mp4"))


def test_an_empty_folder_is_one_sentence(tmp_path):
    with pytest.raises(SourceError, match="no images in this folder"):
        open_source(SourceSpec("images", tmp_path))


class SlowSource:
    """Stands in for a camera: frame k at any time, counting how often it was read."""

    live, name = True, "slow"

    def __init__(self) -> None:
        self.reads = 0

    def frame_at(self, t: float) -> np.ndarray:
        self.reads += 1
        return shade(self.reads % 25)

    def close(self) -> None:
        pass


def test_the_worker_drops_frames_when_the_analysis_is_slow_and_never_queues_them():
    source, analysed, done = SlowSource(), [], threading.Event()

    def analyse(frame, t):
        analysed.append(t)
        time.sleep(0.05)                 # slower than the rate asks
        if len(analysed) >= 4:
            done.set()

    worker = FrameWorker(source, analyse, time.monotonic, rate=100.0, start=0.0)
    worker.begin()
    assert done.wait(5)
    worker.stop()
    assert source.reads == len(analysed)          # one read per analysis: nothing waits in a queue
    assert worker.failure is None


def test_a_worker_keeps_the_error_that_stopped_it():
    class Unplugged(SlowSource):
        def frame_at(self, t):
            raise SourceError("camera 0 stopped giving frames (unplugged?)")

    worker = FrameWorker(Unplugged(), lambda frame, t: None, time.monotonic, rate=10.0, start=0.0)
    worker.begin()
    worker._thread.join(5)
    assert str(worker.failure) == "camera 0 stopped giving frames (unplugged?)"

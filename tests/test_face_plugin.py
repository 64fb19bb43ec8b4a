"""The face plugin in a workstation: frames at fixed times on a simulated clock, the messages
the session consumes, the signed-in person's expression, and sources that cannot be opened.

The face models are replaced by a scripted analyser (the real ones: test_face_live.py): it
sees a face in a frame brighter than mid-grey, turned away when the frame is reddish, and
gives an embedding from the frame's green level, so a folder of plain images scripts who is
there and where they look."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest
from helpers import engine_for, step, write, write_alive_chart
from rosa.engine.clock import WallClock
from rosa.engine.loop import Engine
from rosa.engine.messages import EXPRESSIONS, FaceGallery
from rosa.engine.trace import Recorder
from rosa.engine.workstation import load_workstation

cv2 = pytest.importorskip("cv2")

from rosa.plugins.face import plugin as face_plugin  # noqa: E402

LANDMARKS = ((300.0, 200.0), (340.0, 200.0), (320.0, 225.0), (305.0, 250.0), (335.0, 250.0))


class Reading:
    """What the analyser reads of a face (the fields of rosa.plugins.face.reading.FaceReading)."""

    def __init__(self, turned: bool) -> None:
        self.box = (270.0, 150.0, 370.0, 270.0)
        self.score = 0.95
        self.landmarks = LANDMARKS
        self.head_pose = (70.0, 0.0, 0.0) if turned else (2.0, -1.0, 0.0)
        self.gaze = None
        self.distance = 0.7
        self.sharpness = 300.0


class ScriptedAnalyser:
    def __init__(self) -> None:
        self.embedded: list[float] = []

    def detect(self, rgb: np.ndarray, tiles=None, known=()) -> list[Reading]:
        if rgb.mean() < 128:
            return []
        return [Reading(turned=bool(rgb[..., 0].mean() > rgb[..., 2].mean() + 20))]

    def embed(self, rgb: np.ndarray, reading: Reading) -> np.ndarray:
        self.embedded.append(float(rgb[..., 1].mean()))
        return np.full(128, rgb[..., 1].mean() / 255, np.float32)

    def expression(self, rgb: np.ndarray, reading: Reading) -> dict[str, float]:
        label = "happy" if rgb[..., 1].mean() > 200 else "neutral"
        return {k: (1.0 if k == label else 0.0) for k in EXPRESSIONS}

    def close(self) -> None:
        pass


@pytest.fixture
def scripted(monkeypatch):
    made: list[ScriptedAnalyser] = []

    def load(config):
        made.append(ScriptedAnalyser())
        return made[-1]

    monkeypatch.setattr(face_plugin, "load_analyser", load)
    return made


FRONT = (200, 230, 200)      # a face looking at the camera, green level 230 (person "A")
TURNED = (240, 230, 180)     # the same face turned away (reddish)
EMPTY = (40, 40, 40)         # nobody


def frames(folder: Path, script: list[tuple[int, tuple[int, int, int]]]) -> Path:
    """An image folder: ``(count, rgb)`` runs of plain 640x480 frames."""
    folder.mkdir(parents=True, exist_ok=True)
    k = 0
    for count, rgb in script:
        for _ in range(count):
            cv2.imwrite(str(folder / f"{k:04d}.png"), np.full((480, 640, 3), rgb[::-1], np.uint8))
            k += 1
    return folder


def workstation(tmp_path: Path, source: str, extra: str = "", fps: float = 10.0) -> Path:
    return write(tmp_path, "ws.yaml", f"""
        workstation: ws
        plugins:
          - use: face
            config: {{source: "{source}", fps: {fps}, rate: 10{extra}}}
        blackboard: {{user_profile: null}}
        """)


def messages(recorder: Recorder, topic: str) -> list:
    return [e.data["message"] for e in recorder.of("message", topic)]


def test_frames_are_analysed_at_fixed_times_and_the_session_hears_attention_and_faces(tmp_path, scripted):
    folder = frames(tmp_path / "f", [(10, EMPTY), (30, FRONT), (20, TURNED), (10, EMPTY)])
    engine, rec, clock = engine_for(workstation(tmp_path, str(folder)))
    engine.start()
    step(engine, clock, 7.0)
    engine.stop()
    attention = messages(rec, "attention")
    assert [round(m.timestamp, 3) for m in attention[:3]] == [1.0, 1.1, 1.2]   # frame k at k / rate
    ids = {m.person_id for m in attention}
    assert ids == {1}
    engaged = next(m.timestamp for m in attention if m.attentive)
    assert 1.0 < engaged <= 2.0                                    # looking: engaged within a second
    turned_away = [m for m in attention if m.timestamp >= 4.0]
    lost = next(m.timestamp for m in turned_away if not m.attentive)
    assert 4.5 < lost <= 6.0                                       # turned away for good: not at once
    assert attention[-1].engagement == "disengaged" and attention[-1].score == 0.0   # left: a last word
    faces = messages(rec, "face")
    assert faces and {f.person_id for f in faces} == {1} and {f.identity for f in faces} == {-1}
    gaps = np.diff([f.timestamp for f in faces])
    assert min(gaps) >= 1 / 3 - 1e-6                               # identified 3 times a second at most
    assert all(f.embedding is None for f in faces)                 # not asked for: kept off the bus
    assert faces[0].expression["happy"] > 0.9


def test_two_runs_see_the_same(tmp_path, scripted):
    folder = frames(tmp_path / "f", [(5, EMPTY), (20, FRONT), (10, TURNED)])
    runs = []
    for name in ("a", "b"):
        engine, rec, clock = engine_for(workstation(tmp_path / name, str(folder)))
        engine.start()
        step(engine, clock, 4.0)
        engine.stop()
        runs.append([(e.t, e.source, e.data["message"].to_json()) for e in rec.of("message")
                     if e.source in ("face", "attention")])
    assert runs[0] == runs[1] and len(runs[0]) > 20


def test_a_registered_face_is_named_and_its_expression_followed_while_signed_in(tmp_path, scripted):
    folder = frames(tmp_path / "f", [(40, FRONT)])
    ws = workstation(tmp_path, str(folder), ", identify: {threshold: 0.1}")
    engine, rec, clock = engine_for(ws)
    bb = engine.runtime.blackboard
    bb.declare("face_gallery", None)
    engine.start()
    a = np.full(128, 230 / 255, np.float32)
    bb.set("face_gallery", FaceGallery.of([4], [a], {4: "Ann"}))
    step(engine, clock, 1.5)
    faces = messages(rec, "face")
    assert faces[-1].identity == 4 and faces[-1].name == "Ann"
    assert bb.get("user_expression") is None                      # nobody signed in yet
    bb.set("user_profile", {"id": 4, "name": "Ann"})
    step(engine, clock, 0.2)
    expression = bb.get("user_expression")
    assert expression["label"] == "happy" and abs(expression["since"] - 1.5) < 0.2
    step(engine, clock, 1.0)
    assert bb.get("user_expression") is expression                # unchanged: not written again
    engine.stop()


def test_embeddings_go_on_the_faces_where_the_workstation_asks(tmp_path, scripted):
    folder = frames(tmp_path / "f", [(20, FRONT)])
    engine, rec, clock = engine_for(workstation(tmp_path, str(folder), ", publish_embeddings: true"))
    engine.start()
    step(engine, clock, 1.0)
    engine.stop()
    faces = messages(rec, "face")
    assert faces and all(len(f.embedding) == 128 for f in faces)


def test_a_small_face_is_not_identified(tmp_path, scripted):
    folder = frames(tmp_path / "f", [(20, FRONT)])
    engine, rec, clock = engine_for(workstation(tmp_path, str(folder), ", identify: {min_face: 200}"))
    engine.start()
    step(engine, clock, 1.5)
    engine.stop()
    assert messages(rec, "attention") and not messages(rec, "face")
    assert scripted[0].embedded == []


def test_a_missing_video_fails_the_plugin_with_one_sentence_and_the_workstation_goes_on(tmp_path, scripted):
    engine, rec, clock = engine_for(workstation(tmp_path, "walk.mp4"))
    engine.start()
    step(engine, clock, 0.5)
    status = engine.host.status["face"]
    assert status == f"failed in rosa_start: SourceError: {tmp_path / 'walk.mp4'}: no such video file"
    assert engine.ticks > 0 and not scripted                       # no models were loaded for nothing
    engine.stop()


def test_a_missing_camera_fails_the_plugin_with_one_sentence_and_the_workstation_goes_on(tmp_path, scripted):
    write_alive_chart(tmp_path)
    ws = write(tmp_path, "ws.yaml", """
        workstation: ws
        plugins:
          - use: face
            config: {source: 57}
        charts: [c.yaml]
        """)
    loaded = load_workstation(ws, WallClock())
    engine = Engine(loaded)
    engine.start()
    deadline = time.monotonic() + 0.3
    while time.monotonic() < deadline:
        engine.tick()
        time.sleep(0.02)
    assert engine.host.status["face"].startswith("failed in rosa_start: SourceError: cannot open "
                                                 "camera 57: no such device, or another program uses it")
    assert engine.states() == {"alive": "b"}                       # the rest went on
    engine.stop()


def test_a_camera_is_not_read_in_a_scenario(tmp_path, scripted):
    engine, rec, clock = engine_for(workstation(tmp_path, "0"))
    engine.start()
    step(engine, clock, 0.5)
    engine.stop()
    assert engine.host.status["face"] == "ok" and not scripted
    assert any("camera 0 is not read in a scenario" in e.data["text"] for e in rec.of("log"))


def test_a_scenario_played_in_real_time_leaves_the_camera_closed(tmp_path, scripted):
    """``--realtime`` runs a scenario on the wall clock; its faces are still the scenario's,
    so camera 57 (none here) is not opened and the plugin does not fail."""
    trace_recorder = Recorder()
    loaded = load_workstation(workstation(tmp_path, "57"), WallClock(), overrides={})
    loaded.runtime.trace.listen(trace_recorder)
    engine = Engine(loaded)
    engine.start()
    engine.tick()
    engine.stop()
    assert engine.host.status["face"] == "ok" and not scripted
    assert any("camera 57 is not read in a scenario" in e.data["text"]
               for e in trace_recorder.of("log"))


def test_the_panel_shows_who_is_in_view(tmp_path, scripted):
    from rich.console import Console

    folder = frames(tmp_path / "f", [(20, FRONT)])
    engine, _, clock = engine_for(workstation(tmp_path, str(folder)))
    engine.start()
    step(engine, clock, 1.5)
    panel = engine.host.plugins["face"].rosa_trace_panels()["faces"]()
    console = Console(width=80, record=True)
    console.print(panel)
    text = console.export_text()
    engine.stop()
    assert "frames/s" in text and "#1 unknown engaged" in text and "0.7 m" in text and "happy" in text

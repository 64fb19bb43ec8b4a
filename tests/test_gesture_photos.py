"""The gesture plugin's camera side with its real models on real photos: the man pointing in
``zidane.jpg`` gives a ray the way he points (the finder crops on him, with the other man's
head hidden: on the whole photo Pose takes the other man and puts his wrists on this one's
arm; the face detector misses his face in profile, so a whole-frame search finds him), a
video built from ``bus.jpg`` gives each of its two pedestrians a Body with an id that stays
theirs (the same bodies every run), and the face plugin's faces on the same frames bind to
those bodies (paper 5.8).

The photos ship inside packages (``benchmarks/face_photos.py``; ``./setup.sh --test`` fetches
them).  A video made of one photo moved a little each frame is not a person moving, but it
is what the trackers see of a person swaying in front of a still camera.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
from helpers import REPO, engine_for, write

pytestmark = pytest.mark.slow
for module in ("cv2", "mediapipe"):
    pytest.importorskip(module, reason="the gesture camera models are not installed (./setup.sh)")

import cv2  # noqa: E402

sys.path.insert(0, str(REPO / "benchmarks"))
import face_photos  # noqa: E402
from rosa.engine.messages import Face  # noqa: E402
from rosa.plugins.gesture.camera import CameraSettings, PoseBodies, load_finder  # noqa: E402
from rosa.plugins.gesture.placement import Intrinsics, kinect_axes  # noqa: E402
from rosa.plugins.gesture.pointer import straightness  # noqa: E402
from rosa.plugins.gesture.rays import ray  # noqa: E402
from rosa.plugins.interaction.people import People  # noqa: E402

# zidane.jpg, the man on the left points past the other with his left arm, to the right of
# the picture and a little up: his shirt cuff is at about (950, 470) and his index fingertip
# at (1150, 415), placed by eye on the photo enlarged twice
CUFF, FINGERTIP = np.array([950.0, 470.0]), np.array([1150.0, 415.0])


def photo(name: str) -> np.ndarray:
    try:
        return face_photos.rgb(name)
    except FileNotFoundError as exc:
        pytest.skip(str(exc))


def degrees(v: np.ndarray) -> float:
    return math.degrees(math.atan2(v[1], v[0]))


def image_direction(body, side: str, camera: Intrinsics) -> np.ndarray:
    """The image-plane direction of the body's fused ray on ``side``."""
    joints = {j.name: np.array(j.position) for j in body.joints}
    hand = body.hands.get(side.lower())
    origin, direction = ray("fused", side, joints, None if hand is None else np.array(hand))
    a, b = kinect_axes(np.stack([origin, origin + 0.3 * direction]))
    pa, pb = camera.project(a), camera.project(b)
    return (pb - pa) / np.linalg.norm(pb - pa)


def test_the_man_pointing_in_zidane_jpg_gives_a_ray_the_way_he_points():
    frame = photo("zidane")
    settings = CameraSettings()
    bodies = PoseBodies(load_finder(settings), settings)
    latest = {}
    for k in range(3):                          # three frames of a still scene, 15 a second
        latest.update({b.body_id: b for b in bodies.frame(frame, k / 15)})
    seen = list(latest.values())                # a bystander's body comes on every 3rd frame
    camera = bodies.camera(frame)
    (body, side), = [(b, s) for b in seen for s in ("Left", "Right")
                     if getattr(b, s.lower() + "_hand") == "finger"]
    assert side == "Left"                                     # his left hand's finger points
    reach = straightness({j.name: np.array(j.position) for j in body.joints}, side)
    assert reach > 0.8, f"his arm is stretched out, not folded ({reach:.2f})"
    truth = degrees(FINGERTIP - CUFF)
    seen_at = degrees(image_direction(body, side, camera))
    assert abs(seen_at - truth) < 20, f"the ray runs at {seen_at:.0f}°, he points at {truth:.0f}°"
    other = next(b for b in seen if b is not body)            # the other man points at nothing
    assert other.right_hand == other.left_hand == "none"


def bus_frames() -> list[np.ndarray]:
    """``bus.jpg``'s two pedestrians in a 640x480 frame, moved 2 pixels right each frame."""
    rgb = photo("bus")[300:1000, 0:500]
    scale = 480 / rgb.shape[0]
    person = cv2.resize(rgb, (round(rgb.shape[1] * scale), 480), interpolation=cv2.INTER_AREA)
    frames = []
    for k in range(20):
        out = np.full((480, 640, 3), 90, np.uint8)
        x = 40 + 2 * k
        out[:, x:x + person.shape[1]] = person[:, :640 - x]
        frames.append(out)
    return frames


def video(path: Path, frames: list[np.ndarray], fps: float) -> Path:
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), fps, (640, 480))
    for rgb in frames:
        writer.write(cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
    writer.release()
    return path


def bodies_of(tmp_path: Path, walk: Path, pose_mode: str = "image") -> list:
    """The Body messages a workstation with the gesture plugin reading ``walk`` publishes
    over the video's 2 s, on a simulated clock."""
    ws = write(tmp_path, "ws.yaml", f"""
        workstation: ws
        plugins:
          - use: gesture
            config: {{source: {walk}, rate: 10, pose_mode: {pose_mode}}}
        """)
    engine, rec, clock = engine_for(ws)
    engine.start()
    for _ in range(round(2.0 / engine.period)):
        clock.advance(engine.period)
        engine.tick()
    assert engine.host.plugins["gesture"].summary().startswith("gesture: 10 frames/s, ")
    engine.stop()
    assert engine.host.status["gesture"] == "ok"
    return [e.data["message"] for e in rec.of("message", "body")]


@pytest.mark.parametrize("pose_mode", ["image", "video"])
def test_a_video_of_two_people_gives_each_a_body_whose_id_stays_theirs_the_same_every_run(
        tmp_path, pose_mode):
    walk = video(tmp_path / "walk.avi", bus_frames(), fps=10)
    bodies = bodies_of(tmp_path, walk, pose_mode)
    frames = sorted({round(b.timestamp, 3) for b in bodies})
    assert len(frames) >= 18                                   # 20 frames at 10 a second
    ids = sorted({b.body_id for b in bodies})
    assert len(ids) == 2, f"ids {ids}: each person should keep one"
    left, right = (min(ids, key=lambda i: centre(bodies, i)), max(ids, key=lambda i: centre(bodies, i)))
    assert centre(bodies, left) < 250 < centre(bodies, right)  # one each side of x = 250
    bystander, user = sorted(sum(1 for b in bodies if b.body_id == i) for i in ids)
    assert user >= 0.9 * len(frames)                            # the nearest: (nearly) every frame
    assert bystander >= len(frames) / 3 - 1                     # the other: every 3rd (schedule.py)
    again = bodies_of(tmp_path, walk, pose_mode)
    assert [b.to_dict() for b in again] == [b.to_dict() for b in bodies]


def noisy(rgb: np.ndarray, k: int) -> np.ndarray:
    """Frame ``k`` of a still camera looking at ``rgb``: sensor noise, a new draw each frame."""
    rng = np.random.default_rng(k)
    return np.clip(rgb.astype(np.float32) + rng.normal(0, 2.0, rgb.shape), 0, 255).astype(np.uint8)


def wander(pose_mode: str) -> tuple[set[int], float]:
    """The body ids over 15 frames of ``zidane.jpg`` under sensor noise, and how far the two
    men's hand tips wander over them (metres, the median over the hands seen every frame)."""
    frame = photo("zidane")
    settings = CameraSettings(hands=False, pose_mode=pose_mode, bystanders=1)   # both, every frame
    bodies = PoseBodies(load_finder(settings), settings)
    tips: dict[tuple[int, str], list] = {}
    for k in range(15):
        for b in bodies.frame(noisy(frame, k), k / 15):
            for j in b.joints:
                if j.name in ("HandTipLeft", "HandTipRight"):
                    tips.setdefault((b.body_id, j.name), []).append(j.position)
    bodies.finder.close()
    spreads = [float(np.linalg.norm(np.std(v, axis=0))) for v in tips.values() if len(v) == 15]
    return {i for i, _ in tips}, float(np.median(spreads))


def test_each_man_keeps_one_id_in_both_modes_and_video_mode_holds_still_hands_steadier():
    # a man missed on his own crop once was taken for two (his trunk, with his head hidden,
    # as a small person of its own): one id each, in either mode
    ids, video = wander("video")
    assert len(ids) == 2, f"ids {ids}: the two men should keep one each in video mode"
    ids, image = wander("image")
    assert len(ids) == 2, f"ids {ids}: the two men should keep one each in image mode"
    assert video < image, (f"hand tips wander {video * 1000:.0f} mm in video mode, "
                           f"{image * 1000:.0f} mm in image mode")


def centre(bodies: list, body_id: int) -> float:
    xs = [(b.box[0] + b.box[2]) / 2 for b in bodies if b.body_id == body_id]
    return float(np.mean(xs))


def test_the_face_plugins_faces_bind_to_the_bodies_of_the_same_people():
    pytest.importorskip("dlib", reason="the face models are not installed (./setup.sh)")
    from rosa.plugins.face.analyser import AnalyserConfig, FaceAnalyser

    frame = bus_frames()[0]
    settings = CameraSettings()
    seen = PoseBodies(load_finder(settings), settings).frame(frame, 0.0)
    people = People()
    for body in seen:
        people.see_body(body, 0.0)
    with FaceAnalyser(AnalyserConfig()) as analyser:
        faces = analyser.detect(frame)
    assert faces and len(seen) == 2                             # (its detector may miss one)
    for reading in faces:
        face = Face(box=tuple(reading.box), landmarks=tuple(reading.landmarks))
        bound = people.body_of(face, 0.0)
        body = next(b for b in seen if b.body_id == bound)
        fx = (face.box[0] + face.box[2]) / 2
        assert body.box[0] <= fx <= body.box[2]                 # the body under that face


def test_the_face_and_gesture_plugins_on_one_video_open_it_once_and_both_see_the_people(
        tmp_path, monkeypatch):
    pytest.importorskip("dlib", reason="the face models are not installed (./setup.sh)")
    walk = video(tmp_path / "walk.avi", bus_frames(), fps=10)
    opened: list = []
    real = cv2.VideoCapture
    monkeypatch.setattr(cv2, "VideoCapture", lambda target, *a: opened.append(target) or real(target, *a))
    ws = write(tmp_path, "ws.yaml", f"""
        workstation: ws
        plugins:
          - use: face
            config: {{source: {walk}, rate: 10}}
          - use: gesture
            config: {{source: {walk}, rate: 10}}
        """)
    engine, rec, clock = engine_for(ws)
    engine.start()
    for _ in range(10):
        clock.advance(0.1)
        engine.tick()
    engine.stop()
    assert opened == [str(walk)]                                # one reader of the file
    assert {b.body_id for b in (e.data["message"] for e in rec.of("message", "body"))}
    assert {a.person_id for a in (e.data["message"] for e in rec.of("message", "attention"))}


def test_with_the_face_plugins_boxes_the_camera_source_finds_both_men_without_its_own_face_detector():
    frame = photo("zidane")
    settings = CameraSettings(hands=False)
    bodies = PoseBodies(load_finder(settings), settings)
    own = bodies.finder.heads.heads
    box = own(frame)[0]     # the man on the right's face (frontal), as the face plugin finds it
    asked = []
    bodies.finder.heads.heads = lambda rgb: asked.append(1) or own(rgb)  # type: ignore[method-assign]
    for k in range(8):
        bodies.faces.see(1, box, k / 15)
        seen = bodies.frame(frame, k / 15)
    bodies.finder.close()
    assert not asked
    assert len(seen) == 2 and len({b.body_id for b in seen}) == 2

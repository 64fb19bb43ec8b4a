"""The gesture plugin's configuration: its JSON Schema, and the settings read from it.

::

    - use: gesture
      config:
        calibration: ../calibration/ws1.yaml   # its camera part maps joints onto the table
        recording: ../scenarios/recordings/s9_place_here_pointing.jsonl   # optional, or:
        source: 0                   # a camera, stream, video, image folder or image (Pose)
        depth: none                 # or realsense (then it is the source; untested)
        fps: 1                      # images a second from a folder
        loop: false                 # play a video or folder again at its end
        rate: 15                    # frames analysed a second, at most
        camera: {fov_deg: 60}       # or focal_px: the intrinsics, for placing bodies in metres
        people: {max: 4, discover: 0.5, min_visibility: 0.5, forget_after: 1.0, bystanders: 3,
                 steady: {threshold: 12}}   # a still person placed by a steady hold on their
                                    # upper trunk (steady.py; keys as hold's); false: each frame's
                                    # (then set an anchor, below); not with a depth camera
        hands: {complexity: 1, bystanders: false, every: 1}   # MediaPipe Hands on the user's
                                    # hands, on every this many frames (carried between); false: none
        ray: fused                  # elbow_wrist, elbow_hand, shoulder_hand, head_hand,
                                    # index_finger or fused (see rays.py)
        filter: {median: 3, min_cutoff: 1, beta: 4, d_cutoff: 1}   # on the table point; false: none
        dwell: 1.0                  # seconds on one cell to select it
        hysteresis: 0.4             # cells a spot must go past a cell's edge to leave it
        anchor: false               # or a filter like filter's: the shoulder smoothed on its
                                    # own moves the ray (a camera's whole-body shift)
        hold: false                 # or {drift, threshold, settle, show, memory, clip, rho_memory,
                                    # max_rho}: the steady hold's mean while the point holds
                                    # still (hold.py; max_rho 0: frames taken as independent)
        certainty: false            # or z: with hold, a cell is shown (and dwelt on) only once the
                                    # hold's mean lies in it, widened by hysteresis, by z standard
                                    # errors (and kept while a restarted hold's mean stays in it);
                                    # the dwell counts from the hold's start (spot.py)
        hand_states: [finger]       # hand states that point (Kinect "lasso" is finger)
        extended: 0.9               # or, with no hand state, an arm this straight
        stop: {hold: 0.3, above: 0.1}   # both hands up; false: no stop gesture

Without ``calibration`` the joints are taken to be in table metres already (a motion-capture
system calibrated to the table).  ``recording`` and ``source`` exclude each other; the
camera side's settings are those of :class:`~.camera.CameraSettings` and
:class:`~.finder.FinderSettings`.  The defaults (:class:`~.pointer.PointingConfig`) of
``ray``, ``filter`` and ``hysteresis`` are the ones ``benchmarks/pointing.py`` chose on its
dev split with Kinect noise.  With a camera ``source`` (or ``depth``) the defaults of
``filter``, ``hysteresis``, ``dwell``, ``anchor``, ``hold`` and ``certainty`` are
:data:`~.pointer.CAMERA_POINTING`,
chosen there with the pose model's measured jitter: the same keys set in the config win.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .camera import CameraSettings
from .filters import OneEuroParams
from .finder import FinderSettings
from .hold import HoldParams
from .pointer import CAMERA_POINTING, PointingConfig
from .rays import METHODS
from .stop import StopGesture

HAND_STATES = ["open", "closed", "finger", "none"]
POSITIVE = {"type": "number", "exclusiveMinimum": 0}
FILTER = {"type": "object", "additionalProperties": False,
          "properties": {"min_cutoff": POSITIVE, "beta": {"type": "number", "minimum": 0},
                         "d_cutoff": POSITIVE,
                         "median": {"type": "integer", "minimum": 1, "maximum": 15, "multipleOf": 1}}}
HOLD = {"type": "object", "additionalProperties": False,
        "properties": {"drift": {"type": "number", "minimum": 0}, "threshold": POSITIVE, "clip": POSITIVE,
                       "settle": {"type": "integer", "minimum": 1},
                       "show": {"type": "integer", "minimum": 1},
                       "memory": {"type": "integer", "minimum": 5},
                       "rho_memory": {"type": "integer", "minimum": 30},
                       "max_rho": {"type": "number", "minimum": 0, "exclusiveMaximum": 1}}}
SCHEMA: dict[str, Any] = {
    "type": "object", "additionalProperties": False,
    "properties": {
        "calibration": {"type": "string",
                        "description": "calibration file whose camera part maps joints to the table"},
        "recording": {"type": "string", "description": "a skeleton recording (JSON lines) to play"},
        "source": {"type": ["integer", "string"], "minLength": 1, "minimum": 0,
                   "description": "bodies from MediaPipe Pose on a camera's OpenCV index (0) or "
                                  "stream URL, a video file, a folder of images, one image, or "
                                  "none; a camera is read on the wall clock only"},
        "depth": {"enum": ["none", "realsense"],
                  "description": "a depth camera that is also the source (realsense: untested)"},
        "fps": {**POSITIVE, "description": "images a second from a folder"},
        "loop": {"type": "boolean", "description": "start a video or folder again at its end"},
        "rate": {**POSITIVE, "description": "frames analysed a second, at most"},
        "pose_mode": {"enum": ["image", "video"],
                      "description": "MediaPipe Pose on each frame afresh (image) or, per tracked "
                                     "person, following them across frames and smoothed (video)"},
        "camera": {"type": "object", "additionalProperties": False,
                   "description": "the camera's intrinsics (the principal point is the image centre)",
                   "properties": {"focal_px": POSITIVE,
                                  "fov_deg": {"type": "number", "minimum": 1, "maximum": 179}}},
        "people": {"type": "object", "additionalProperties": False,
                   "description": "finding and tracking people for the one-person pose model",
                   "properties": {"max": {"type": "integer", "minimum": 1, "maximum": 16},
                                  "discover": POSITIVE,
                                  "min_visibility": {"type": "number", "minimum": 0, "maximum": 1},
                                  "forget_after": POSITIVE,
                                  "min_iou": {"type": "number", "minimum": 0, "maximum": 1},
                                  "max_shift": {"type": "number", "minimum": 0},
                                  "faces": {"type": "boolean",
                                            "description": "find people by the face plugin's "
                                                           "face boxes when it reads the same "
                                                           "source (else by the plugin's own "
                                                           "face detection)"},
                                  "bystanders": {"type": "integer", "minimum": 1, "maximum": 30,
                                                 "description": "a bystander's Pose on every this "
                                                                "many frames, in turn (the user's "
                                                                "on every frame; 1: everyone's)"},
                                  "steady": {"oneOf": [{"const": False}, HOLD],
                                             "description": "a still person placed by a steady "
                                                            "hold on their upper trunk (false: as "
                                                            "each frame places them)"}}},
        "hands": {"oneOf": [
            {"const": False},
            {"type": "object", "additionalProperties": False,
             "properties": {"complexity": {"enum": [0, 1]},
                            "bystanders": {"type": "boolean",
                                           "description": "also on bystanders' hands (else the "
                                                          "user's alone)"},
                            "every": {"type": "integer", "minimum": 1, "maximum": 30,
                                      "description": "on every this many frames of a person's; "
                                                     "between, the last hands move as the wrist "
                                                     "moves"}}}],
            "description": "MediaPipe Hands on each hand seen (hand state, finger); false: none"},
        "ray": {"enum": list(METHODS), "description": "how the pointing ray is formed"},
        "filter": {"oneOf": [{"const": False}, FILTER],
                   "description": "running median, then One Euro filter, of the table point (false: raw)"},
        "anchor": {"oneOf": [{"const": False}, FILTER],
                   "description": "the shoulder smoothed on its own moves the ray: a whole-body "
                                  "shift from frame to frame leaves it (false: the ray as it is)"},
        "hold": {"oneOf": [{"const": False}, HOLD],
                 "description": "while the point holds still, the mean of its samples since it stopped; "
                                "a CUSUM on them ends the hold when it moves (false: the filter alone)"},
        "certainty": {"oneOf": [{"const": False}, POSITIVE],
                      "description": "with hold: standard errors by which the hold's mean must lie in a "
                                     "cell (widened by hysteresis) before the cell is shown and dwelt on, "
                                     "the dwell counted from the hold's start (false: the smoothed "
                                     "point's cell at once)"},
        "dwell": {"type": "number", "minimum": 0, "description": "seconds on a cell to select it"},
        "hysteresis": {"type": "number", "minimum": 0, "maximum": 2,
                       "description": "cells past a cell's edge before the spot leaves it"},
        "hand_states": {"type": "array", "items": {"enum": HAND_STATES}, "uniqueItems": True},
        "extended": {"type": "number", "minimum": 0, "maximum": 1},
        "lost": {"type": "number", "minimum": 0},
        "forget_after": POSITIVE,
        "stop": {"oneOf": [
            {"const": False},
            {"type": "object", "additionalProperties": False,
             "properties": {"hold": {"type": "number", "minimum": 0},
                            "above": {"type": "number"}}}],
            "description": "both hands above the head stop the robot (false: off)"},
    },
}

@dataclass(frozen=True)
class GestureSettings:
    pointing: PointingConfig
    stop: dict[str, float] | None = field(default_factory=dict)   # StopGesture's arguments
    forget_after: float = 1.0          # seconds a body unseen is forgotten
    camera: CameraSettings = field(default_factory=CameraSettings)
    depth: str = "none"
    fps: float = 1.0
    loop: bool = False

    def stop_gesture(self) -> StopGesture | None:
        if self.stop is None:
            return None
        return StopGesture(hold=self.stop.get("hold", StopGesture.hold),
                           above=self.stop.get("above", StopGesture.above))


def settings(config: dict[str, Any]) -> GestureSettings:
    """The settings a validated config gives, the defaults filled in: :class:`PointingConfig`'s,
    or :data:`CAMERA_POINTING`'s for a camera's bodies."""
    camera = "source" in config or config.get("depth", "none") != "none"
    d = CAMERA_POINTING if camera else PointingConfig()
    pointing = PointingConfig(
        ray=config.get("ray", d.ray), filter=_filter(config.get("filter", {}), d.filter),
        anchor=_filter(config.get("anchor", {}), d.anchor), dwell=float(config.get("dwell", d.dwell)),
        hold=_hold(config.get("hold", {}), d.hold),
        certainty=_certainty(config.get("certainty"), d.certainty),
        hysteresis=float(config.get("hysteresis", d.hysteresis)),
        hand_states=tuple(config.get("hand_states", d.hand_states)),
        extended=float(config.get("extended", d.extended)), lost=float(config.get("lost", d.lost)))
    raw_stop = config.get("stop", {})
    return GestureSettings(pointing, None if raw_stop is False else dict(raw_stop),
                           float(config.get("forget_after", 1.0)), camera_settings(config),
                           str(config.get("depth", "none")), float(config.get("fps", 1.0)),
                           bool(config.get("loop", False)))


def _filter(raw: dict | bool, default: OneEuroParams | None) -> OneEuroParams | None:
    """A filter's settings: false none, else the given keys over ``default``'s (or, with
    no default, :class:`OneEuroParams`'s)."""
    if raw is False or (default is None and not raw):
        return None
    return OneEuroParams(**{**(default or OneEuroParams()).__dict__, **dict(raw or {})})


def _hold(raw: dict | bool, default: HoldParams | None) -> HoldParams | None:
    """The steady hold's settings: false none, else the given keys over ``default``'s (or, with
    no default, :class:`HoldParams`'s)."""
    if raw is False or (default is None and not raw):
        return None
    return HoldParams(**{**(default or HoldParams()).__dict__, **dict(raw or {})})


def _certainty(raw: float | bool | None, default: float | None) -> float | None:
    """The certainty's z: false none, absent the default."""
    if raw is None:
        return default
    return None if raw is False else float(raw)


def camera_settings(config: dict[str, Any]) -> CameraSettings:
    """The camera side's settings from a validated config, the dataclasses' defaults filled in."""
    d, f = CameraSettings(), FinderSettings()
    people, cam, hands = config.get("people", {}), config.get("camera", {}), config.get("hands", {})
    finder = FinderSettings(**{**f.__dict__, **{k: v for k, v in {
        "max_people": people.get("max"), "discover": people.get("discover"),
        "min_visibility": people.get("min_visibility")}.items() if v is not None}})
    return CameraSettings(
        rate=float(config.get("rate", d.rate)), focal_px=cam.get("focal_px", d.focal_px),
        fov_deg=float(cam.get("fov_deg", d.fov_deg)), hands=hands is not False,
        hand_complexity=int(hands.get("complexity", d.hand_complexity)) if hands else d.hand_complexity,
        forget_after=float(people.get("forget_after", d.forget_after)),
        min_iou=float(people.get("min_iou", d.min_iou)),
        max_shift=float(people.get("max_shift", d.max_shift)),
        faces=bool(people.get("faces", d.faces)),
        bystanders=int(people.get("bystanders", d.bystanders)),
        bystander_hands=bool(hands.get("bystanders", d.bystander_hands)) if hands else d.bystander_hands,
        hands_every=int(hands.get("every", d.hands_every)) if hands else d.hands_every,
        steady=_hold(people.get("steady", {}), d.steady),
        pose_mode=str(config.get("pose_mode", d.pose_mode)), finder=finder)

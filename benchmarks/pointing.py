"""Pointing (paper 5.6, 7.5), in simulation: the paper's 13-dot test, and selecting every cell
of the WS1 table, through the gesture plugin's rays, One Euro filter, cell hysteresis and
dwell (``rosa.plugins.gesture``).  Run from the repository root:

    .venv/bin/python benchmarks/pointing.py [--quick] [--fit-noise] [--markdown] [--write]

The person and their noise are simulated (``rosa.plugins.gesture.kinematic``): a kinematic arm
and a Kinect v2 noise model whose two jitter figures are fitted (``--fit-noise``, on the dev
seeds) to the paper's own Kinect v2 measurement, so the raw elbow-hand and shoulder-hand
spreads reproduce 3.88 and 0.66 cm on dev by construction; what is measured is everything
else: the test seeds, the other rays, the smoothing, the accuracy and the table.  A stress
condition (3 times the jitter, and outliers) is an assumption, said so in the notes.

* 13-dot test (7.5): the person stands 2.5 m from a vertical plane and points with the right
  arm at 13 targets (the eye-tracker pattern over 2.0 × 1.2 m around shoulder height, an
  assumption: the paper does not give the pattern's size), holding 2 s; as in the paper the
  second of those seconds (30 frames) is evaluated.  Spread (the paper's measure): the mean
  distance of the 30 points from their mean, averaged over targets.  Accuracy: the distance
  of that mean from the target; without feedback, as in the paper, so it depends on how the
  person points (``arm``: fingertip on the shoulder-target line; ``eye``: on the
  eye-target line).
* Table (WS1, 2.5 cm grid): every grid point a cube can stand on is a target once; the
  person at the near edge moves their aim there in 0.5 s (minimum jerk) and holds 3 s.  They
  watch the projected spot, so they aim where the noise-free ray meets the target (the
  feedback corrects their bias, paper 5.6).  Success: the first selection after the move is
  the target, within the dwell + 1 s.  Time: from the arm's arrival to the selection.
  Cell changes: after the spot first reaches the target, during the 2 s from the arrival.
* Dev and test: the 13-dot test's persons (noise seeds) 0-9 are dev, 100-109 test; the
  table's cells alternate like a chess board (dev: x + y even) and its persons differ too.
  The filter and the hysteresis are chosen on dev only, and the plugin's defaults are
  compared with the choice.
* With the pose model's jitter: the 13-dot test and the table again, the joints' noise now
  what ``benchmarks/pose.py`` measures of MediaPipe Pose on real photos (dev copies for the
  dev persons, test copies for the test ones), seen by a webcam in front of the person, in
  both of Pose's modes, each with the frame-to-frame correlation pose.py measures (an AR(1)
  process): in image mode (the default) with the Kinect's settings and with the camera
  source's own (``rosa.plugins.gesture.pointer.CAMERA_POINTING``: filter, hysteresis,
  dwell, the shoulder anchor, the steady hold and its certain cells), chosen on the dev
  table with image mode's typical jitter; in video mode (an option) with those same camera
  settings.  The camera's rows run at the bodies a second a camera gives the user
  (``CAMERA_BODIES_PER_S``), the Kinect's at 30; the camera's targets are held longer
  (``CAMERA_HOLD``) so that its longest dwell can select, and its rows also say how far the
  laser dot is from where the arm points during a move, and how often the first selection
  is a wrong cell.
"""

from __future__ import annotations

import argparse
import itertools
import math
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import harness  # noqa: E402
from harness import progress, verdict  # noqa: E402
from rosa.engine.messages import KINECT_JOINTS  # noqa: E402
from rosa.plugins.gesture.camera import CameraSettings  # noqa: E402
from rosa.plugins.gesture.filters import OneEuroParams, Smoother  # noqa: E402
from rosa.plugins.gesture.hold import HoldParams, SteadyHold  # noqa: E402
from rosa.plugins.gesture.kinematic import (  # noqa: E402
    FOREARM_JOINTS,
    KinectNoise,
    Person,
    corrected_aim,
    correlated,
    hand_landmarks,
    min_jerk,
)
from rosa.plugins.gesture.pointer import CAMERA_POINTING, PointingConfig  # noqa: E402
from rosa.plugins.gesture.posemap import HAND_TIP  # noqa: E402
from rosa.plugins.gesture.rays import METHODS, Ray, hit_plane, ray  # noqa: E402
from rosa.plugins.gesture.spot import Cells, CertainCells, Dwell  # noqa: E402
from rosa.plugins.scene.grid import Grid  # noqa: E402

RATE = 30.0              # a Kinect v2's skeletons a second (the paper's 30 frames a target)
DT = 1 / RATE
# the bodies a second a camera gives the user (Pose in image mode, the face plugin running):
# at most the lowest of RESULTS.md `pose`'s live runs (three people in view)
CAMERA_BODIES_PER_S = 15.0
PAPER = {"elbow_hand": 3.88, "shoulder_hand": 0.66}       # cm, 7.5
SPREAD_TARGET = 0.5                                       # cm at 2.5 m, the chosen method
EXTRA_TARGET = 0.2                                        # s beyond the dwell
EXTRA_CHOICE = 0.15      # what the dev choice allows: 50 ms under the target, not on its edge
CANDIDATES = ["elbow_wrist", "elbow_hand", "shoulder_hand", "fused"]   # see choose()
SEEDS = {"dev": list(range(10)), "test": list(range(100, 110))}
PLANE = ((0.0, 2.5, 0.0), (0.0, -1.0, 0.0))               # 2.5 m ahead, facing the person
STRESS = {"scale": 3.0, "outlier_rate": 0.005, "outlier": 0.05}
FILTERS = [OneEuroParams(mc, b, 1.0, med) for med, mc, b
           in itertools.product((1, 3, 5), (0.3, 0.5, 1.0, 2.0), (0.0, 1.0, 4.0))]
MARGINS = (0.1, 0.2, 0.3, 0.4)        # under 0.5: a spot on a cell's point always leaves its neighbour
GRID = Grid(columns=40, rows=24)
USER = Person(0.5, -0.30)
NAMES = list(KINECT_JOINTS)
POSE_METHODS = ("elbow_hand", "shoulder_hand", "fused")
# the camera source's choice (choose_camera): the table point's filter, the shoulder anchor,
# the hysteresis (under 0.5, as MARGINS) and the dwell
CAMERA_FILTERS = [OneEuroParams(mc, b, 1.0, med) for med, mc, b
                  in itertools.product((1, 5, 9), (0.1, 0.3, 1.0), (0.5, 2.0, 4.0))]
CAMERA_ANCHORS = [None, *(OneEuroParams(mc, 0.0, 1.0, 5) for mc in (0.1, 0.3, 1.0))]
CAMERA_MARGINS = (0.3, 0.45)
CAMERA_DWELLS = (1.0, 1.5, 2.0, 2.5, 3.0)
# the steady hold on top of the camera's choice (choose_camera's second stage), each without
# certain cells (None) and with them at these many standard errors
CAMERA_HOLDS = [HoldParams(drift=d, threshold=h, settle=n) for d, h, n
                in itertools.product((0.5, 1.0), (5.0, 8.0, 12.0), (4, 10, 20))]
CAMERA_CERTAINTIES = (None, 1.5, 2.0, 3.0)
# the samples a hold has before the laser dot shows its mean (None: its settle, when the
# cells may be certain), chosen last (choose_camera)
CAMERA_SHOWS = (2, 4, 8, 12, None)


@dataclass(frozen=True)
class PoseJitter:
    """The pose model's keypoint jitter measured on real photos (``benchmarks/pose.py``), as a
    noise model with :class:`KinectNoise`'s ``offsets`` and ``jitter``: each joint's own
    (``ends``, ``forearm``) and the whole body's shift (``common``, one draw for every joint
    of a frame), each per camera axis (x, y, depth) in metres, the camera in front of the
    person looking at them.  ``rho``: each part's correlation from one frame to the next, an
    AR(1) process (``kinematic.correlated``, as the Kinect's): about none in image mode (the
    model sees each frame afresh), a half and more in video mode (it smooths across frames).
    The figures are the spreads pose.py measures about each sequence's mean times the
    ``level`` its AR(1) fit gives (a short sequence, more so a correlated one, spreads less
    about its own mean than the process does).  The constant per-person offset is
    KinectNoise's (an assumption: the model's own bias is unmeasured)."""

    ends: np.ndarray
    forearm: np.ndarray
    common: np.ndarray
    rho: dict[str, float]
    offset: float = KinectNoise.offset
    hand: dict | None = None      # the hand model's jitter (pose.hand_jitter), None: no hand model
    hands_every: int = 1          # the hand model on every this many frames, carried between
    steady: HoldParams | None = None   # the camera side's steadied placement (steady.py)

    @classmethod
    def of(cls, figures: dict, stat: str, hand: dict | None = None, hands_every: int = 1,
           steady: HoldParams | None = None) -> PoseJitter:
        own, corr = figures["own"], figures["correlation"]

        def level(part: str) -> float:
            v = corr[part]["level"]
            return v if math.isfinite(v) else 1.0

        return cls(own["ends"][stat] * level("ends"), own["forearm"][stat] * level("forearm"),
                   figures["common"][stat] * level("common"),
                   {p: (corr[p]["rho"] if math.isfinite(corr[p]["rho"]) else 0.0)
                    for p in ("ends", "forearm", "common")}, hand=hand, hands_every=hands_every,
                   steady=steady)

    def hands(self, land: np.ndarray, wrist_error: np.ndarray, wrist: np.ndarray,
              rng: np.random.Generator) -> np.ndarray:
        """The hand model's 21 landmarks as the camera side places them (``bodies.place_hand``),
        ``(frames, ..., 21, 3)``: ``land`` where they are (the person's offsets included),
        then in the image the hand model's own jitter (the hand's shift, one draw a frame,
        and each landmark's about it: independent from frame to frame, Hands runs on each
        crop afresh), in depth Pose's wrist's error ``wrist_error`` (frames, ..., 3) and each
        landmark's depth in the hand's metric shape (the fingertip's jitter, for every one).  On a
        frame without the hand model (``hands_every``) the last hands are moved as Pose's
        noisy ``wrist`` moved since, as ``Finder.carry_hands`` moves them."""
        assert self.hand is not None
        c, o = np.array([*self.hand["common"], 0.0]), np.array([*self.hand["own"], self.hand["depth"]])
        out = (land + rng.normal(0.0, self._world(c), (*land.shape[:-2], 1, 3))
               + rng.normal(0.0, self._world(o), land.shape))
        out[..., 1] += wrist_error[..., None, 1]          # the camera's depth: the table's y
        for k in range(len(out)):
            seen = k - k % self.hands_every
            if seen != k:
                out[k] = out[seen] + (wrist[k] - wrist[seen])[..., None, :]
        return out

    @staticmethod
    def _world(camera_axes: np.ndarray) -> np.ndarray:
        # the camera faces the person (who faces +y): its x is the table's x, its y the
        # table's z, its depth the table's y; signs do not matter to a zero-mean spread
        return np.array([camera_axes[0], camera_axes[2], camera_axes[1]])

    def offsets(self, names: list[str], shape: tuple[int, ...], rng: np.random.Generator) -> dict:
        return {n: rng.normal(0.0, self.offset, (*shape, 3)) for n in names}

    def jitter(self, names: list[str], frames: int, shape: tuple[int, ...], rng: np.random.Generator,
               dt: float = 1 / 30) -> dict:
        # rho is per frame at pose.py's 30 frames a second: frames dt apart are rho ** (30 dt)
        def rho(part: str) -> float:
            return self.rho[part] ** (30.0 * dt)

        body = correlated(rng.normal(0.0, self._world(self.common), (frames, *shape, 3)), rho("common"))
        out = {}
        for n in names:
            part = "forearm" if n in FOREARM_JOINTS else "ends"
            own = rng.normal(0.0, self._world(getattr(self, part)), (frames, *shape, 3))
            out[n] = body + correlated(own, rho(part))
        return out


# steady.TRUNK's points as the simulation's joints: Head is Pose's ears' midpoint
TRUNK = {"ShoulderLeft": 1 / 3, "ShoulderRight": 1 / 3, "Head": 1 / 3}


def steadied(joints: dict, hand: np.ndarray | None, params: HoldParams, dt: float) -> None:
    """Move the joints (frames, ..., 3) as the camera side's :class:`~rosa.plugins.gesture.
    steady.SteadyBodies` moves Pose's points: by a steady hold's estimate of the upper trunk
    minus each frame's; the hand model's ``hand`` (frames, ..., 21, 3) takes its depth (the
    table's y) from the moved wrist, its image position is its own.  In place."""
    centre = sum(w * joints[n] for n, w in TRUNK.items())
    hold, shift = SteadyHold(params), np.empty_like(centre)
    for k in range(len(centre)):
        shift[k] = hold(centre[k], k * dt) - centre[k]
    for n in joints:
        joints[n] = joints[n] + shift
    if hand is not None:
        hand[..., 1] += shift[..., None, 1]
        joints["HandTipRight"] = hand[..., HAND_TIP, :]


def noise(condition: str) -> KinectNoise:
    base = KinectNoise()
    if condition == "paper":
        return base
    return replace(base, ends=base.ends * STRESS["scale"], forearm=base.forearm * STRESS["scale"],
                   outlier_rate=STRESS["outlier_rate"], outlier=STRESS["outlier"])


def targets13() -> np.ndarray:
    xs, zs = (-1.0, 0.0, 1.0), (0.8, 1.4, 2.0)
    pts = [(x, 2.5, z) for z in zs for x in xs] + [(x, 2.5, z) for z in (1.1, 1.7) for x in (-0.5, 0.5)]
    return np.array(pts)


def noisy(poses: list[dict], frames: int, shape: tuple[int, ...], kn: KinectNoise | PoseJitter, seed: int,
          hands: bool, dt: float = DT) -> tuple[dict, np.ndarray | None]:
    """Noisy joints (frames, *shape, 3) of static ``poses`` (one per last axis of shape)."""
    rng = np.random.default_rng(seed)
    off, jit = kn.offsets(NAMES, shape, rng), kn.jitter(NAMES, frames, shape, rng, dt)
    true = {n: np.array([p[n] for p in poses]) for n in NAMES}
    joints = {n: true[n] + off[n] + jit[n] for n in NAMES}
    if isinstance(kn, PoseJitter) and kn.hand is not None:      # a camera with the hand model
        seen = [{n: true[n][i] + off[n][i] for n in NAMES} for i in range(len(poses))]
        land = np.broadcast_to(np.array([hand_landmarks(p, "Right") for p in seen]),
                               (frames, len(poses), 21, 3))
        hand = kn.hands(land, jit["WristRight"], joints["WristRight"], rng)
        joints["HandTipRight"] = hand[..., HAND_TIP, :]
        if kn.steady is not None:
            steadied(joints, hand, kn.steady, dt)
        return joints, hand
    if isinstance(kn, PoseJitter) and kn.steady is not None:
        steadied(joints, None, kn.steady, dt)
    if not hands:
        return joints, None
    land = np.array([hand_landmarks(p, "Right") for p in poses])          # (targets, 21, 3)
    j = rng.normal(0.0, kn.ends, (frames, *shape, 21, 3))
    return joints, land + j


@dataclass
class Track:
    """The spot over frames (axis 0): the point the plugin shows (the laser dot), and with a
    steady hold its mean, the mean's standard error, the hold's start and whether it is held,
    as :class:`~rosa.plugins.gesture.spot.CertainCells` reads them."""

    xy: np.ndarray
    mean: np.ndarray | None = None
    stderr: np.ndarray | None = None
    start: np.ndarray | None = None
    held: np.ndarray | None = None

    def scaled(self, unit: float) -> Track:
        m, e = self.mean, self.stderr
        return Track(self.xy / unit, None if m is None else m / unit, None if e is None else e / unit,
                     self.start, self.held)


def track(points: np.ndarray, params: OneEuroParams | None, hold: HoldParams | None = None,
          dt: float = DT) -> Track:
    """``points`` (frames, ..., k) through the filter and the steady hold, as the plugin's
    :class:`~rosa.plugins.gesture.pointer.Pointer` runs them."""
    if params is None and hold is None:
        return Track(points)
    f = Smoother(params) if params is not None else None
    h = SteadyHold(hold) if hold is not None else None
    out = np.empty_like(points)
    mean, se = np.empty_like(points), np.empty_like(points)
    start, held = np.empty(points.shape[:-1]), np.empty(points.shape[:-1], dtype=bool)
    for k in range(len(points)):
        v = f(points[k], k * dt) if f is not None else points[k]
        out[k] = h(points[k], k * dt, v) if h is not None else v
        if h is not None:
            mean[k], se[k], start[k], held[k] = h.mean(), h.stderr(), h.start, h.held()
    return Track(out, mean, se, start, held) if h is not None else Track(out)


def smooth(points: np.ndarray, params: OneEuroParams | None, hold: HoldParams | None = None,
           dt: float = DT) -> np.ndarray:
    """The shown point of :func:`track`."""
    return track(points, params, hold, dt).xy


def anchored_ray(method: str, joints: dict, hands: np.ndarray | None, anchor: OneEuroParams | None,
                 dt: float = DT) -> Ray:
    """The ray over frames (axis 0), moved with the shoulder smoothed by ``anchor`` as the
    plugin's :class:`~rosa.plugins.gesture.pointer.Pointer` moves it."""
    origin, direction = ray(method, "Right", joints, hands)   # type: ignore[misc]
    if anchor is not None:
        shoulder = joints["ShoulderRight"]
        origin = origin + smooth(shoulder, anchor, dt=dt) - shoulder
    return origin, direction


# -- the 13-dot test ---------------------------------------------------------------------

def dot_points(method: str, split: str, condition: str, strategy: str, params: OneEuroParams | None,
               quick: bool, kn: PoseJitter | None = None, anchor: OneEuroParams | None = None,
               hold: HoldParams | None = None, rate: float = RATE) -> np.ndarray:
    """Plane points (seeds, frames of a second, targets, 2) of the evaluated second, the
    second of two at ``rate`` frames a second; ``kn``: the noise instead of ``condition``'s."""
    person = Person(0.0, 0.0, floor=0.0, yaw=90.0)
    poses = [person.pointing(t, "Right", strategy, 1.0) for t in targets13()]
    out, second = [], int(round(rate))
    for seed in SEEDS[split][: 3 if quick else None]:
        joints, hands = noisy(poses, 2 * second, (len(poses),), kn or noise(condition), seed,
                              method == "index_finger", 1 / rate)
        hit, _ = hit_plane(*anchored_ray(method, joints, hands, anchor, 1 / rate), *PLANE)
        out.append(smooth(hit[..., [0, 2]], params, hold, 1 / rate)[second:])
    return np.array(out)


def spread_accuracy(points: np.ndarray) -> tuple[float, float]:
    """The paper's spread and the accuracy, cm, averaged over persons and targets."""
    mean = points.mean(axis=1, keepdims=True)
    spread = np.linalg.norm(points - mean, axis=-1).mean()
    acc = np.linalg.norm(mean[:, 0] - targets13()[None, :, [0, 2]], axis=-1).mean()
    return float(spread * 100), float(acc * 100)


def fit_noise(quick: bool) -> dict:
    """The jitter figures that give the paper's two spreads on dev (spread² is linear in
    the two variances, so two unit runs and a 2 × 2 solve give them)."""
    def raw_sq(method: str, ends: float, forearm: float) -> float:
        kn = replace(KinectNoise(), ends=ends, forearm=forearm, offset=0.0)
        person = Person(0.0, 0.0, floor=0.0, yaw=90.0)
        poses = [person.pointing(t, "Right", "arm", 1.0) for t in targets13()]
        pts = []
        for seed in SEEDS["dev"][: 3 if quick else None]:
            joints, _ = noisy(poses, 60, (len(poses),), kn, seed, False)
            origin, direction = ray(method, "Right", joints)   # type: ignore[misc]
            pts.append(hit_plane(origin, direction, *PLANE)[0][..., [0, 2]][30:])
        return spread_accuracy(np.array(pts))[0] ** 2

    unit = 0.001
    a = np.array([[raw_sq(m, unit, 0.0), raw_sq(m, 0.0, unit)] for m in ("shoulder_hand", "elbow_hand")])
    b = np.array([PAPER["shoulder_hand"] ** 2, PAPER["elbow_hand"] ** 2])
    ends_sq, forearm_sq = np.linalg.solve(a, b)
    return {"ends": unit * math.sqrt(max(ends_sq, 0.0)), "forearm": unit * math.sqrt(max(forearm_sq, 0.0))}


# -- the table ---------------------------------------------------------------------------

@dataclass
class Lanes:
    """Simulated persons selecting a list of cells each, one after the other."""

    joints: dict            # name -> (frames, lanes, 3), the Kinect's view
    cells: list[list[tuple[int, int]]]
    arrivals: list[int]     # frame index of each target's arrival (same in every lane)
    frames: int
    rate: float = RATE      # frames a second
    hold: float = 3.0       # seconds each target is held after the arm arrives
    true: dict | None = None    # the joints without the tracker's jitter (its offsets kept)
    hands: np.ndarray | None = None        # a camera's hand model: (frames, lanes, 21, 3)
    true_hands: np.ndarray | None = None   # ... without its jitter

    @property
    def dt(self) -> float:
        return 1 / self.rate


MOVE, HOLD, WARM = 0.5, 3.0, 1.0
# the camera's dwells (CAMERA_DWELLS) go up to 3 s: its targets are held a second longer
CAMERA_HOLD = 4.0


def table_lanes(split: str, condition: str, method: str, quick: bool, kn: PoseJitter | None = None,
                rate: float = RATE, held: float = HOLD) -> Lanes:
    parity = 0 if split == "dev" else 1
    cells = [(x, y) for y in range(1, GRID.rows) for x in range(1, GRID.columns)
             if GRID.contains(x, y) and (x + y) % 2 == parity]
    np.random.default_rng(7 + parity).shuffle(cells)
    if quick:
        cells = cells[:48]
    lanes = 16 if quick else 32
    seqs = [s for s in (cells[i::lanes] for i in range(lanes)) if s]
    per = max(len(s) for s in seqs)
    move, hold, warm = (int(round(v * rate)) for v in (MOVE, held, WARM))
    frames = warm + per * (move + hold)
    kn = kn or noise(condition)
    with_hand = isinstance(kn, PoseJitter) and kn.hand is not None
    joints = {n: np.empty((frames, len(seqs), 3)) for n in NAMES}
    true = {n: np.empty((frames, len(seqs), 3)) for n in NAMES}
    true_hands = np.empty((frames, len(seqs), 21, 3)) if with_hand else None
    hands = np.empty((frames, len(seqs), 21, 3)) if with_hand else None
    for lane, seq in enumerate(seqs):
        rng = np.random.default_rng((1000 if split == "dev" else 2000) + lane)
        off, jit = kn.offsets(NAMES, (), rng), kn.jitter(NAMES, frames, (), rng, 1 / rate)
        aims = [corrected_aim(USER, (GRID.cell * x, GRID.cell * y, 0.0), method, offsets=off,
                              straight=0.97, hand=with_hand) for x, y in [(20, 12), *seq]]
        aims += [aims[-1]] * (per + 1 - len(aims))             # a short lane holds its last
        k = 0
        for i, aim in enumerate(aims):
            still = USER.pointing(aim, "Right", "arm", 0.97)
            for f in range(warm if i == 0 else move + hold):
                pose = still
                if i > 0 and f < move:
                    pose = USER.pointing(aims[i - 1] + (aim - aims[i - 1]) * min_jerk((f + 1) / move),
                                         "Right", "arm", 0.97)
                for n in NAMES:
                    joints[n][k, lane] = pose[n] + off[n] + jit[n][k]
                    true[n][k, lane] = pose[n] + off[n]
                if true_hands is not None:
                    true_hands[k, lane] = hand_landmarks({n: true[n][k, lane] for n in NAMES}, "Right")
                k += 1
        if hands is not None and true_hands is not None:
            assert isinstance(kn, PoseJitter)
            hands[:, lane] = kn.hands(true_hands[:, lane], jit["WristRight"], joints["WristRight"][:, lane],
                                      rng)
            joints["HandTipRight"][:, lane] = hands[:, lane, HAND_TIP]
    if isinstance(kn, PoseJitter) and kn.steady is not None:
        steadied(joints, hands, kn.steady, 1 / rate)
    arrivals = [warm + i * (move + hold) + move for i in range(per)]
    return Lanes(joints, seqs, arrivals, frames, rate, held, true, hands, true_hands)


def table_cells(lanes: Lanes, method: str, params: OneEuroParams | None,
                anchor: OneEuroParams | None = None, hold: HoldParams | None = None) -> Track:
    """The spot in grid units, (frames, lanes, 2), with its hold's figures."""
    hit, _ = hit_plane(*anchored_ray(method, lanes.joints, lanes.hands, anchor, lanes.dt))
    return track(hit[..., :2], params, hold, lanes.dt).scaled(GRID.cell)


def aimed(lanes: Lanes, method: str) -> np.ndarray:
    """Where the arm points on the table without the tracker's jitter, (frames, lanes, 3):
    what the laser dot's errors (:func:`dot_error`, :func:`held_dot_error`) are measured from."""
    hit, _ = hit_plane(*ray(method, "Right", lanes.true, lanes.true_hands))    # type: ignore[misc]
    return hit


def dot_error(lanes: Lanes, hit: np.ndarray, tr: Track) -> tuple[float, float]:
    """How far the shown point (the laser dot) is from where the arm points (``hit``, of
    :func:`aimed`), over each move and the half second after it (cm, median and p95)."""
    move, after = (int(round(v * lanes.rate)) for v in (MOVE, 0.5))
    frames = np.concatenate([np.arange(a - move, a + after) for a in lanes.arrivals[1:]])
    d = np.linalg.norm(tr.xy[frames] * GRID.cell - hit[frames, :, :2], axis=-1) * 100
    return float(np.median(d)), float(np.percentile(d, 95))


def held_dot_error(lanes: Lanes, hit: np.ndarray, tr: Track) -> tuple[float, float, np.ndarray]:
    """How far the shown point (the laser dot) is from where the arm points (``hit``, of
    :func:`aimed`) while the hand holds still, from each arrival to the end of its hold (cm:
    mean, p95, and each hold's mean, so that two settings on the same lanes compare hold by
    hold)."""
    hold = int(round(lanes.hold * lanes.rate))
    frames = np.array([np.arange(a, min(a + hold, lanes.frames)) for a in lanes.arrivals[1:]])
    # (holds, frames, lanes)
    d = np.linalg.norm(tr.xy[frames] * GRID.cell - hit[frames][..., :2], axis=-1) * 100
    return float(d.mean()), float(np.percentile(d, 95)), d.mean(axis=1).ravel()


def within_one_se(per: dict) -> list:
    """The keys of ``per`` (each a sample per hold, the same holds) whose mean differs from
    the smallest mean's by at most one standard error of that paired difference."""
    best = min(per, key=lambda k: per[k].mean())
    out = []
    for k, v in per.items():
        diff = v - per[best]
        se = diff.std(ddof=1) / math.sqrt(diff.size) if diff.size > 1 else 0.0
        if diff.mean() <= se:
            out.append(k)
    return out


NOWHERE = (-10**6, -10**6)      # the cell sequence's mark for "no cell shown"


def shown_cells(lanes: Lanes, tr: Track, margin: float, certainty: float | None
                ) -> tuple[np.ndarray, np.ndarray | None, np.ndarray | None]:
    """The cell shown on each frame, (frames, lanes, 2) (NOWHERE: none), and with
    ``certainty`` since when the dwell counts on it and whether it is sure, (frames, lanes)."""
    seq = np.empty(tr.xy.shape, dtype=int)
    if certainty is None or tr.mean is None:
        cells = Cells(margin)
        for k in range(lanes.frames):
            seq[k] = cells(tr.xy[k])
        return seq, None, None
    assert tr.stderr is not None and tr.start is not None and tr.held is not None
    certain, since = CertainCells(margin, certainty), np.empty(tr.xy.shape[:-1])
    sure = np.empty(tr.xy.shape[:-1], dtype=bool)
    for k in range(lanes.frames):
        cell, shown, sure[k], since[k] = certain(tr.mean[k], tr.stderr[k], tr.start[k], tr.held[k],
                                                 k * lanes.dt)
        seq[k] = np.where(shown[..., None], cell, NOWHERE)
    return seq, since, sure


def score_table(lanes: Lanes, tr: Track, margin: float, dwell: float, certainty: float | None = None) -> dict:
    seq, since, sure = shown_cells(lanes, tr, margin, certainty)
    dt = lanes.dt
    move, hold, two = (int(round(v * lanes.rate)) for v in (MOVE, lanes.hold, 2.0))
    ok, wrong, times, changes, changed_trials, trials = 0, 0, [], 0, 0, 0
    for lane, targets in enumerate(lanes.cells):
        d, selected = Dwell(dwell), {}
        for k in range(lanes.frames):
            cell = (int(seq[k, lane, 0]), int(seq[k, lane, 1]))
            if cell == NOWHERE:
                d(None, k * dt)
            elif d(cell, k * dt, None if since is None else float(since[k, lane]),
                   True if sure is None else bool(sure[k, lane]))[1]:
                selected[k] = cell
        for i, target in enumerate(targets):
            trials += 1
            a = lanes.arrivals[i]
            first = next((k for k in sorted(selected) if a - move < k < a + hold), None)
            if first is not None and selected[first] == target and (first - a) * dt <= dwell + 1.0:
                ok += 1
                times.append((first - a) * dt)
            wrong += first is not None and selected[first] != target
            window = [tuple(seq[k, lane]) for k in range(a, min(a + two, lanes.frames))]
            reached = next((j for j, c in enumerate(window) if c == target), None)
            if reached is not None:
                n = sum(1 for j in range(reached + 1, len(window)) if window[j] != window[j - 1])
                changes += n
                changed_trials += n > 0
    t = np.array(times) if times else np.array([math.inf])
    return {"trials": trials, "ok": ok, "wrong": wrong, "median": float(np.median(t)),
            "p95": float(np.percentile(t, 95)), "max": float(t.max()), "changes": changes,
            "changed_trials": changed_trials}


def run_table(lanes: Lanes, method: str, params: OneEuroParams | None, margin: float, dwell: float,
              anchor: OneEuroParams | None = None, hold: HoldParams | None = None,
              certainty: float | None = None) -> dict:
    tr = table_cells(lanes, method, params, anchor, hold)
    out = score_table(lanes, tr, margin, dwell, certainty)
    if lanes.true is not None and lanes.rate != RATE:       # the camera's rows: the dot too
        hit = aimed(lanes, method)
        out["dot"] = dot_error(lanes, hit, tr)
        out["held dot"] = held_dot_error(lanes, hit, tr)
    return out


# -- choosing on dev, reporting on test ----------------------------------------------------

def choose(quick: bool, dwell: float) -> dict:
    """The ray, filter and hysteresis, chosen on dev.  The ray: the smallest raw dev spread
    among the rays whose joints' jitter the paper's figures pin down (the arm's joints: not
    head_hand, whose Head jitter is assumed, nor index_finger, which a Kinect cannot give).
    The filter and hysteresis: among those that, with paper noise, select every dev cell right
    and in time (p95 within dwell + 0.15 s, 50 ms inside the target so that the choice does
    not sit on its edge) with no cell change in a hold, the fewest cell changes with stress
    noise, then the most right, the quickest (p95), and the smallest smoothed 13-dot spread."""
    progress("choosing the ray on dev ...")
    raw = {m: spread_accuracy(dot_points(m, "dev", "paper", "arm", None, quick))[0] for m in CANDIDATES}
    method = min(raw, key=raw.__getitem__)
    lanes = {c: table_lanes("dev", c, method, quick) for c in ("paper", "stress")}
    best, tried = None, 0
    for params in FILTERS:
        progress(f"dev: {params} ...")
        spread = spread_accuracy(dot_points(method, "dev", "paper", "arm", params, quick))[0]
        xy = {c: table_cells(lanes[c], method, params) for c in lanes}
        for margin in MARGINS:
            tried += 1
            paper = score_table(lanes["paper"], xy["paper"], margin, dwell)
            if paper["ok"] < paper["trials"] or paper["p95"] > dwell + EXTRA_CHOICE or paper["changes"]:
                continue
            stress = score_table(lanes["stress"], xy["stress"], margin, dwell)
            key = (stress["changes"], -stress["ok"], round(stress["p95"], 2), round(spread, 3))
            if best is None or key < best[0]:
                best = (key, params, margin)
    if best is None:
        raise SystemExit("no filter and hysteresis on the grid meets the dev targets with paper noise")
    return {"method": method, "filter": best[1], "margin": best[2], "dev_raw": raw, "tried": tried}


def pose_figures(quick: bool) -> dict | str:
    """The pose model's jitter on dev and test copies of the photos (``benchmarks/pose.py``,
    with sway), or why it cannot be measured here."""
    try:
        import pose
    except ImportError as exc:
        return f"not measured: {exc} (./setup.sh installs the camera models)"
    try:
        out = {mode: {split: pose.jitter(split, quick, sway=True, mode=mode) for split in ("dev", "test")}
               for mode in POSE_MODES}
        out["hand"] = {split: pose.hand_jitter(split, quick) for split in ("dev", "test")}
        return out
    except FileNotFoundError as exc:
        return f"not measured: {exc}"


POSE_STATS = {"median": "typical joint", "p90": "unsure arm"}
# Pose's modes (the camera side's pose_mode): image, the default, first; the settings are
# chosen with its jitter, and video mode is measured with them and the raw ray only
POSE_MODES = {"image": "image mode", "video": "video mode (option)"}
DEFAULT_MODE = next(iter(POSE_MODES))


def camera_key(t: dict, dwell: float) -> tuple:
    """The camera's choice's order: first those that select every dev cell right with the p95
    within the dwell + 0.15 s and no cell change in a hold, the shortest dwell first; then the
    rest, the fewest wrong first, then the shortest dwell, the fewest changes, the quickest."""
    late = float(np.nan_to_num(t["p95"] - dwell, nan=math.inf))
    wrong = t["trials"] - t["ok"]
    if wrong == 0 and late <= EXTRA_CHOICE and t["changes"] == 0:
        return (0, 0, dwell, 0, round(late, 2))
    return (1, wrong, dwell, t["changes"], round(late, 2))


def choose_camera(lanes: Lanes, method: str) -> dict:
    """The camera source's filter, anchor, hysteresis and dwell, on the dev table with the
    pose model's typical jitter, in :func:`camera_key`'s order.  Then, with that filter and
    anchor, the steady hold (``CAMERA_HOLDS``, with each hysteresis, dwell and certainty),
    kept only if it comes first in the same order.  With certain cells the filter moves the
    laser dot alone, so it is chosen last, among none, the Kinect's and the first stage's, as
    the one whose dot keeps closest to where the arm points during a move."""
    best, tried = None, 0
    for anchor in CAMERA_ANCHORS:
        for params in CAMERA_FILTERS:
            progress(f"camera, dev: anchor {anchor and anchor.min_cutoff}, {params} ...")
            tr = table_cells(lanes, method, params, anchor)
            for margin, dwell in itertools.product(CAMERA_MARGINS, CAMERA_DWELLS):
                tried += 1
                t = score_table(lanes, tr, margin, dwell)
                key = camera_key(t, dwell)
                if best is None or key < best[0]:
                    best = (key, PointingConfig(ray=method, filter=params, hysteresis=margin, dwell=dwell,
                                                anchor=anchor), t)
    assert best is not None
    unheld = best
    for hold in CAMERA_HOLDS:
        progress(f"camera, dev: steady hold {hold} ...")
        tr = table_cells(lanes, method, unheld[1].filter, unheld[1].anchor, hold)
        for margin, dwell, z in itertools.product(CAMERA_MARGINS, CAMERA_DWELLS, CAMERA_CERTAINTIES):
            tried += 1
            t = score_table(lanes, tr, margin, dwell, z)
            key = camera_key(t, dwell)
            if key < best[0]:
                best = (key, replace(unheld[1], hysteresis=margin, dwell=dwell, hold=hold, certainty=z), t)
    config, dots, aim = best[1], {}, aimed(lanes, method)
    if config.certainty is not None:
        for params in (None, PointingConfig().filter, unheld[1].filter):
            tr = table_cells(lanes, method, params, config.anchor, config.hold)
            dots[params] = dot_error(lanes, aim, tr)
        config = replace(config, filter=min(dots, key=lambda f: dots[f]))
    shows = {}
    if config.hold is not None:
        hold = config.hold
        for show in CAMERA_SHOWS:
            tr = table_cells(lanes, method, config.filter, config.anchor, replace(hold, show=show))
            shows[show] = held_dot_error(lanes, aim, tr)
        # the one-standard-error rule: the most samples whose dot is as close as the closest's
        # within a standard error of their difference, hold by hold
        near = within_one_se({s: v[2] for s, v in shows.items()})
        show = max(near, key=lambda s: hold.settle if s is None else s)
        config = replace(config, hold=replace(hold, show=show))
    return {"config": config, "dev": best[2], "tried": tried, "unheld": unheld[1], "dots": dots,
            "shows": shows}


def measure_pose(quick: bool, chosen: dict, dwell: float) -> dict | str:
    """The 13-dot test and the table's selections with the pose model's jitter, in each of
    Pose's modes: that of its typical joint (the median) and of the arms it is unsure of (the
    90th percentile); in image mode (the default) raw, with the Kinect's settings and with the
    camera source's own, chosen here on dev with image mode's typical jitter; in video mode
    raw and with the camera's."""
    figures = pose_figures(quick)
    if isinstance(figures, str):
        return figures
    method = chosen["method"]
    kinect = PointingConfig(ray=method, filter=chosen["filter"], hysteresis=chosen["margin"], dwell=dwell)
    dots, table, camera = {}, {}, None
    side = CameraSettings()
    for mode in POSE_MODES:
        for stat in POSE_STATS:
            kn = {split: PoseJitter.of(f, stat, figures["hand"][split], side.hands_every, side.steady)
                  for split, f in figures[mode].items()}
            lanes = {split: table_lanes(split, "pose", method, quick, kn[split], CAMERA_BODIES_PER_S,
                                        CAMERA_HOLD) for split in ("dev", "test")}
            if camera is None:     # chosen with the default mode's typical jitter, the first stat
                camera = choose_camera(lanes["dev"], method)
            settings = {"kinect": kinect, "unheld": camera["unheld"], "camera": camera["config"]}
            if mode != DEFAULT_MODE:
                settings = {"camera": camera["config"]}
            for m in POSE_METHODS:
                progress(f"13-dot test, pose jitter ({mode}, {stat}): {m} ...")
                for split in ("dev", "test"):
                    dots[mode, stat, m, split, "raw"] = spread_accuracy(
                        dot_points(m, split, "pose", "arm", None, quick, kn[split], rate=CAMERA_BODIES_PER_S))
                    for name, c in settings.items():
                        dots[mode, stat, m, split, name] = spread_accuracy(
                            dot_points(m, split, "pose", "arm", c.filter, quick, kn[split], c.anchor, c.hold,
                                       CAMERA_BODIES_PER_S))
            for split in ("dev", "test"):
                progress(f"table, pose jitter ({mode}, {stat}), {split} ...")
                for name, c in settings.items():
                    table[mode, stat, split, name] = run_table(lanes[split], method, c.filter, c.hysteresis,
                                                               c.dwell, c.anchor, c.hold, c.certainty)
            if mode == DEFAULT_MODE and stat == "median":
                variants(figures, method, camera["config"], quick, dots, table)
    assert camera is not None
    return {"figures": figures, "dots": dots, "table": table, "camera": camera}


# the camera side as it was, and its other cadence, beside its default (the rows' labels)
CAMERA_SIDES = {"side: Pose alone, each frame's placement": (None, 1, None),
                "side: hand model on every 2nd frame, steadied": ("hand", 2, "steady"),
                "side: hand model on every frame, each frame's placement": ("hand", 1, None)}


def variants(figures: dict, method: str, config: PointingConfig, quick: bool, dots: dict,
             table: dict) -> None:
    """The 13-dot test and the table with the default mode's typical jitter and the camera
    settings, for other camera sides than the default (``CAMERA_SIDES``): what the hand
    model's placement and the steadied body each add."""
    for name, (hand, every, steady) in CAMERA_SIDES.items():
        progress(f"camera side variant: {name} ...")
        for split, f in figures[DEFAULT_MODE].items():
            kn = PoseJitter.of(f, "median", figures["hand"][split] if hand else None, every,
                               CameraSettings().steady if steady else None)
            lanes = table_lanes(split, "pose", method, quick, kn, CAMERA_BODIES_PER_S, CAMERA_HOLD)
            table[name, split] = run_table(lanes, method, config.filter, config.hysteresis, config.dwell,
                                           config.anchor, config.hold, config.certainty)
            dots[name, split] = spread_accuracy(dot_points(method, split, "pose", "arm", config.filter,
                                                           quick, kn, config.anchor, config.hold,
                                                           CAMERA_BODIES_PER_S))


def measure(quick: bool, fitted: dict | None) -> dict:
    t0 = time.perf_counter()
    defaults = PointingConfig()
    chosen = choose(quick, defaults.dwell)
    dots = {}
    for method in METHODS:
        progress(f"13-dot test: {method} ...")
        for split in ("dev", "test"):
            for params, kind in ((None, "raw"), (chosen["filter"], "smoothed")):
                for strategy in ("arm", "eye"):
                    dots[method, split, kind, strategy] = spread_accuracy(
                        dot_points(method, split, "paper", strategy, params, quick))
    stress_dots = {(m, s): spread_accuracy(dot_points(m, s, "stress", "arm", chosen["filter"], quick))
                   for m in sorted({"shoulder_hand", chosen["method"]}) for s in ("dev", "test")}
    table = {}
    for condition in ("paper", "stress"):
        for method in sorted({chosen["method"], "shoulder_hand", "elbow_wrist"}):
            for split in ("dev", "test"):
                progress(f"table: {condition}, {method}, {split} ...")
                lanes = table_lanes(split, condition, method, quick)
                table[condition, method, split] = run_table(lanes, method, chosen["filter"],
                                                            chosen["margin"], defaults.dwell)
    posed = measure_pose(quick, chosen, defaults.dwell)
    return {"chosen": chosen, "dots": dots, "stress_dots": stress_dots, "table": table, "pose": posed,
            "defaults": defaults, "fitted": fitted, "noise": KinectNoise(), "quick": quick,
            "elapsed": time.perf_counter() - t0}


# -- report --------------------------------------------------------------------------------

def _cm(v: tuple[float, float], i: int) -> str:
    return f"{v[i]:.2f}"


def rows(r: dict) -> list[harness.Row]:
    c, d = r["chosen"], r["dots"]
    out: list[harness.Row] = []
    for method in METHODS:
        for kind in ("raw", "smoothed"):
            dev, test = d[method, "dev", kind, "arm"], d[method, "test", kind, "arm"]
            paper = f"paper {PAPER[method]:.2f} cm" if method in PAPER and kind == "raw" else "-"
            target, result = paper, "info"
            if method == c["method"] and kind == "smoothed":
                target, result = f"<= {SPREAD_TARGET} cm", verdict(test[0] <= SPREAD_TARGET)
            out.append((f"13-dot spread at 2.5 m, {method}, {kind}",
                        f"dev {_cm(dev, 0)} / test {_cm(test, 0)} cm", target, result))
    for method in METHODS:
        a, e = d[method, "test", "smoothed", "arm"], d[method, "test", "smoothed", "eye"]
        out.append((f"13-dot accuracy (mean to target), {method}, smoothed, test: arm / eye pointing",
                    f"{_cm(a, 1)} / {_cm(e, 1)} cm", "-", "info"))
    for (method, split), v in sorted(r["stress_dots"].items()):
        if split == "test":
            dev = r["stress_dots"][method, "dev"]
            out.append((f"13-dot spread, stress noise, {method}, smoothed",
                        f"dev {_cm(dev, 0)} / test {_cm(v, 0)} cm", "-", "info"))
    dwell = r["defaults"].dwell
    for (condition, method, split), t in sorted(r["table"].items()):
        if split != "test":
            continue
        dv = r["table"][condition, method, "dev"]
        mark = " (chosen)" if method == c["method"] else ""
        out.append((f"table, {condition} noise, {method}{mark}: selections right",
                    f"dev {dv['ok']}/{dv['trials']} / test {t['ok']}/{t['trials']}", "every cell",
                    verdict(t["ok"] == t["trials"])))
        out.append((f"table, {condition} noise, {method}{mark}: time to select (median / p95 / max)",
                    f"test {t['median']:.2f} / {t['p95']:.2f} / {t['max']:.2f} s (dev p95 {dv['p95']:.2f})",
                    f"p95 <= {dwell + EXTRA_TARGET:.1f} s", verdict(t["p95"] <= dwell + EXTRA_TARGET)))
        out.append((f"table, {condition} noise, {method}{mark}: cell changes in a 2 s hold",
                    f"dev {dv['changes']} / test {t['changes']} (trials with any: {t['changed_trials']})",
                    "0", verdict(t["changes"] == 0)))
    return out + pose_rows(r)


def _mm(v: object) -> str:
    a = np.asarray(v) * 1000
    return f"{a[0]:.1f} / {a[1]:.1f}, depth {a[2]:.1f}"


def pose_rows(r: dict) -> list[harness.Row]:
    posed, c = r["pose"], r["chosen"]
    if isinstance(posed, str):
        return [("pose model keypoint jitter on real photos (camera side)", posed, "-", "info")]
    out: list[harness.Row] = []
    for mode, mname in POSE_MODES.items():
        f = posed["figures"][mode]
        for stat, what in POSE_STATS.items():
            out.append((f"pose model keypoint jitter on real photos (camera side), {mname}, {what} ({stat}): "
                        "each joint's own, ends; forearm; the whole body's shift (x / y, depth, mm)",
                        "; ".join(f"{sp} {_mm(f[sp]['own']['ends'][stat])}; "
                                  f"{_mm(f[sp]['own']['forearm'][stat])}; {_mm(f[sp]['common'][stat])}"
                                  for sp in ("dev", "test")), "-", "info"))
        out.append((f"pose model keypoint jitter, {mname}: correlation from frame to frame (AR(1) fit), "
                    "ends / forearm / the whole body's shift; the level over the measured spread",
                    "; ".join(f"{sp} " + " / ".join(f"{f[sp]['correlation'][g]['rho']:.2f}"
                                                    for g in ("ends", "forearm", "common"))
                              + ", x" + " / ".join(f"{f[sp]['correlation'][g]['level']:.2f}"
                                                  for g in ("ends", "forearm", "common"))
                              for sp in ("dev", "test")), "-", "info"))
    h = posed["figures"]["hand"]
    out.append(("hand model landmark jitter on real photos (camera side; the hands Hands finds), its "
                "image position: the hand's shift; each landmark's about it; Pose's wrist and knuckle on "
                "the same copies (x / y, mm); the fingertip's depth in the hand's shape (mm)",
                "; ".join(f"{sp} " + "; ".join(f"{h[sp][k][0] * 1000:.1f} / {h[sp][k][1] * 1000:.1f}"
                                               for k in ("common", "own", "pose"))
                          + f"; depth {h[sp]['depth'] * 1000:.1f} ({len(h[sp]['hands'])} hands)"
                          for sp in ("dev", "test")), "-", "info"))
    cam = posed["camera"]["config"]
    hold = (", steady hold" if cam.hold else "") + (", certain cells" if cam.certainty is not None else "")
    kinds = {"raw": "raw", "kinect": "Kinect's settings", "unheld": "camera's One Euro alone",
             "camera": "camera's settings" + hold}
    for mode, mname in POSE_MODES.items():
        for stat, what in POSE_STATS.items():
            for method in POSE_METHODS:
                for kind, label in kinds.items():
                    if (mode, stat, method, "dev", kind) not in posed["dots"]:
                        continue
                    dev = posed["dots"][mode, stat, method, "dev", kind]
                    test = posed["dots"][mode, stat, method, "test", kind]
                    target, result = "-", "info"
                    if method == c["method"] and kind == "camera":
                        target, result = f"<= {SPREAD_TARGET} cm", verdict(test[0] <= SPREAD_TARGET)
                    out.append((f"13-dot spread at 2.5 m, pose jitter ({mname}, {what}), {method}, {label}",
                                f"dev {_cm(dev, 0)} / test {_cm(test, 0)} cm", target, result))
            for kind, label in list(kinds.items())[1:]:
                if (mode, stat, "dev", kind) not in posed["table"]:
                    continue
                dv, t = posed["table"][mode, stat, "dev", kind], posed["table"][mode, stat, "test", kind]
                dwell = {"camera": posed["camera"]["config"], "unheld": posed["camera"]["unheld"]}.get(
                    kind, r["defaults"]).dwell
                name = f"table, pose jitter ({mname}, {what}), {c['method']}, {label}"
                out += [
                    (f"{name}: selections right",
                     f"dev {dv['ok']}/{dv['trials']} / test {t['ok']}/{t['trials']}",
                     "every cell", verdict(t["ok"] == t["trials"])),
                    (f"{name}: the first selection a wrong cell",
                     f"dev {dv['wrong']}/{dv['trials']} / test {t['wrong']}/{t['trials']}", "-", "info"),
                    (f"{name}: time to select (median / p95 / max)",
                     f"test {t['median']:.2f} / {t['p95']:.2f} / {t['max']:.2f} s (dev p95 {dv['p95']:.2f})",
                     f"p95 <= {dwell + EXTRA_TARGET:.1f} s", verdict(t["p95"] <= dwell + EXTRA_TARGET)),
                    (f"{name}: cell changes in a 2 s hold",
                     f"dev {dv['changes']} / test {t['changes']} (trials with any: {t['changed_trials']})",
                     "0", verdict(t["changes"] == 0)),
                ]
                if "dot" in t:
                    out.append((f"{name}: laser dot's distance from where the arm points, during a move and "
                                "0.5 s after (median / p95)",
                                f"dev {dv['dot'][0]:.1f} / {dv['dot'][1]:.1f}, test {t['dot'][0]:.1f} / "
                                f"{t['dot'][1]:.1f} cm", "-", "info"))
                if "held dot" in t:
                    hv, ht = dv["held dot"], t["held dot"]
                    out.append((f"{name}: laser dot's distance from where the arm points while the hand "
                                "holds still (mean / p95)",
                                f"dev {hv[0]:.2f} / {hv[1]:.2f}, test {ht[0]:.2f} / {ht[1]:.2f} cm",
                                "-", "info"))
    for name in CAMERA_SIDES:
        dv, t = posed["table"][name, "dev"], posed["table"][name, "test"]
        sd, st = posed["dots"][name, "dev"], posed["dots"][name, "test"]
        what = (f"pose jitter ({POSE_MODES[DEFAULT_MODE]}, typical joint), {c['method']}, camera's settings, "
                f"{name}")
        out += [
            (f"13-dot spread at 2.5 m, {what}", f"dev {_cm(sd, 0)} / test {_cm(st, 0)} cm", "-", "info"),
            (f"table, {what}: selections right / the first selection a wrong cell",
             f"dev {dv['ok']} / {dv['wrong']} of {dv['trials']}, "
             f"test {t['ok']} / {t['wrong']} of {t['trials']}",
             "-", "info"),
            (f"table, {what}: time to select p95; cell changes in a 2 s hold",
             f"dev {dv['p95']:.2f} s, {dv['changes']}; test {t['p95']:.2f} s, {t['changes']}", "-", "info"),
        ]
    return out


def camera_notes(r: dict) -> list[str]:
    posed = r["pose"]
    if isinstance(posed, str):
        return []
    cam = posed["camera"]
    k, f, a, h = cam["config"], cam["config"].filter, cam["config"].anchor, cam["config"].hold
    u = cam["unheld"]
    def filter_name(p: OneEuroParams | None) -> str:
        if p is None:
            return "none"
        return f"running median of {p.median}, One Euro {p.min_cutoff:g} Hz, beta {p.beta:g}"

    fname = filter_name(f)
    zs = ", ".join("off" if z is None else f"{z:g}" for z in CAMERA_CERTAINTIES)
    certain = "off" if k.certainty is None else f"{k.certainty:g} standard errors (of {zs})"
    dots = "; ".join(f"{filter_name(p)}: {m:.1f} / {q:.1f} cm" for p, (m, q) in cam["dots"].items())
    anchor = "none" if a is None else (f"running median of {a.median}, One Euro min_cutoff "
                                       f"{a.min_cutoff:g} Hz, beta {a.beta:g}")
    def shown(v: int | None) -> str:
        return "settle" if v is None else str(v)

    shows = "; ".join(f"{shown(v)}: {m:.3f} cm" for v, (m, _, _) in cam.get("shows", {}).items())
    hold = "none" if h is None else (f"CUSUM drift {h.drift:g}, threshold {h.threshold:g} noise deviations, "
                                     f"settle {h.settle} samples, noise from {h.memory} differences, "
                                     f"clip {h.clip:g}, the dot on the mean from {shown(h.show)} samples")
    same = (CAMERA_POINTING.filter, CAMERA_POINTING.anchor, CAMERA_POINTING.hysteresis,
            CAMERA_POINTING.dwell, CAMERA_POINTING.hold, CAMERA_POINTING.certainty) == (
                f, a, k.hysteresis, k.dwell, h, k.certainty)
    return [
        f"camera rows at {CAMERA_BODIES_PER_S:g} frames a second (CAMERA_BODIES_PER_S: at most the user's "
        "bodies a second in the pose section's live runs with the face plugin running, the lowest being "
        "with three people; the Kinect rows at 30); the camera's targets held "
        f"{CAMERA_HOLD:g} s (the Kinect's {HOLD:g}) so that its longest dwell, "
        f"{max(CAMERA_DWELLS):g} s, can select; video mode's correlation per frame is pose.py's at 30 "
        "frames a second taken to the power 30 / 15",
        f"camera source chosen on the dev table with {DEFAULT_MODE} mode's typical pose jitter "
        f"({cam['tried']} filter, anchor, hysteresis, dwell, hold and certainty sets tried; dwells "
        f"{', '.join(f'{d:g}' for d in CAMERA_DWELLS)} s): first every dev cell right with the p95 within "
        f"the dwell + {EXTRA_CHOICE:g} s and no cell change in a hold, the shortest dwell; else the fewest "
        f"wrong, then the shortest dwell: table point {fname}; shoulder anchor {anchor}; hysteresis "
        f"{k.hysteresis:g} cell (under 0.5, so that a neighbouring cell stays reachable); "
        f"dwell {k.dwell:g} s; steady hold {hold} ({len(CAMERA_HOLDS)} holds tried on the first stage's "
        f"filter and anchor); certain cells {certain}; the One Euro filter alone chose hysteresis "
        f"{u.hysteresis:g}, dwell {u.dwell:g} s"
        + (f"; with certain cells the filter moves the dot alone, chosen by the dot's median distance on "
           f"dev (median / p95: {dots})" if dots else "")
        + (f"; then the samples before the dot shows the hold's mean: the most whose held dot on dev is "
           f"as close as the closest's within one standard error of their difference, hold by hold (its "
           f"mean distance from where the arm points while the hand holds still: {shows})"
           if shows else ""),
        "camera defaults (rosa.plugins.gesture.pointer.CAMERA_POINTING): "
        + ("the dev choice" if same else "NOT the dev choice: update them"),
    ]


def notes(r: dict) -> list[str]:
    c, kn, dflt = r["chosen"], r["noise"], r["defaults"]
    f = c["filter"]
    out = [
        f"chosen on dev: ray {c['method']} (dev raw spreads: "
        + ", ".join(f"{m} {v:.2f}" for m, v in c["dev_raw"].items())
        + f" cm); running median of {f.median}, One Euro min_cutoff {f.min_cutoff:g} Hz, beta {f.beta:g}, "
        f"d_cutoff {f.d_cutoff:g}; hysteresis {c['margin']:g} cell ({c['tried']} filter and hysteresis "
        f"pairs tried); dwell {dflt.dwell:g} s",
        "plugin defaults (rosa.plugins.gesture.pointer.PointingConfig): ray "
        f"{dflt.ray}, filter {dflt.filter}, hysteresis {dflt.hysteresis:g}: "
        + ("the dev choice" if (dflt.ray, dflt.filter, dflt.hysteresis) == (c["method"], f, c["margin"])
           else "NOT the dev choice: update them"),
        f"Kinect v2 jitter (KinectNoise): ends {kn.ends * 1000:.2f} mm, forearm {kn.forearm * 1000:.2f} mm "
        "per axis, fitted to the paper's 7.5 figures (Strazdas et al. 2022) under this simulation's "
        "geometry; "
        f"correlated over {kn.tau:g} s, a constant {kn.offset * 100:g} cm per joint and axis per person "
        "(assumptions); the shape (Gaussian and uniform outliers, per-person offsets) after Wang, Kurillo, "
        "Ofli and Bajcsy, ICHI 2015",
        f"stress noise (assumption): {STRESS['scale']:g} x that jitter, and "
        f"{STRESS['outlier_rate'] * 100:g} % "
        f"of joint frames off by up to {STRESS['outlier'] * 100:g} cm per axis",
        "index_finger: from 21 simulated hand landmarks with the 'ends' jitter each (an assumption: the "
        "hand model's jitter is unmeasured); a Kinect gives none, so it is not a candidate",
        "pose jitter: benchmarks/pose.py's figures (zidane.jpg and bus.jpg under sensor noise and sway, "
        "dev seeds for the dev persons, test seeds for the test persons), in metres whatever the "
        "distance, the camera in front of the person; image mode (the camera side's default) and video "
        "mode (pose_mode: video), each part's jitter an AR(1) process with the correlation pose.py fits "
        "(kinematic.correlated, as the Kinect's), its level the measured spread times the fit's level; "
        "the same 1 cm per-person offset as the Kinect's (assumption); video mode's smoothing is "
        "simulated as noise only (its lag on a real move is not); rows with the Kinect's settings use "
        "its dev choice above, rows with the camera's those chosen below (video mode: the same "
        "settings, one CAMERA_POINTING for both modes)",
        *camera_notes(r),
        "13-dot targets: 3 x 3 over 2.0 x 1.2 m centred 1.4 m above the floor, and 4 between (assumption)",
        "table: the user stands at the near edge, 0.3 m from it, the arm 97 % straight; each trial starts "
        "from the previous target (a random order), the aim corrected by the spot's feedback",
        f"run took {r['elapsed']:.0f} s" + (" (--quick: fewer persons and cells)" if r["quick"] else ""),
    ]
    if r["fitted"]:
        out.insert(2, f"--fit-noise on dev gave ends {r['fitted']['ends'] * 1000:.2f} mm, forearm "
                      f"{r['fitted']['forearm'] * 1000:.2f} mm (KinectNoise's defaults are these, rounded)")
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    harness.main_options(parser)
    parser.add_argument("--quick", action="store_true", help="fewer persons and cells (a smoke run)")
    parser.add_argument("--fit-noise", action="store_true",
                        help="fit the jitter figures to the paper's spreads on dev and print them")
    args = parser.parse_args(argv)
    fitted = fit_noise(args.quick) if args.fit_noise else None
    if fitted:
        progress(f"fitted: ends {fitted['ends'] * 1000:.3f} mm, forearm {fitted['forearm'] * 1000:.3f} mm")
    r = harness.stamp(measure(args.quick, fitted), "numpy")
    harness.publish("pointing", args, r, rows(r), notes(r))
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""``FacePlugin``: the paper's Face Module (5.4) and Attention Module (5.5) as an engine plugin.

Config (every key optional; defaults and meanings in :mod:`.config`)::

    plugins:
      - use: face
        config:
          source: 0                   # camera index or URL, video file, image folder, image, none
          fps: 1                      # images a second from a folder
          loop: false                 # play a video or folder again at its end
          rate: 15                    # frames analysed a second, at most
          camera: {fov_deg: 60, head_offset: [0, 0, 0]}   # or focal_px
          models: {detector: mediapipe_full, min_score: 0.7, max_faces: 6, tiles: 3}
          identify: {metric: euclidean, threshold: 0.57, rate: 3, votes: 3, min_face: 80,
                     min_sharpness: 37}
          attention: {field_of_view: 60, gaze_weight: 0.3, near: 1.0, threshold: 0.5,
                      window: 3, settle: 0.5}
          tracking: {forget_after: 2, min_iou: 0.3, max_shift: 1, remember: 10, return_shift: 3}
          publish_embeddings: false   # true at a registration workstation

Publishes ``attention`` (Attention) for every person in view on every analysed frame, with
their engagement level, and ``face`` (Face) a few times a second per person, each time their
face was sharp and large enough to be identified; both carry the person's track id
(``person_id``), so that the session binds a face to its attention.  People are recognised
against the registered faces on the blackboard key ``face_gallery``, which the users plugin
keeps (without it everyone is unknown, -1).  The signed-in person's expression is on the
blackboard key ``user_expression`` as ``{label, score, since}`` (None while they are not in
view), so that a behaviour can react to it, e.g. ``user_expression.label == 'sad' and
since(user_expression.since) > 5``.

A camera is read on the wall clock only: on a simulated clock (a scenario, whose faces are
scripted) it is not opened and the plugin stays idle.  A video file or image folder on a
simulated clock is analysed inline, frame ``k`` at ``k / rate`` seconds after the start, so
that every run is the same; on the wall clock a worker thread reads and analyses frames
and another has the embeddings computed in a child process (dlib's holds the interpreter
lock while it computes), and the loop never waits for either.  A source that
cannot be opened, or stops giving frames, fails the plugin with one sentence; the
workstation goes on without it.  The source is opened once per workstation: the gesture
plugin naming the same camera or file reads the same opened one (:mod:`rosa.plugins.vision.shared`).
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import replace
from typing import Any

from rosa.engine import PluginContext, hookimpl
from rosa.engine.errors import PluginError
from rosa.plugins.vision.shared import open_shared
from rosa.plugins.vision.sources import SourceError, SourceSpec, parse_source
from rosa.plugins.vision.worker import FrameWorker

from .config import SCHEMA, analyser_mapping, merged, settings
from .panel import faces_panel
from .pipeline import FacePipeline, Settings, Snapshot


def analyser_config(c: dict[str, Any]) -> Any:
    """The face analyser's config (``AnalyserConfig``) from the merged plugin config; a
    setting it refuses is a PluginError naming it."""
    try:
        from .analyser import AnalyserConfig
    except ImportError as exc:
        raise PluginError(f"the face models are not installed ({exc}); run ./setup.sh, or see "
                          "the README for the packages a camera needs") from None
    return AnalyserConfig.from_mapping(analyser_mapping(c))


def load_analyser(config: Any) -> Any:
    """The face models for an ``AnalyserConfig`` (they load in a second or two)."""
    from .analyser import FaceAnalyser

    return FaceAnalyser(config)


def camera_settings(base: Settings, config: Any) -> Settings:
    """The pipeline's settings with the analyser's camera (its focal length or field of view)."""
    return replace(base, focal=config.focal_px, field_of_view=float(config.fov_deg))


class FacePlugin:
    def __init__(self) -> None:
        self.context: PluginContext = None  # type: ignore[assignment]  # set in rosa_configure
        self.c: dict[str, Any] = merged({})
        self.spec = SourceSpec("none")
        self.source: Any = None
        self.analyser: Any = None
        self.embedder: Any = None
        self.pipeline: FacePipeline | None = None
        self.worker: FrameWorker | None = None
        self.status = "not started"
        self.start = 0.0
        self.next_frame = 0                     # simulated clock: the next frame's index
        self.frame_times: deque[float] = deque(maxlen=64)
        self.expression: dict[str, Any] | None = None

    # -- declaration ----------------------------------------------------------------------
    @hookimpl
    def rosa_config_schema(self) -> dict[str, Any]:
        return SCHEMA

    @hookimpl
    def rosa_configure(self, config: dict[str, Any], context: PluginContext) -> None:
        self.context, self.c = context, merged(config)
        self.spec = parse_source(self.c["source"], context.path)
        self.settings = settings(self.c)
        try:        # a mistake in the models' settings is found while loading, where it can be
            self.models: Any = analyser_config(self.c)
        except PluginError as exc:
            if "not installed" not in str(exc):
                raise
            self.models = None                  # said when the plugin starts with a source

    @hookimpl
    def rosa_call_budget(self, simulated: bool) -> float | None:
        # on a simulated clock a tick analyses its frames inline, an embedding included
        return 60.0 if simulated else None

    @hookimpl
    def rosa_blackboard(self) -> dict[str, Any]:
        return {"user_expression": None}

    @hookimpl
    def rosa_reads(self) -> dict[str, bool]:
        # the registered faces (the users plugin), whose expression to show (who is signed in)
        return {"face_gallery": False, "user_profile": False}

    @hookimpl
    def rosa_trace_panels(self) -> dict[str, Any]:
        return {"faces": self._panel}

    @hookimpl
    def rosa_cli_commands(self) -> dict[str, Any]:
        from .cli import main
        return {"face": main}

    # -- run --------------------------------------------------------------------------------
    @hookimpl
    def rosa_start(self, context: PluginContext) -> None:
        self.context = context
        if self.spec.kind == "none":
            self.status = "no source"
            return
        if self.spec.live and (context.simulated or context.scripted):
            self.status = "not read in a scenario"
            context.log(f"face: {self.spec} is not read in a scenario (it scripts the faces); "
                        "give a video file or an image folder as source to analyse one")
            return
        try:
            self.source = open_shared(context.shared, self.spec, self.c["fps"], bool(self.c["loop"]))
            self.models = self.models or analyser_config(self.c)
            self.analyser = load_analyser(self.models)
        except Exception:
            self._halt()
            self.status = "failed to start"
            raise
        if not context.simulated:      # live: embeddings in a process, the loop never waits
            try:
                from .embedder import EmbedderProcess

                self.embedder = EmbedderProcess(self.models.embedder)
            except Exception:
                self._halt()
                self.status = "failed to start"
                raise
        self.pipeline = FacePipeline(self.analyser, camera_settings(self.settings, self.models),
                                     context.publish, self.embedder.embed if self.embedder else None)
        self.start = self.source.origin(context.clock.now())   # as other readers of it
        self.status = ""
        self._follow_gallery()
        if not context.simulated:
            self.worker = FrameWorker(self.source, self._analyse, context.clock.now,
                                      float(self.c["rate"]), self.start, "rosa-face-camera")
            self.worker.begin()

    def _analyse(self, frame: Any, t: float) -> Snapshot:
        assert self.pipeline is not None
        snapshot = self.pipeline.frame(frame, t)
        self.frame_times.append(t)
        return snapshot

    @hookimpl
    def rosa_tick(self, now: float) -> None:
        if self.pipeline is None:
            return
        self._follow_gallery()
        if self.worker is None:                 # simulated: the frames due, inline
            period = 1.0 / float(self.c["rate"])
            while self.start + self.next_frame * period <= now + 1e-9:
                offset = self.next_frame * period
                self._analyse(self.source.frame_at(offset), self.start + offset)
                self.next_frame += 1
        else:
            failure = self.worker.failure or (self.pipeline.identifier.failure
                                              if self.pipeline.identifier else None)
            if failure is not None:
                self._halt()
                if isinstance(failure, SourceError):
                    raise failure
                raise PluginError(f"face analysis stopped: {type(failure).__name__}: {failure}")
        self._follow_expression(now)

    def _follow_gallery(self) -> None:
        if self.pipeline is not None:
            self.pipeline.use_gallery(self.context.blackboard.get("face_gallery"))

    def _follow_expression(self, now: float) -> None:
        """``user_expression``: the signed-in person's expression, set when it changes."""
        assert self.pipeline is not None
        profile = self.context.blackboard.get("user_profile")
        user = profile.get("id") if isinstance(profile, dict) else None
        found = self.pipeline.expression_of(user) if isinstance(user, int) else None
        if found is None:
            if self.expression is not None:
                self.expression = None
                self.context.blackboard.set("user_expression", None)
            return
        label, score = found
        if self.expression is None or self.expression["label"] != label:
            self.expression = {"label": label, "score": round(score, 3), "since": now}
            self.context.blackboard.set("user_expression", self.expression)

    def _halt(self) -> None:
        if self.worker is not None:
            self.worker.stop()
            self.worker = None
        if self.pipeline is not None:
            self.pipeline.close()
            self.pipeline = None
        if self.source is not None:
            self.source.close()
            self.source = None
        if self.embedder is not None:
            self.embedder.close()
            self.embedder = None
        if self.analyser is not None:
            self.analyser.close()
            self.analyser = None

    @hookimpl
    def rosa_stop(self) -> None:
        self._halt()
        self.status = "stopped"

    # -- the view ---------------------------------------------------------------------------
    def _panel(self) -> Any:
        pipeline = self.pipeline
        snapshot = pipeline.latest if pipeline is not None else None
        times = list(self.frame_times)
        fps = (len(times) - 1) / (times[-1] - times[0]) if len(times) > 1 and times[-1] > times[0] else 0.0
        status = self.status if pipeline is None else ""
        if snapshot is not None and not math.isfinite(snapshot.t):
            snapshot = None
        return faces_panel(str(self.spec), status, snapshot, fps)

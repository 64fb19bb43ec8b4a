"""``SpeechPlugin``: the speech module (paper 5.7) as an engine plugin.

Config (every key optional; defaults in :mod:`.config`)::

    plugins:
      - use: speech
        config:
          source: microphone            # or wav: only audio injected on `audio_file`
          wav_dir: ../tests/fixtures/speech   # where relative `audio_file` paths start
          letters: auto                 # the letters of the cubes in the scene
          wake: {phrase: hey rosa, detector: grammar, listen: 6}
          vad: {engine: silero, hangover: 0.09, silence: 0.5, max_length: 10}
          stt: {model: domain}          # pocketsphinx's LM: domain | grammar | general
          # stt: {engine: whisper, model_dir: models/whisper-tiny.en}   # optional, see recognition/whisper.py
          tts: {voice: en-us, rate: 175, pitch: 50, output: device}
          voices: ~/.local/share/rosa/voices   # each user's voice adaptation (the default)
          adapt: {online: true, every: 5, min_confidence: 0.0}

On a simulated clock (scenarios, tests) the audio is processed in ``rosa_tick``, frame by frame
as the clock passes, so every run is the same; on the wall clock a worker thread does it and
publishes through the bus, so decoding never delays the engine loop.

Publishes ``wake_word`` (Utterance), ``utterance`` (partial, then final) and ``intent``;
speaks every ``say``.  Scenarios inject audio on ``audio_file`` (AudioFile) and text on
``speech_text`` (SpeechText).  Actions: ``speech_listen: {seconds}`` opens the microphone
without the wake word (after a question), ``speech_sleep`` closes it.  The blackboard key
``speech_state`` is asleep, listening or speaking.  An Intent's confidence is the chance
that its intent and entities are right, from the understanding's probability, the
recogniser's word posteriors and whether its next best guesses say the same
(:mod:`.understanding.confidence`); a command that names no cube
on the table (a letter no cube carries, by ``letters: auto``; a digit; a thing that is not a
cube) is published as ``unknown``, its reason logged (:mod:`.understanding.refuse`).

Voice enrolment (WS2): ``speech_read: {text, user_id}`` listens for a sentence read aloud
by that user and publishes ``voice_reading``; ``speech_adapt: {user_id}`` learns the user's
voice from the sentences read, writes it to ``voices`` and publishes ``voice_adapted``; the
condition ``voice_prompt(i)`` gives the ``i``-th sentence to read.

The plugin follows the blackboard key ``user_profile`` (the users plugin fills it at sign-in):
while a person is signed in whose voice adaptation is in ``voices`` (``rosa-engine speech
enrol``, WS2's registration, :mod:`.adaptation.adapt`), their speech is recognised with it.
With ``adapt: {online: true}`` (the default) their voice is also learnt further from the commands
understood with at least ``min_confidence``, anew every ``every`` commands, off the loop.

Voices are personal data: ``voices`` and its files are owner-only (a folder found readable by
others is tightened at start, and logged), and the plugin names a person's files through
``rosa_user_files`` so that ``rosa-engine users forget`` removes them.
"""

from __future__ import annotations

import functools
import threading
from pathlib import Path
from typing import Any

from rosa.engine import PluginContext, Subscriber, hookimpl
from rosa.engine.actions import ActionSpec
from rosa.engine.contracts import IntentSpec
from rosa.engine.errors import ConfigError
from rosa.engine.messages import Say, Utterance

from .adaptation.voices import default_folder, learn, learn_on, protect, user_files, voice_file
from .config import SCHEMA, check, merged
from .domain import DEFAULT_DOMAIN, LETTERS, load_domain
from .errors import SpeechError
from .listening.audio import Microphone, WavPlayer, read_wav
from .messages import AudioFile, SpeechText, VoiceAdapted, VoiceReading
from .pipeline import SpeechPipeline, assemble
from .recognition.whisper import WhisperMissing
from .tts import MicGate, Speaker
from .understanding import train as nlu_train


class SpeechPlugin:
    def __init__(self) -> None:
        self.context: PluginContext = None  # type: ignore[assignment]  # set in rosa_configure
        self.config: dict[str, Any] = {}
        self.c: dict[str, dict[str, Any]] = {}
        self.domain: Any = None
        self.nlu: Any = None
        self.pipeline: SpeechPipeline | None = None
        self.player = WavPlayer()
        self.mic: Microphone | None = None
        self.speaker: Speaker | None = None
        self.gate = MicGate()
        self.state = ""
        self.lock = threading.Lock()
        self.worker: threading.Thread | None = None
        self.stopping = threading.Event()
        self.voices = default_folder()
        self.user: Any = None             # whose voice the recogniser is set for
        self.enrolment: Any = None        # (user id, Enrolment): the readings of the person enrolling
        self.prompts: list[str] = []
        self.learning: Any = None         # (user id, Learner): commands not yet learnt from
        self.busy = threading.Event()     # the signed-in person's voice is being learnt anew
        self.relearnt = threading.Event() # ... and was: load it again
        self.learning_lock = threading.Lock()   # one voice learnt at a time

    # -- declaration --------------------------------------------------------------------
    @hookimpl
    def rosa_call_budget(self, simulated: bool) -> float | None:
        # On a simulated clock the pipeline decodes and learns voices inside rosa_tick, which
        # can take tens of seconds on a slow machine; live it only hands frames to a thread.
        return 300.0 if simulated else None

    @hookimpl
    def rosa_config_schema(self) -> dict[str, Any]:
        return SCHEMA

    @hookimpl
    def rosa_configure(self, config: dict[str, Any], context: PluginContext) -> None:
        self.context, self.config, self.c = context, config, merged(config)
        check(self.c)
        path = context.path(config["domain"]) if "domain" in config else DEFAULT_DOMAIN
        try:
            self.domain = load_domain(path)
        except ConfigError as exc:
            raise SpeechError(f"config.domain: {exc}") from None
        model = context.path(config["nlu_model"]) if "nlu_model" in config else None
        self.nlu = nlu_train.load(self.domain, model, **self.c["nlu"])
        if "voices" in config:
            self.voices = context.path(config["voices"])

    @hookimpl
    def rosa_cli_commands(self) -> dict[str, Any]:
        from .cli import main
        return {"speech": main}

    @hookimpl
    def rosa_user_files(self, user_id: int) -> list[Path]:
        return user_files(self.voices, user_id)

    @hookimpl
    def rosa_topics(self) -> dict[str, type]:
        return {"audio_file": AudioFile, "speech_text": SpeechText, "voice_reading": VoiceReading,
                "voice_adapted": VoiceAdapted}

    @hookimpl
    def rosa_conditions(self) -> dict[str, Any]:
        return {"voice_prompt": self._prompt}

    @hookimpl
    def rosa_blackboard(self) -> dict[str, Any]:
        return {"speech_state": "asleep"}

    @hookimpl
    def rosa_intents(self) -> dict[str, IntentSpec]:
        # what the NLU can say: its domain's intents ("unknown" included, it says that too)
        return {name: IntentSpec.of(spec.operation)
                for name, spec in self.domain.intents.items()}

    @hookimpl
    def rosa_reads(self) -> dict[str, bool]:
        # the cubes' letters (letters: auto; else all of A-Z), the signed-in person's voice
        return {"scene": False, "user_profile": False}

    @hookimpl
    def rosa_actions(self) -> dict[str, ActionSpec]:
        return {
            "speech_listen": ActionSpec(
                self._listen, {"type": "object", "additionalProperties": False,
                               "properties": {"seconds": {"type": "number", "minimum": 0}}},
                primary="seconds", description="listen for a command without the wake word"),
            "speech_sleep": ActionSpec(self._sleep, {"type": "object", "additionalProperties": False},
                                       description="stop listening until the wake word"),
            "speech_read": ActionSpec(
                self._read, {"type": "object", "additionalProperties": False,
                             "required": ["text", "user_id"],
                             "properties": {"text": {"type": "string", "minLength": 1},
                                            "user_id": {"type": "integer", "minimum": 0},
                                            "seconds": {"type": "number", "minimum": 0}}},
                description="listen for this sentence read aloud by this user (voice enrolment); "
                            "publishes voice_reading"),
            "speech_adapt": ActionSpec(
                self._adapt, {"type": "object", "additionalProperties": False, "required": ["user_id"],
                              "properties": {"user_id": {"type": "integer", "minimum": 0}}},
                primary="user_id", description="learn this user's voice from the sentences read; "
                                               "publishes voice_adapted"),
        }

    # -- run ----------------------------------------------------------------------------
    @hookimpl
    def rosa_start(self, context: PluginContext) -> None:
        self.context = context
        c = self.c
        sim = context.simulated
        try:
            for loose in protect(self.voices):
                context.log(f"speech: {loose} was readable by others; made it owner-only")
        except OSError as exc:       # another account's folder: say so, hearing still works
            context.log(f"speech: cannot make the voices in {self.voices} owner-only: {exc}")
        if c["tts"]["enabled"]:
            t = c["tts"]
            output = t["output"] if t["output"] in ("device", "none") else str(context.path(t["output"]))
            try:
                self.speaker = Speaker(t["voice"], t["rate"], t["pitch"], t["word_gap"], t["tail"],
                                       output, sync=sim, clock=context.clock.now, log=context.log)
                self.gate = self.speaker.gate
            except SpeechError as exc:
                if "no voice" in str(exc):
                    raise
                context.log(f"{exc}; the robot stays silent")   # hearing still works
        cache = context.path(self.config["cache"]) if "cache" in self.config else None
        self.pipeline = self._assemble(cache)
        self.pipeline.refused = lambda text, why: context.log(f"speech: not a command: '{text}': {why}")
        if self.config.get("source", "wav") == "microphone" and context.scripted:
            context.log("speech: the microphone is not opened in a scenario (it scripts what is "
                        "heard)")
        elif self.config.get("source", "wav") == "microphone":
            self.mic = Microphone(context.clock.now, self.config.get("device"))
            self.mic.start()
        if not sim:
            self.stopping.clear()
            self.worker = threading.Thread(target=self._work, name="rosa-speech", daemon=True)
            self.worker.start()

    def _assemble(self, cache: Path | None) -> SpeechPipeline:
        """The pipeline of the config; if Whisper was asked for and its package or model folder
        is missing, one sentence says so and pocketsphinx recognises instead."""
        c, stt = self.c, self.c["stt"]
        if stt["engine"] == "whisper" and stt["model_dir"]:
            c = {**c, "stt": {**stt, "model_dir": str(self.context.path(stt["model_dir"]))}}
        try:
            return assemble(c, self.nlu, self._letters(), self.gate, self.context.publish, cache)
        except WhisperMissing as exc:
            self._survive(SpeechError(f"speech: {exc}; recognising with pocketsphinx instead"))
            c = {**c, "stt": {**c["stt"], "engine": "pocketsphinx"}}
            return assemble(c, self.nlu, self._letters(), self.gate, self.context.publish, cache)

    def _work(self) -> None:
        """Live: hear what has arrived, every 10 ms, off the engine loop."""
        while not self.stopping.wait(0.01):
            try:
                self._hear(self.context.clock.now())
            except Exception as exc:      # a bug must not kill the thread silently
                self.context.log(f"speech: {type(exc).__name__}: {exc}")

    def _hear(self, now: float) -> None:
        with self.lock:
            frames = self.player.due(now)
            if self.mic is not None:
                frames = sorted(frames + self.mic.due(now), key=lambda f: f.t)
            self.pipeline.process(frames)
            self.pipeline.tick(now)

    def _wav(self, name: str) -> Path:
        path = Path(name).expanduser()
        if path.is_absolute():
            return path
        if "wav_dir" in self.config:
            return self.context.path(self.config["wav_dir"]) / path
        return self.context.path(name)

    def _letters(self) -> list[str]:
        letters = self.config.get("letters", "auto")
        if letters != "auto":
            return sorted(set(letters))
        scene = self.context.blackboard.get("scene") or ()
        found = sorted({c.letter for c in scene if getattr(c, "letter", None)})
        return found or LETTERS

    @hookimpl
    def rosa_subscriptions(self) -> dict[str, Subscriber]:
        return {"audio_file": self.on_audio_file, "speech_text": self.on_speech_text,
                "say": self.on_say}

    def on_audio_file(self, message: AudioFile) -> None:
        """A recording played into the microphone (a scenario's ``audio_file``)."""
        try:
            samples = read_wav(self._wav(message.path))
        except SpeechError as exc:
            self._survive(exc)
            return
        with self.lock:
            self.player.add(samples, self.context.clock.now())

    def on_speech_text(self, message: SpeechText) -> None:
        """Text standing in for what was heard: understood as if decoded."""
        if self.pipeline is None:
            return
        now = self.context.clock.now()
        self.context.publish("utterance", Utterance(text=message.text, confidence=message.confidence,
                                                    start=now, end=now))
        try:
            self.pipeline.understood(message.text, message.confidence, now)
        except SpeechError as exc:
            self._survive(exc)

    def on_say(self, message: Say) -> None:
        if self.speaker is None:
            return
        try:
            self.speaker.say(message, self.context.clock.now())
        except SpeechError as exc:
            self._survive(exc)

    def _survive(self, exc: SpeechError) -> None:
        """A user's mistake or a device that failed once: said, and the plugin goes on."""
        self.context.log(str(exc))
        self.context.error(str(exc))

    @hookimpl
    def rosa_tick(self, now: float) -> None:
        if self.pipeline is None:
            return
        self._follow_user()
        if self.worker is None:
            self._hear(now)
        state = "speaking" if self.gate.is_closed(now) else self.pipeline.state
        if state != self.state:
            self.state = state
            self.context.blackboard.set("speech_state", state)

    def _follow_user(self) -> None:
        """Recognise the signed-in person with their voice adaptation, if they have one, and
        learn it further from the commands they give (``adapt.online``)."""
        profile = self.context.blackboard.get("user_profile")
        user = profile.get("id") if isinstance(profile, dict) else None
        reload = self.relearnt.is_set()
        if user == self.user and not reload:
            return
        self.relearnt.clear()
        self.user = user
        path = voice_file(self.voices, user) if user is not None else None
        if path is not None and not path.is_file():
            path = None
        if path is not None:
            from .adaptation.adapt import Voice
            try:
                Voice.read(path)
            except SpeechError as exc:
                self.context.log(f"{exc}; recognising without it")
                path = None
        with self.lock:
            self.pipeline.use_voice(path, reload=reload)
            online = self.c["adapt"]["online"] and self.pipeline.stt.adapts   # Whisper is never adapted
            self.pipeline.on_command = self._heard_command if user is not None and online else None
            if self.learning is not None and self.learning[0] != user:
                self.learning = None
        if path is not None and not reload:
            self.context.log(f"speech: recognising user {user} with their adapted voice")

    def _heard_command(self, samples: Any, words: str, confidence: float) -> None:
        """A command understood from the signed-in person (on the thread that hears): keep it
        to learn their voice from, and learn it anew every ``adapt.every`` commands."""
        if self.user is None:
            return
        if self.learning is None:
            from .adaptation.adapt import Enrolment, Learner
            a = self.c["adapt"]
            commands = Enrolment(self.pipeline.vocab, dither=self.c["stt"]["dither"])
            self.learning = (self.user, Learner(commands, a["every"], a["min_confidence"]))
        user, learner = self.learning
        if learner.heard(samples, words, confidence) and not self.busy.is_set():
            self.busy.set()
            self._off_loop(self._learn_online, user, learner)

    def _off_loop(self, work: Any, *args: Any) -> None:
        """Learning takes about a second a sentence: a thread does it, live."""
        if self.context.simulated:
            work(*args)
        else:
            threading.Thread(target=work, args=args, name="rosa-voice", daemon=True).start()

    def _learn_online(self, user_id: int, learner: Any) -> None:
        """Learn the voice anew from what it was learnt from so far (read now, since another
        workstation or ``speech enrol`` may have added to it) and the commands since."""
        from .adaptation.adapt import Enrolment
        try:
            new = list(learner.enrolment.sentences)
            everything = Enrolment(self.pipeline.vocab, learner.enrolment.model)
            try:
                learn_on(everything, self.voices, user_id)
            except SpeechError as exc:
                self.context.log(f"{exc}; learning the voice from the commands alone")
            everything.sentences += new
            if self._learn(everything, user_id):
                del learner.enrolment.sentences[:len(new)]    # kept in the file now
        finally:
            self.busy.clear()

    @hookimpl
    def rosa_stop(self) -> None:
        if self.worker is not None:
            self.stopping.set()
            self.worker.join(timeout=5)
            self.worker = None
        if self.mic is not None:
            self.mic.stop()
            self.mic = None
        if self.speaker is not None:
            self.speaker.stop()

    # -- actions ------------------------------------------------------------------------
    def _listen(self, ctx: Any, seconds: float | None = None) -> None:
        if self.pipeline is not None:
            with self.lock:
                self.pipeline.listen(ctx.now, seconds)

    def _sleep(self, ctx: Any) -> None:
        if self.pipeline is not None:
            with self.lock:
                self.pipeline.sleep()

    # -- voice enrolment ------------------------------------------------------------------
    def _prompt(self, i: Any) -> str:
        """The ``i``-th sentence for a person to read aloud (cycling through 40)."""
        if not self.prompts:
            from .adaptation.adapt import prompts
            self.prompts = prompts(self.domain, 40, letters=self._letters())
        return self.prompts[int(i) % len(self.prompts)]

    def _read(self, ctx: Any, text: str, user_id: int, seconds: float = 15.0) -> None:
        if self.pipeline is None:
            return
        if self.enrolment is None or self.enrolment[0] != user_id:    # a new person's readings
            from .adaptation.adapt import Enrolment
            self.enrolment = (user_id, Enrolment(self.pipeline.vocab, dither=self.c["stt"]["dither"]))
        with self.lock:
            self.pipeline.read_aloud(text, ctx.now, seconds, functools.partial(self._heard_reading,
                                                                               self.enrolment[1]))

    def _heard_reading(self, e: Any, text: str, samples: Any, words: str) -> None:
        """A reading for enrolment ``e`` arrived (on the thread that hears): align it, say
        how it went."""
        try:
            accepted = e.add(samples, text)
        except SpeechError as exc:       # the sentence has words the recogniser does not know
            self.context.log(str(exc))
            accepted = False
        self.context.publish("voice_reading", VoiceReading(
            text=text, heard=words, accepted=accepted, sentences=len(e.sentences), seconds=e.frames / 100))

    def _adapt(self, ctx: Any, user_id: int) -> None:
        readings, self.enrolment = self.enrolment, None
        if self.pipeline is not None:
            with self.lock:
                self.pipeline.reading = None   # a reading still to come counts for nobody
        enrolment = readings[1] if readings is not None and readings[0] == user_id else None
        if enrolment is None:
            ctx.log(f"speech_adapt: nothing was read for user {user_id}")
            self.context.publish("voice_adapted", VoiceAdapted(user_id=user_id, error="nothing was read"))
            return
        self._off_loop(self._learn_readings, enrolment, user_id)

    def _learn_readings(self, enrolment: Any, user_id: int) -> None:
        try:                               # read before, at this or another workstation
            learn_on(enrolment, self.voices, user_id)
        except SpeechError as exc:
            self.context.log(f"{exc}; learning the voice from these readings alone")
        self._learn(enrolment, user_id)

    def _learn(self, enrolment: Any, user_id: int) -> bool:
        """Learn a voice, save it and what it was learnt from, and say so."""
        try:
            with self.learning_lock:
                voice, path = learn(enrolment, self.voices, user_id)
        except (SpeechError, OSError) as exc:
            self.context.log(f"speech: no voice adaptation for user {user_id}: {exc}")
            self.context.publish("voice_adapted", VoiceAdapted(user_id=user_id, error=str(exc)))
            return False
        self.context.log(f"speech: learnt the voice of user {user_id} from {voice.sentences} sentences, "
                         f"written to {path}")
        if user_id == self.user:
            self.relearnt.set()            # the next tick loads it
        self.context.publish("voice_adapted", VoiceAdapted(user_id=user_id, sentences=voice.sentences,
                                                           seconds=voice.frames / 100))
        return True

"""Text-to-speech with espeak-ng (5.7.5), and the gate that keeps the microphone deaf meanwhile.

A ``Say`` is synthesised to samples (``espeak-ng --stdout``) with its voice, rate (a factor of
``tts.rate`` words per minute), pitch (a factor of ``tts.pitch``) and pause; the paper's
punctuation silence is ``tts.word_gap``.  The samples are played on the sound device, written
to a folder, or dropped (``tts.output``).  From the moment a Say arrives until its audio has
played plus ``tts.tail``, :class:`MicGate` is closed and the microphone hears silence, so the
robot never hears itself.  Live, synthesis and playback run on a worker thread (the loop never
waits); on a simulated clock they happen at once, so a scenario gives the same gate every run.
"""

from __future__ import annotations

import io
import queue
import shutil
import subprocess
import threading
import wave
from collections.abc import Callable
from pathlib import Path

import numpy as np
from rosa.engine.messages import Say

from .errors import SpeechError

ESPEAK_RATE = 22_050


class MicGate:
    """Times during which the microphone is muted; safe to set from the speaking thread."""

    def __init__(self) -> None:
        self._spans: list[tuple[float, float]] = []
        self._lock = threading.Lock()

    def close(self, start: float, end: float, replacing: float | None = None) -> None:
        """Mute from ``start`` to ``end``; ``replacing``: the start of a guess this corrects."""
        with self._lock:
            self._spans = [s for s in self._spans if s[1] >= start - 60 and s[0] != replacing]
            self._spans.append((start, end))

    def is_closed(self, t: float) -> bool:
        with self._lock:
            return any(a <= t < b for a, b in self._spans)

    @property
    def until(self) -> float:
        with self._lock:
            return max((b for _, b in self._spans), default=0.0)


def espeak_voices() -> set[str]:
    """Voice names espeak-ng knows: languages, voice names, files and variants."""
    names: set[str] = set()
    for arg in ("--voices", "--voices=variant"):
        out = subprocess.run(["espeak-ng", arg], capture_output=True, text=True).stdout
        for line in out.splitlines()[1:]:
            parts = line.split()
            if len(parts) >= 5:
                names |= {parts[1], parts[3], parts[4], parts[4].split("/")[-1]}
    return {n.lower() for n in names}


def check_voice(voice: str, known: set[str], where: str) -> None:
    base, _, variant = voice.partition("+")
    if base.lower() not in known or (variant and variant.lower() not in known):
        raise SpeechError(f"{where}: espeak-ng has no voice {voice!r}; list them with "
                          f"espeak-ng --voices (e.g. en-us, en-gb, en-us+f3)")


class Speaker:
    def __init__(self, voice: str = "en-us", rate: float = 175, pitch: float = 50, word_gap: int = 0,
                 tail: float = 0.3, output: str = "device", sync: bool = False,
                 clock: Callable[[], float] = lambda: 0.0, log: Callable[[str], None] = print) -> None:
        if shutil.which("espeak-ng") is None:
            raise SpeechError("text-to-speech needs espeak-ng: apt-get install espeak-ng")
        self.known = espeak_voices()
        check_voice(voice, self.known, "config.tts.voice")
        self.voice, self.rate, self.pitch, self.word_gap = voice, rate, pitch, word_gap
        self.tail, self.output, self.sync = tail, output, sync
        self.clock, self.log = clock, log
        self.gate = MicGate()
        self.spoken: list[tuple[float, str, np.ndarray]] = []   # (start, text, samples) when output is "none"
        self._queue: queue.Queue[tuple[Say, float] | None] = queue.Queue()
        self._thread: threading.Thread | None = None
        self._count = 0

    def synthesise(self, say: Say) -> np.ndarray:
        """The Say's audio at 22.05 kHz; an unknown voice is a SpeechError."""
        voice = say.voice or self.voice
        check_voice(voice, self.known, f"say {say.text!r}")
        cmd = ["espeak-ng", "--stdout", "-v", voice, "-s", str(int(round(self.rate * say.rate))),
               "-p", str(int(min(99, round(self.pitch * say.pitch)))), "-g", str(self.word_gap), say.text]
        done = subprocess.run(cmd, capture_output=True)
        if done.returncode != 0:
            raise SpeechError(f"espeak-ng failed on {say.text!r}: {done.stderr.decode().strip()}")
        with wave.open(io.BytesIO(done.stdout)) as w:
            x = np.frombuffer(w.readframes(w.getnframes()), np.int16)
        pause = np.zeros(int(say.pause * ESPEAK_RATE), np.int16)
        return np.concatenate([pause, x])

    def say(self, say: Say, now: float) -> None:
        """Speak without blocking the loop; the gate closes from ``now``."""
        guess = now + say.pause + 0.5 + 0.4 * len(say.text.split())   # until the audio is known
        self.gate.close(now, guess + self.tail)
        if self.sync:
            self._speak(say, now, now)
            return
        if self._thread is None:
            self._thread = threading.Thread(target=self._work, name="rosa-tts", daemon=True)
            self._thread.start()
        self._queue.put((say, now))

    def _work(self) -> None:
        while (item := self._queue.get()) is not None:
            try:
                self._speak(item[0], max(item[1], self.clock()), item[1])
            except SpeechError as exc:
                self.log(str(exc))

    def _speak(self, say: Say, start: float, guessed: float | None = None) -> None:
        x = self.synthesise(say)
        duration = len(x) / ESPEAK_RATE
        self.gate.close(start, start + duration + self.tail, replacing=start if guessed is None else guessed)
        self._count += 1
        if self.output == "none":
            self.spoken.append((start, say.text, x))
            del self.spoken[:-20]
        elif self.output == "device":
            self._play(x)
        else:
            folder = Path(self.output)
            folder.mkdir(parents=True, exist_ok=True)
            with wave.open(str(folder / f"say-{self._count:04d}.wav"), "wb") as w:
                w.setnchannels(1)
                w.setsampwidth(2)
                w.setframerate(ESPEAK_RATE)
                w.writeframes(x.tobytes())

    def _play(self, x: np.ndarray) -> None:
        try:
            import sounddevice as sd
            sd.play(x, ESPEAK_RATE, blocking=not self.sync)
        except Exception as exc:
            self.output = "none"
            self.log(f"speech output: cannot play on the sound device ({exc}); "
                     f"the robot is silent from now on (tts.output: none)")

    def stop(self) -> None:
        if self._thread is not None:
            self._queue.put(None)
            self._thread.join(timeout=5)
            self._thread = None

"""Audio in: WAV files and the microphone, as 16 kHz mono int16 frames of 30 ms.

Frames carry the workstation-clock time of their first sample.  A WAV file injected in a
scenario is played from the time it arrives, frame by frame as the clock passes, so a run on
a simulated clock is the same every time; the microphone is read by a PortAudio thread that
hands frames to the engine loop through a queue, so audio never blocks the loop.
"""

from __future__ import annotations

import threading
import wave
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import SpeechError

RATE = 16_000
FRAME = 480                       # 30 ms: a frame size both VADs accept
FRAME_S = FRAME / RATE


@dataclass(frozen=True)
class Frame:
    t: float                      # workstation-clock time of the first sample
    samples: np.ndarray           # int16, FRAME long


def resample(x: np.ndarray, rate: int) -> np.ndarray:
    """``x`` (float) from ``rate`` to 16 kHz through the spectrum (band-limited)."""
    if rate == RATE:
        return x
    n = int(round(len(x) * RATE / rate))
    spec = np.fft.rfft(x)
    keep = min(len(spec), n // 2 + 1)
    out = np.fft.irfft(spec[:keep], n) * (n / len(x))
    return out


def read_wav(path: str | Path) -> np.ndarray:
    """A WAV file as 16 kHz mono int16; a SpeechError names the file and the problem."""
    path = Path(path)
    if not path.is_file():
        raise SpeechError(f"{path}: audio file not found")
    try:
        with wave.open(str(path)) as w:
            rate, channels, width = w.getframerate(), w.getnchannels(), w.getsampwidth()
            raw = w.readframes(w.getnframes())
    except (wave.Error, EOFError, OSError) as exc:
        raise SpeechError(f"{path}: not a readable PCM WAV file ({exc})") from None
    if width not in (1, 2, 4):
        raise SpeechError(f"{path}: {8 * width}-bit samples are not supported; use 16-bit PCM")
    dtype = {1: np.uint8, 2: np.int16, 4: np.int32}[width]
    x = np.frombuffer(raw[: len(raw) // (width * channels) * width * channels], dtype).astype(np.float64)
    if width == 1:
        x = (x - 128) * 256
    elif width == 4:
        x /= 65536
    x = x.reshape(-1, channels).mean(axis=1)
    x = resample(x, rate)
    return np.clip(np.round(x), -32768, 32767).astype(np.int16)


def frames_of(samples: np.ndarray, t0: float) -> list[Frame]:
    """Cut samples into whole frames (the last one padded with silence)."""
    pad = (-len(samples)) % FRAME
    x = np.concatenate([samples, np.zeros(pad, np.int16)]) if pad else samples
    return [Frame(t0 + k * FRAME_S, x[k * FRAME:(k + 1) * FRAME]) for k in range(len(x) // FRAME)]


class WavPlayer:
    """Injected audio played on the workstation clock: files queue up and follow each other."""

    def __init__(self, tail: float = 1.0) -> None:
        self.tail = tail                       # silence after each file, so speech can end
        self.pending: deque[Frame] = deque()
        self.end = 0.0

    def add(self, samples: np.ndarray, now: float) -> float:
        """Queue samples to start at ``now`` or when the previous file ends; returns the start."""
        start = max(now, self.end)
        silence = np.zeros(int(self.tail * RATE), np.int16)
        frames = frames_of(np.concatenate([samples, silence]), start)
        self.pending.extend(frames)
        self.end = start + len(frames) * FRAME_S
        return start

    def due(self, now: float) -> list[Frame]:
        """The frames that have been fully heard by ``now``."""
        out = []
        while self.pending and self.pending[0].t + FRAME_S <= now + 1e-9:
            out.append(self.pending.popleft())
        return out


class Microphone:
    """The default (or a named) input device through ``sounddevice``, read on its own thread."""

    def __init__(self, clock: Callable[[], float], device: str | int | None = None) -> None:
        self.clock = clock
        self.device = device
        self.queue: deque[Frame] = deque(maxlen=2000)   # a minute; the oldest go first
        self.stream = None
        self._lock = threading.Lock()
        self._t: float | None = None
        self._rest = np.zeros(0, np.int16)

    def start(self) -> None:
        try:
            import sounddevice as sd
        except (ImportError, OSError) as exc:
            raise SpeechError(f"the microphone needs the Python package 'sounddevice' and the "
                              f"PortAudio library ({exc}): pip install 'rosa-engine[speech]' "
                              f"and apt-get install libportaudio2") from None
        try:
            self.stream = sd.InputStream(samplerate=RATE, channels=1, dtype="int16",
                                         blocksize=FRAME, device=self.device, callback=self._callback)
            self.stream.start()
        except Exception as exc:
            name = "the default input device" if self.device is None else f"input device {self.device!r}"
            raise SpeechError(f"cannot open {name} for recording: {exc}; list the devices with "
                              f"python -m sounddevice") from None

    def _callback(self, data, frames, time_info, status) -> None:
        with self._lock:
            if self._t is None:
                self._t = self.clock() - frames / RATE
            self._rest = np.concatenate([self._rest, data[:, 0]])   # PortAudio may send any size
            while len(self._rest) >= FRAME:
                self.queue.append(Frame(self._t, self._rest[:FRAME].copy()))
                self._rest = self._rest[FRAME:]
                self._t += FRAME_S

    def due(self, now: float) -> list[Frame]:
        with self._lock:
            out = list(self.queue)
            self.queue.clear()
        return out

    def stop(self) -> None:
        if self.stream is not None:
            self.stream.stop()
            self.stream.close()
            self.stream = None

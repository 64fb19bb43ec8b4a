"""Spoken test audio made with espeak-ng: for the tests, the benchmark and `speech say --wav`.

:func:`speak` gives 16 kHz int16 samples of a sentence in a voice and at a rate; :func:`mix`
adds pink noise at a signal-to-noise ratio measured over the voiced part, or another
background such as :func:`babble` (several people talking at once); :func:`write_wav`
saves samples.  :func:`speech_end` finds where the voice stops (for latency).
"""

from __future__ import annotations

import io
import subprocess
import wave
from pathlib import Path

import numpy as np

from .audio import RATE, resample
from .errors import SpeechError


def speak(text: str, voice: str = "en-us", rate: int = 175, pitch: int = 50) -> np.ndarray:
    try:
        done = subprocess.run(["espeak-ng", "--stdout", "-v", voice, "-s", str(rate), "-p", str(pitch), text],
                              capture_output=True, timeout=60)
    except FileNotFoundError:
        raise SpeechError("espeak-ng is not installed: apt-get install espeak-ng") from None
    if done.returncode != 0:
        raise SpeechError(f"espeak-ng could not speak {text!r} in voice {voice!r}: "
                          f"{done.stderr.decode().strip()}")
    with wave.open(io.BytesIO(done.stdout)) as w:
        rate_in = w.getframerate()
        x = np.frombuffer(w.readframes(w.getnframes()), np.int16).astype(np.float64)
    y = resample(x, rate_in) * 0.7            # headroom: espeak peaks at full scale
    return np.clip(np.round(y), -32768, 32767).astype(np.int16)


def silence(seconds: float) -> np.ndarray:
    return np.zeros(int(seconds * RATE), np.int16)


def pink_noise(n: int, rng: np.random.Generator) -> np.ndarray:
    spec = np.fft.rfft(rng.normal(size=n))
    f = np.arange(len(spec))
    spec[1:] /= np.sqrt(f[1:])
    spec[0] = 0
    x = np.fft.irfft(spec, n)
    return x / (np.std(x) + 1e-12)


_TALK = ["the quick brown fox jumps over the lazy dog and runs away into the woods",
         "we will meet at the station tomorrow morning before the train leaves for london",
         "she sells sea shells by the sea shore while the children play in the sand",
         "please remember to bring your notes and the report to the meeting on friday"]


def babble(seconds: float, talkers: int = 4) -> np.ndarray:
    """``talkers`` espeak-ng voices reading at once, each at the same power, as people talking
    behind the user (unit power, ``seconds`` long)."""
    voices = ["en-us+m1", "en-gb+f2", "en-us+m4", "en-gb-x-rp+f1", "en-us+m7", "en-029+f3"]
    n = int(seconds * RATE)
    out = np.zeros(n)
    for k in range(talkers):
        track = np.concatenate([speak(_TALK[(k + j) % len(_TALK)], voices[k % len(voices)], 160 + 10 * k)
                                for j in range(len(_TALK))]).astype(np.float64)
        track = np.roll(np.resize(track, n), k * n // talkers)
        out += track / (np.sqrt(np.mean(track ** 2)) + 1e-12)
    return out / np.sqrt(np.mean(out ** 2))


def mix(x: np.ndarray, snr_db: float | None, seed: int = 0, noise: np.ndarray | None = None) -> np.ndarray:
    """``x`` with pink noise, or ``noise`` (unit power, as long as ``x`` at least), ``snr_db``
    below its voiced power (None: unchanged)."""
    if snr_db is None:
        return x
    v = x.astype(np.float64)
    voiced = v[np.abs(v) > 0.02 * (np.abs(v).max() + 1)]
    power = np.mean(voiced ** 2) if len(voiced) else 1.0
    n = pink_noise(len(v), np.random.default_rng(seed)) if noise is None else noise[: len(v)]
    return np.clip(np.round(v + n * np.sqrt(power / 10 ** (snr_db / 10))), -32768, 32767).astype(np.int16)


def speech_end(x: np.ndarray) -> float:
    """Seconds from the start of ``x`` to the end of its last voiced 10 ms (clean audio)."""
    hop = RATE // 100
    n = len(x) // hop
    energy = np.abs(x[: n * hop].astype(np.float64)).reshape(n, hop).mean(axis=1)
    voiced = np.nonzero(energy > 0.02 * (energy.max() + 1e-9))[0]
    return float((voiced[-1] + 1) * hop / RATE) if len(voiced) else 0.0


def write_wav(path: str | Path, x: np.ndarray, rate: int = RATE) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with wave.open(str(path), "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(rate)
        w.writeframes(x.astype(np.int16).tobytes())
    return path

"""Stationary-noise suppression in front of the recogniser (``stt.denoise``).

A streaming spectral gain (a Wiener-like rule with a floor) on 60 ms windows overlapping by
half.  The noise spectrum is the minimum of the smoothed spectrum over the last 1.5 s (minimum
statistics), so a fan, a hum or the room's rumble is taken out before the VAD and the
recogniser hear it, while clean speech passes unchanged.  It delays the audio by one frame:
the overlap-add needs the next window.  The VAD need not wait for it: ``heard`` is the newest
frame cleaned at once with the same gain (the window's bins at the frame's own frequencies),
so the endpointer hears the voice stop 30 ms sooner.
"""

from __future__ import annotations

import numpy as np

from .audio import FRAME, RATE, Frame


class Denoiser:
    HISTORY = 50            # frames of smoothed spectra the minimum is taken over (1.5 s)
    BIAS = 1.5              # the minimum of a noisy spectrum lies below its mean

    def __init__(self, strength: float = 1.0, floor: float = 0.1) -> None:
        self.strength, self.floor = strength, floor
        self.window = np.sqrt(np.hanning(2 * FRAME + 1)[:-1])   # sqrt-Hann: perfect reconstruction
        self.previous = np.zeros(FRAME)
        self.tail = np.zeros(FRAME)
        self.smooth: np.ndarray | None = None
        self.history: np.ndarray | None = None
        self.k = 0
        self.pending: Frame | None = None
        self.heard = np.zeros(FRAME, np.int16)   # the newest frame, cleaned without delay

    def __call__(self, frame: Frame, learn: bool = True) -> Frame | None:
        """The frame before ``frame``, cleaned (None for the very first frame); ``heard``
        is then ``frame`` itself, cleaned at once.  That uses the gain of the window that
        ends with it, which spans the frame before too, so just after the voice stops the
        newest frame keeps a little more noise than the delayed output does -- good enough
        for the VAD.  ``learn=False``: the frame is not noise to learn from (the microphone
        is gated while the robot speaks), so the noise estimate stays as it was."""
        x = frame.samples.astype(np.float64)
        block = np.concatenate([self.previous, x]) * self.window
        self.previous = x
        spec = np.fft.rfft(block)
        power = spec.real ** 2 + spec.imag ** 2
        if learn:
            if self.smooth is None or self.history is None:
                self.smooth = power.copy()
                self.history = np.repeat(power[None, :], self.HISTORY, axis=0)
            self.smooth = 0.8 * self.smooth + 0.2 * power
            self.history[self.k % self.HISTORY] = self.smooth
            self.k += 1
        noise = self.BIAS * self.history.min(axis=0) if self.history is not None else 0.0
        gain = np.maximum(1 - self.strength * noise / np.maximum(power, 1e-9), self.floor)
        out = np.fft.irfft(spec * gain, 2 * FRAME) * self.window
        now = np.fft.irfft(np.fft.rfft(x) * gain[::2], FRAME)
        self.heard = np.clip(np.round(now), -32768, 32767).astype(np.int16)
        samples = self.tail + out[:FRAME]
        self.tail = out[FRAME:]
        ready, self.pending = self.pending, frame
        if ready is None:
            return None
        return Frame(ready.t, np.clip(np.round(samples), -32768, 32767).astype(np.int16))


def suppress(samples: np.ndarray, strength: float) -> np.ndarray:
    """A whole clip through a fresh :class:`Denoiser` (what the recogniser would hear)."""
    if not strength:
        return samples
    d = Denoiser(strength)
    out = [d(Frame(k / RATE, samples[k:k + FRAME])) for k in range(0, len(samples) - FRAME + 1, FRAME)]
    kept = [f.samples for f in out if f is not None]
    return np.concatenate(kept) if kept else samples[:0]

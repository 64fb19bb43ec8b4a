"""The steady hold: while the pointed-at table point holds still, the mean of every sample
since the hold began, and a change test that ends the hold when the point moves.

A low-pass filter (``filters.OneEuro``) keeps a fixed share of the jitter however long the
hand holds still, and one slow enough for a camera's jitter lags every move.  A person
pointing at a cell holds still for a second or more, so while they do the best estimate of
where they point is the mean of all the samples since they stopped: its noise falls as
``1 / sqrt(n)``.  What ends a hold is a one-sided CUSUM per axis and direction (Page 1954)
on the samples' standardised residuals from the hold's mean: each adds ``residual / sd -
drift`` and is floored at zero; past ``threshold`` the point has moved, and the hold starts
again from the samples since that CUSUM last left zero (its estimate of when the move
began), so a move is followed within a few samples and a small, slow drift is caught too.
While a hold has fewer than ``settle`` samples (during a move, it restarts on every sample)
the output is the moving path's (the One Euro filter's) value.

The noise level is estimated online, per axis, from the median of the last ``memory``
squared differences of successive samples (for independent samples their median is
``0.910 sd²``): the median ignores the frames of a move, and it follows a person standing
farther away or a worse camera without a constant fitted to either.  Samples are taken as
independent from frame to frame, as a pose model run on each frame afresh gives them; a
noise correlated over frames (a Kinect's) makes the CUSUM see moves that are not there.
The hold's mean is robust: a sample counts at most ``clip`` noise deviations from it, so a
one-frame jump of the tracker moves it little.

Like ``filters``, it works on ``(..., k)`` arrays: one hold per leading element, ``k`` axes
(a table point is k = 2), so the benchmark runs thousands of targets at once through the
code the plugin runs for each body.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

MEDIAN_CHI2_1 = 0.4549364      # the median of a chi-squared variable with one degree of freedom


@dataclass(frozen=True)
class HoldParams:
    """``drift`` and ``threshold`` in noise deviations (the CUSUM's allowance per sample and
    its alarm level), ``settle`` and ``memory`` in samples, ``clip`` in noise deviations."""

    drift: float = 0.5
    threshold: float = 8.0
    settle: int = 20
    memory: int = 60
    clip: float = 3.0


class SteadyHold:
    """The steady-hold estimate over ``(..., k)`` arrays; :meth:`reset` forgets the past."""

    def __init__(self, params: HoldParams = HoldParams()) -> None:
        self.params = params
        self.reset()

    def reset(self) -> None:
        self.n: np.ndarray | None = None        # (...) samples in the hold
        self.total = np.zeros(0)                # (..., k) their (clipped) sum
        self.last = np.zeros(0)                 # (..., k) the previous sample
        self.diffs = np.zeros(0)                # (memory, ..., k) squared successive differences
        self.written = 0                        # differences written so far
        self.cusum = np.zeros(0)                # (2, ..., k): up and down, per axis
        self.count = np.zeros(0)                # (2, ..., k) samples since each left zero
        self.since = np.zeros(0)                # (2, ..., k, k) their vector sum
        self.t: float | None = None
        self.out = np.zeros(0)

    def noise(self) -> np.ndarray | None:
        """The noise variance per axis, ``(..., k)``, once a few differences are in."""
        if self.written < 5:
            return None
        return np.median(self.diffs[: min(self.written, self.params.memory)], axis=0) / (2 * MEDIAN_CHI2_1)

    def held(self) -> np.ndarray:
        """Whether each element's output is a hold's mean (else the moving path's), ``(...)``."""
        if self.n is None:
            return np.zeros(0, dtype=bool)
        return self.n >= self.params.settle

    def __call__(self, x: np.ndarray, t: float, moving: np.ndarray | None = None) -> np.ndarray:
        """The estimate for sample ``x`` at time ``t`` (seconds); ``moving``: the moving
        path's value for this sample (default ``x`` itself)."""
        x = np.asarray(x, dtype=float)
        moving = x if moving is None else np.asarray(moving, dtype=float)
        p = self.params
        if self.n is None:
            self.n, self.total, self.last = np.ones(x.shape[:-1]), x.copy(), x.copy()
            self.diffs = np.zeros((p.memory, *x.shape))
            self.cusum, self.count = np.zeros((2, *x.shape)), np.zeros((2, *x.shape))
            self.since = np.zeros((2, *x.shape, x.shape[-1]))
            self.t, self.out = t, moving.copy()
            return self.out.copy()
        if self.t is not None and t <= self.t:          # the same frame again
            return self.out.copy()
        self.t = t
        self.diffs[self.written % p.memory] = (x - self.last) ** 2
        self.written += 1
        self.last = x.copy()
        mean = self.total / self.n[..., None]
        var = self.noise()
        if var is None:
            self.total, self.n = self.total + x, self.n + 1
        else:
            sd = np.sqrt(np.maximum(var, 1e-18) * (1 + 1 / self.n[..., None]))
            residual = x - mean
            z = residual / sd
            self.total = self.total + mean + np.clip(residual, -p.clip * sd, p.clip * sd)
            self.n = self.n + 1
            self._cusum(x, z)
        held = self.n >= p.settle
        self.out = np.where(held[..., None], self.total / self.n[..., None], moving)
        return self.out.copy()

    def _cusum(self, x: np.ndarray, z: np.ndarray) -> None:
        p = self.params
        for s, sign in enumerate((1.0, -1.0)):
            c = np.maximum(self.cusum[s] + sign * z - p.drift, 0.0)
            on = c > 0
            self.cusum[s] = c
            self.count[s] = np.where(on, self.count[s] + 1, 0)
            self.since[s] = np.where(on[..., None], self.since[s] + x[..., None, :], 0.0)
        # (..., 2k): both directions of every axis; the one furthest past the threshold wins
        k = x.shape[-1]
        level = np.moveaxis(self.cusum, 0, -2).reshape(*x.shape[:-1], 2 * k)
        alarm = level.max(axis=-1) > p.threshold
        if not alarm.any():
            return
        best = level.argmax(axis=-1)[..., None]
        counts = np.moveaxis(self.count, 0, -2).reshape(*x.shape[:-1], 2 * k)
        count = np.take_along_axis(counts, best, -1)[..., 0]
        since = np.moveaxis(self.since, 0, -3).reshape(*x.shape[:-1], 2 * k, k)
        total = np.take_along_axis(since, best[..., None], -2)[..., 0, :]
        self.n = np.where(alarm, count, self.n)
        self.total = np.where(alarm[..., None], total, self.total)
        self.cusum = np.where(alarm[..., None], 0.0, self.cusum)
        self.count = np.where(alarm[..., None], 0, self.count)
        self.since = np.where(alarm[..., None, None], 0.0, self.since)

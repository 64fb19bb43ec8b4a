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
While a hold has fewer than ``show`` samples (during a move, it restarts on every sample)
the output is the moving path's (the One Euro filter's) value, and :meth:`SteadyHold.held`
says whether it has ``settle`` (the samples before a cell may be certain of its mean): the
mean of a few samples is already a steadier dot than the filter's, long before it is sure
enough to choose a cube.

The noise level is estimated online, per axis, from the median of the last ``memory``
squared differences of successive samples: the median ignores the frames of a move, and it
follows a person standing farther away or a worse camera without a constant fitted to
either.  A tracker that smooths across frames (a Kinect, Pose in video mode) gives noise
correlated from frame to frame, and successive differences then see only part of it: for
an AR(1) noise of deviation ``sd`` and correlation ``rho`` from one frame to the next, the
mean squared difference is ``2 sd² (1 - rho)`` one frame apart and ``2 sd² (1 - rho²)`` two
apart.  So their ratio gives ``rho`` (a ratio of means, each over the differences within
three of its own deviations, so that a move or a jump weighs little; a ratio of medians is
some three times noisier), and with it the level follows from the successive differences'
median (which is ``0.455`` of their mean for Gaussian noise; for independent samples
``rho`` is 0 and this is the plain estimate).  ``rho`` is the tracker's (its smoothing), not
the person's, so it comes from a longer memory (``rho_memory`` samples of both axes
together) that a :meth:`reset` keeps, while the level follows the last ``memory`` samples.
Correlated samples also carry less news each: the CUSUM adds residuals, and a sum of ``n``
of them varies as ``n sd² (1 + rho) / (1 - rho)`` (the long-run variance), so the
residuals are standardised by that, and ``drift`` and ``threshold`` keep the meaning they
have for independent samples.  ``rho`` is taken as at most ``max_rho``: past it a hold's
samples are nearly one, and a slow drift of the point reads as correlation.

The hold's mean is robust: a sample counts at most ``clip`` noise deviations from it, so a
one-frame jump of the tracker moves it little.  Its standard error (:meth:`SteadyHold.stderr`)
follows from the same figures: the long-run variance over the hold's sample count, so that
``spot.CertainCells`` can show a grid cell only once the mean is sure to lie in it; and the
hold knows when it began (:attr:`SteadyHold.start`: the time its first sample was taken, or,
after a move, when the CUSUM that caught it last left zero), so that a dwell can count from
there.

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
    its alarm level, long-run deviations for correlated noise), ``settle`` and ``memory`` in
    samples (``rho_memory`` too: that of the correlation's estimate), ``clip`` in noise
    deviations, ``max_rho`` the largest correlation from one frame to the next taken from the
    estimate, ``show`` the samples before the output is the hold's mean (None: ``settle``)."""

    drift: float = 0.5
    threshold: float = 8.0
    settle: int = 20
    memory: int = 60
    clip: float = 3.0
    rho_memory: int = 300
    max_rho: float = 0.9
    show: int | None = None


class SteadyHold:
    """The steady-hold estimate over ``(..., k)`` arrays; :meth:`reset` forgets the past."""

    def __init__(self, params: HoldParams = HoldParams()) -> None:
        self.params = params
        self.pairs = np.zeros(0)                # (2, rho_memory, ..., k) squared differences 1 and 2 apart
        self.paired = 0                         # pairs written so far (kept by reset: the tracker's)
        self.reset()

    def reset(self) -> None:
        self.n: np.ndarray | None = None        # (...) samples in the hold
        self.total = np.zeros(0)                # (..., k) their (clipped) sum
        self.last: list[np.ndarray] = []        # the previous sample and the one before, (..., k)
        self.diffs = np.zeros(0)                # (memory, ..., k) squared successive differences
        self.written = 0                        # differences written so far
        self.cusum = np.zeros(0)                # (2, ..., k): up and down, per axis
        self.count = np.zeros(0)                # (2, ..., k) samples since each left zero
        self.since = np.zeros(0)                # (2, ..., k, k) their vector sum
        self.began = np.zeros(0)                # (2, ..., k) when each last left zero
        self.start = np.zeros(0)                # (...) when the hold began (its first sample)
        self.t: float | None = None
        self.out = np.zeros(0)
        self.levels: tuple[np.ndarray, np.ndarray] | None = None   # noise() at the last sample

    def correlation(self) -> np.ndarray:
        """The noise's correlation from one frame to the next, ``(...)`` (one for the axes
        together), 0 until enough pairs are in.  From the ratio of the mean squared
        differences two and one frames apart, each mean over those within three of its own
        deviations (the median's), so that a move or a tracker's jump weighs little; less
        its standard error."""
        shape = self.pairs.shape[2:-1]
        if self.paired < 30:
            return np.zeros(shape)
        k = min(self.paired, self.params.rho_memory)
        means = []
        for i in (0, 1):
            d = np.moveaxis(self.pairs[i, :k], 0, -1).reshape(*shape, -1)
            scale = np.median(d, axis=-1, keepdims=True) / MEDIAN_CHI2_1
            kept = d <= 9.0 * scale
            means.append((d * kept).sum(axis=-1) / np.maximum(kept.sum(axis=-1), 1))
        rho = means[1] / np.maximum(means[0], 1e-18) - 1.0
        # less the estimate's own standard error (for Gaussian AR(1) noise, simulated: 1.4 /
        # sqrt(samples) at rho 0, 1.8 at 0.7), so that independent noise reads as none
        rho = rho - (1.4 + 0.6 * np.clip(rho, 0.0, 1.0)) / np.sqrt(k * self.pairs.shape[-1])
        return np.clip(rho, 0.0, self.params.max_rho)

    def noise(self) -> tuple[np.ndarray, np.ndarray] | None:
        """The noise variance per axis and its long-run variance (a sum of ``n`` samples'
        variance over ``n``), ``(..., k)`` each, once a few differences are in."""
        if self.written < 5:
            return None
        one = np.median(self.diffs[: min(self.written, self.params.memory)], axis=0)
        rho = self.correlation()[..., None]
        var = one / MEDIAN_CHI2_1 / (2 * (1 - rho))
        return var, var * (1 + rho) / (1 - rho)

    def _difference(self, x: np.ndarray) -> None:
        p = self.params
        one = (x - self.last[0]) ** 2
        self.diffs[self.written % p.memory] = one
        self.written += 1
        if len(self.last) == 2:
            if self.pairs.shape[2:] != x.shape:
                self.pairs, self.paired = np.zeros((2, p.rho_memory, *x.shape)), 0
            self.pairs[:, self.paired % p.rho_memory] = (one, (x - self.last[1]) ** 2)
            self.paired += 1
        self.last = [x.copy(), self.last[0]]

    def mean(self) -> np.ndarray:
        """The hold's (clipped) mean, ``(..., k)``, whether or not it has ``settle`` samples."""
        if self.n is None:
            return np.zeros(0)
        return self.total / self.n[..., None]

    def stderr(self) -> np.ndarray:
        """The standard error of :meth:`mean` per axis, ``(..., k)``: the noise's long-run
        deviation (as the last sample estimated it) over the square root of the hold's
        samples (infinite until the noise level is known)."""
        if self.n is None or self.levels is None:
            return np.full(self.total.shape, np.inf)
        return np.sqrt(self.levels[1] / self.n[..., None])

    def held(self) -> np.ndarray:
        """Whether each element's hold has ``settle`` samples (a cell may be certain of its
        mean), ``(...)``; its output is the mean from ``show`` samples."""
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
            self.n, self.total, self.last = np.ones(x.shape[:-1]), x.copy(), [x.copy()]
            self.diffs = np.zeros((p.memory, *x.shape))
            self.cusum, self.count = np.zeros((2, *x.shape)), np.zeros((2, *x.shape))
            self.since = np.zeros((2, *x.shape, x.shape[-1]))
            self.began, self.start = np.zeros((2, *x.shape)), np.full(x.shape[:-1], float(t))
            self.t, self.out = t, moving.copy()
            return self.out.copy()
        if self.t is not None and t <= self.t:          # the same frame again
            return self.out.copy()
        self.t = t
        self._difference(x)
        mean = self.mean()
        levels = self.levels = self.noise()
        if levels is None:
            self.total, self.n = self.total + x, self.n + 1
        else:
            var, long_run = levels
            # the residual from the hold's mean: the sample's own noise and the mean's
            sd = np.sqrt(np.maximum(var + long_run / self.n[..., None], 1e-18))
            sd_run = np.sqrt(np.maximum(long_run * (1 + 1 / self.n[..., None]), 1e-18))
            residual = x - mean
            z = residual / sd_run
            self.total = self.total + mean + np.clip(residual, -p.clip * sd, p.clip * sd)
            self.n = self.n + 1
            self._cusum(x, z, t)
        shown = self.n >= (p.settle if p.show is None else p.show)
        self.out = np.where(shown[..., None], self.mean(), moving)
        return self.out.copy()

    def _cusum(self, x: np.ndarray, z: np.ndarray, t: float) -> None:
        p = self.params
        for s, sign in enumerate((1.0, -1.0)):
            c = np.maximum(self.cusum[s] + sign * z - p.drift, 0.0)
            on = c > 0
            self.cusum[s] = c
            self.began[s] = np.where(on & (self.count[s] == 0), t, self.began[s])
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
        began = np.moveaxis(self.began, 0, -2).reshape(*x.shape[:-1], 2 * k)
        began = np.take_along_axis(began, best, -1)[..., 0]
        self.start = np.where(alarm, began, self.start)
        self.n = np.where(alarm, count, self.n)
        self.total = np.where(alarm[..., None], total, self.total)
        self.cusum = np.where(alarm[..., None], 0.0, self.cusum)
        self.count = np.where(alarm[..., None], 0, self.count)
        self.since = np.where(alarm[..., None, None], 0.0, self.since)

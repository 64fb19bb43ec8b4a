"""The one clock every timing in a workstation reads.

A live workstation reads :class:`WallClock`; scenarios, tests and replays read
:class:`SimClock`, which only moves when the loop advances it, so a run is as fast as the
machine allows and gives the same result every time.  Timeouts are tested by advancing a
SimClock, never with sleeps.
"""

from __future__ import annotations

import time
from typing import Protocol


class Clock(Protocol):
    """Seconds since the workstation started."""

    def now(self) -> float: ...

    def sleep_until(self, t: float) -> None: ...


class WallClock:
    """Monotonic wall time, zero when the clock is made."""

    def __init__(self) -> None:
        self._t0 = time.monotonic()

    def now(self) -> float:
        return time.monotonic() - self._t0

    def sleep_until(self, t: float) -> None:
        delay = t - self.now()
        if delay > 0:
            time.sleep(delay)


class SimClock:
    """Simulated time that moves only by :meth:`sleep_until` or :meth:`advance`."""

    def __init__(self, start: float = 0.0) -> None:
        self._t = float(start)

    def now(self) -> float:
        return self._t

    def sleep_until(self, t: float) -> None:
        if t > self._t:
            self._t = float(t)

    def advance(self, dt: float) -> None:
        if dt < 0:
            raise ValueError("a simulated clock cannot go backwards")
        self._t += dt

"""Plugin code run so that the loop never waits on one call longer than a budget.

The loop hands plugin hook calls to one persistent worker thread, a batch at a time (every
plugin's ``rosa_tick`` of one tick is one batch), and waits for the batch with a timeout.
A call that runs past its budget is given up on: Python cannot stop a thread, so the worker
is abandoned (it ends when that call returns, and nothing it does after counts), the calls
after it in the batch run on a new worker, and the caller learns which call overran, so
that it can mark the plugin failed, stop the robot and go on at the loop's rate.

Calls run one at a time, as they would on the loop thread: plugin code never runs
concurrently with the loop, or with other plugin code, except that of an abandoned call.
"""

from __future__ import annotations

import threading
import time
import weakref
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

Call = tuple[str, Callable[..., Any], Sequence[Any]]     # (plugin name, function, arguments)
SETTLE = 1.0   # seconds a call interrupted by Ctrl-C may take to finish before it is abandoned


@dataclass(frozen=True, slots=True)
class Outcome:
    """What one call did: ``value`` is its result, or the exception it raised (``ok``
    false); ``overran``: it was given up on after its budget."""

    name: str
    ok: bool
    value: Any = None
    overran: bool = False


class _Job:
    """One batch of calls handed to a worker, and how far it got."""

    __slots__ = ("calls", "out", "started", "abandoned", "lock", "done")

    def __init__(self, calls: Sequence[Call]) -> None:
        self.calls = calls
        self.out: list[Outcome] = []
        self.started = time.monotonic()       # when the call now running started
        self.abandoned = False
        self.lock = threading.Lock()          # guards out, started and abandoned
        self.done = threading.Lock()          # held until the worker has run every call
        self.done.acquire()


class _Worker:
    def __init__(self) -> None:
        self._next: _Job | None = None
        self._wake = threading.Lock()
        self._wake.acquire()
        self.thread = threading.Thread(target=self._serve, name="rosa-plugin-calls", daemon=True)
        self.thread.start()

    def submit(self, job: _Job | None) -> None:
        """Run ``job`` next; None ends the thread."""
        self._next = job
        self._wake.release()

    def _serve(self) -> None:
        while True:
            self._wake.acquire()
            job, self._next = self._next, None
            if job is None:
                return
            for name, fn, args in job.calls:
                try:
                    outcome = Outcome(name, True, fn(*args))
                except BaseException as exc:   # SystemExit too: the caller decides
                    outcome = Outcome(name, False, exc)
                with job.lock:
                    if job.abandoned:           # the loop went on without this thread
                        return
                    job.out.append(outcome)
                    job.started = time.monotonic()
            job.done.release()
            del job                            # hold no plugin code while idle


class Watchdog:
    """Runs batches of plugin calls on a worker thread, each call within a budget (s)."""

    def __init__(self) -> None:
        self._box: list[_Worker | None] = [None]      # the worker; a box the finaliser can hold
        weakref.finalize(self, _close, self._box)     # an engine dropped unstopped ends it too

    @property
    def _worker(self) -> _Worker | None:
        return self._box[0]

    @_worker.setter
    def _worker(self, worker: _Worker | None) -> None:
        self._box[0] = worker

    def close(self) -> None:
        """End the worker thread (a later call starts a new one)."""
        _close(self._box)

    def run(self, calls: Sequence[Call], budget: Callable[[str], float]) -> list[Outcome]:
        """Run ``calls`` in order; one outcome per call.  A call over ``budget(plugin
        name)`` seconds (wall time) is reported ``overran`` and the rest run on a new worker."""
        if not calls:
            return []
        worker = self._worker
        if worker is not None and threading.current_thread() is worker.thread:
            return [call_inline(call) for call in calls]     # plugin code calling the host
        out: list[Outcome] = []
        while len(out) < len(calls):
            if self._worker is None:
                self._worker = _Worker()
            out += self._wait(self._worker, calls[len(out):], budget)
        return out

    def _wait(self, worker: _Worker, calls: Sequence[Call],
              budget: Callable[[str], float]) -> list[Outcome]:
        job = _Job(calls)
        worker.submit(job)
        budgets = [budget(name) for name, _, _ in calls]
        try:
            while True:
                with job.lock:
                    n = min(len(job.out), len(calls) - 1)
                    left = job.started + budgets[n] - time.monotonic()
                # a later call may start meanwhile with a shorter budget: wake up in time for it
                left = min([left, *budgets[n + 1:]])
                if job.done.acquire(timeout=max(left, 0.0)):
                    return job.out
                with job.lock:
                    n = len(job.out)
                    if n < len(calls) and time.monotonic() - job.started >= budgets[n]:
                        job.abandoned = True
                        self._worker = None
                        return job.out + [Outcome(calls[len(job.out)][0], False, overran=True)]
        except BaseException:          # Ctrl-C while waiting: let the call finish, briefly
            self._settle(job, min(min(budgets), SETTLE))
            raise

    def _settle(self, job: _Job, seconds: float) -> None:
        try:
            if job.done.acquire(timeout=seconds):
                return
        except BaseException:
            pass
        with job.lock:
            job.abandoned = True
        self._worker = None


def _close(box: list[_Worker | None]) -> None:
    worker, box[0] = box[0], None
    if worker is not None:
        worker.submit(None)


def call_inline(call: Call) -> Outcome:
    """Run one call on this thread, with the outcome :meth:`Watchdog.run` would give."""
    name, fn, args = call
    try:
        return Outcome(name, True, fn(*args))
    except BaseException as exc:
        return Outcome(name, False, exc)

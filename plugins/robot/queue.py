"""The robot module's queue (paper 5.2): RobotActions wait while the robot is busy.

"To ensure that all commands are registered correctly, the robot changes its state to busy
during an action.  When a robot action is finished, the robot changes its mode to Ready and
continues to execute the RobotActions that have queued up."  ``abort`` pre-empts: the queue
is emptied, the backend is told at once (in the call that submits it, so in the tick the
abort was published) and the stop becomes the current action until the backend reports the
arm at rest, with where the cubes now are; actions submitted meanwhile wait for it.  An
action that fails empties the queue too (what was queued after it assumed it would succeed)
and leaves the state ``error`` until the next action arrives.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable

from rosa.engine.messages import RobotAction, RobotState

from .backend import Backend, Progress

Report = Callable[[RobotState, RobotAction | None, Progress | None], None]


class RobotQueue:
    def __init__(self, backend: Backend, report: Report) -> None:
        self.backend = backend
        self.report = report        # (state, finished action or None, its progress)
        self.pending: deque[RobotAction] = deque()
        self.current: RobotAction | None = None
        self.state = "ready"
        self.message = ""
        self.detail = ""

    def snapshot(self, now: float = 0.0) -> RobotState:
        return RobotState(state=self.state, queue=tuple(self.pending), current=self.current,
                          message=self.message, timestamp=now)

    def submit(self, action: RobotAction, now: float) -> None:
        if action.mode == "abort":
            self.pending.clear()
            aborted = self.current
            self.backend.abort(now)
            self.current = action
            self.state = "busy"
            if aborted is None or aborted.mode != "abort":
                self.message = "aborted" + (f" {aborted.mode}" if aborted else "")
            self.report(self.snapshot(now), None, None)
            return
        if self.state == "error":
            self.state, self.message = "ready", ""
        self.pending.append(action)
        self._next(now)
        if self.current is not action:
            self.report(self.snapshot(now), None, None)

    def tick(self, now: float) -> None:
        progress = self.backend.step(now)
        if self.current is None:
            return
        self.detail = progress.detail
        if progress.error:
            failed = self.current
            self.current = None
            self.pending.clear()
            self.state, self.message = "error", progress.error
            self.report(self.snapshot(now), failed, progress)
        elif progress.done:
            done = self.current
            self.current = None
            self.message = "; ".join(progress.mismatch) or (self.message if done.mode == "abort"
                                                            else "")
            self.state = "ready"
            self._next(now, quiet=True)
            self.report(self.snapshot(now), done, progress)

    def _next(self, now: float, quiet: bool = False) -> None:
        if self.current is None and self.pending:
            self.current = self.pending.popleft()
            self.state = "busy"
            self.backend.begin(self.current, now)
            if not quiet:
                self.report(self.snapshot(now), None, None)

"""The ``dryrun`` backend: every action is exact and takes a fixed time (default none).

For fast tests of the behaviours and the queue; nothing is measured.  An action is all or
nothing: one that an abort cuts short has not happened, so every cube is where the finished
actions put it, which is what the cube logic already believes; the stop itself is instant and
reported done (with no ``cubes``) on the next step.
"""

from __future__ import annotations

from rosa.engine.messages import RobotAction

from .backend import Progress


class DryRunBackend:
    name = "dryrun"

    def __init__(self, duration: float = 0.0) -> None:
        self.duration = duration
        self.current: RobotAction | None = None
        self.until = 0.0
        self.log: list[str] = []

    def start(self) -> None:
        pass

    def stop(self) -> None:
        pass

    def begin(self, action: RobotAction, now: float) -> None:
        self.current = action
        self.until = now + self.duration
        self.log.append(action.mode if action.position is None else f"{action.mode} {action.position}")

    def step(self, now: float) -> Progress:
        if self.current is None:
            return Progress()
        if now + 1e-9 < self.until:
            return Progress(detail=self.current.mode)
        self.current = None
        return Progress(done=True)

    def abort(self, now: float) -> None:
        self.current = RobotAction(mode="abort")
        self.until = now
        self.log.append("abort")

    def measured_cubes(self) -> None:
        return None

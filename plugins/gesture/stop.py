"""The stop gesture: both hands raised above the head, from anyone in view.

Both hand tips (the hands where a tracker gives no tips) must be ``above`` metres over the
``Head`` joint (the head's centre) and both wrists over it too, so that a hand scratching the
head or one arm raised to point is no stop.  Held for ``hold`` seconds, it fires once; the
hands must come down before it fires again.  A dropout shorter than ``grace`` (a frame or
two in which the tracker loses a hand) does not restart the hold: only a frame that shows
the hands down more than ``grace`` after they were last seen up does.  Frames that do not
come at all are no dropout: a camera analyses a bystander on every few frames only
(:mod:`.schedule`), and a loaded machine analyses everyone at a few frames a second, so
the hands seen up on each of a body's frames for ``hold`` seconds fire it whatever the gap.
(A body unseen for longer than the plugin's ``forget_after`` is forgotten, and its hold
with it.)

Why ``hold`` defaults to 0.3 s and not more: it is there to reject tracking glitches, a few
frames in which joints jump, not to tell a stop from a stretch.  A stretch with both arms up
lasts a second or more, so no hold short enough for an emergency tells them apart, and one
that did would delay every real stop by as long.  A stop that was not meant costs little
(the robot makes a controlled stop and says so, the log names the body, and the user goes
on with "put it down here"); a stop that comes late costs distance travelled towards
someone.  So the hold is the shortest that spans a glitch: 9 frames at 30 Hz.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .rays import Joints


@dataclass
class StopGesture:
    hold: float = 0.3        # seconds both hands stay up before it fires
    above: float = 0.10      # metres the hand tips must be above the Head joint
    grace: float = 0.1       # seconds a lost pose may drop out without restarting the hold
    since: float | None = None
    last_up: float | None = None
    fired: bool = False

    def raised(self, joints: Joints) -> bool:
        """Whether both hands are above the head in this frame (table frame, z up)."""
        head = joints.get("Head")
        if head is None:
            return False
        top = float(np.asarray(head)[2])
        for side in ("Left", "Right"):
            tip = joints.get(f"HandTip{side}", joints.get(f"Hand{side}"))
            wrist = joints.get(f"Wrist{side}")
            if tip is None or wrist is None:
                return False
            if float(tip[2]) < top + self.above or float(wrist[2]) < top:
                return False
        return True

    def __call__(self, joints: Joints, now: float) -> bool:
        """Whether the stop fires on this frame, taken at ``now``."""
        if not self.raised(joints):
            if self.last_up is not None and now - self.last_up > self.grace:
                self.since, self.fired = None, False  # seen down long enough: re-armed
            return False
        if self.since is None:
            self.since = now
        self.last_up = now
        if not self.fired and now - self.since >= self.hold - 1e-9:
            self.fired = True
            return True
        return False

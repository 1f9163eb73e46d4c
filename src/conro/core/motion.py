"""A plan's joint motion, carried out by the module it names (plan.py routes it here).

The module turns its two joints from where they are to the step's targets, linearly in
time from a start to a start plus `over`, one whole servo step at a time (a JOINT action
each time the longer of the two moves crosses a step, a timer for the next).  The start
is a moment of the module's own clock that the plan's origin fixed for every module of
the motion (plan.py: MOVE carries it as a wait, re-stamped at every hop as START carries
the gaits' time reference), so that the modules of a `together` step move as one.  A
motion that arrives after its start joins it where it should be by then.
"""

from .actions import TIMER
from .joints import PITCH, YAW
from .registry import SLOT_MOTION, next_token, timer_key


def _between(a, b, k, n):
    """The whole step k/n of the way from a to b, rounded towards a (as integers, so
    that every interpreter gets the same)."""
    d = b - a
    q = (abs(d) * k) // n
    return a + q if d >= 0 else a - q


class Ramp:
    """One module's joint motion: from (p0, y0) at `start` to (p1, y1) at `end`."""

    __slots__ = ("ctl", "token", "start", "end", "p0", "y0", "p1", "y1", "done")

    def __init__(self, ctl):
        self.ctl = ctl  # the controller: its joints and move_joint
        self.token = 0  # of the latest timer
        self.done = None  # called (now, out) once the targets are commanded; None: idle

    def run(self, now, start, over, pitch, yaw, done, out):
        """Move to servo steps (pitch, yaw) from local time `start` over `over` seconds,
        then call done(now, out)."""
        ctl = self.ctl
        self.p0 = ctl.pitch
        self.y0 = ctl.yaw
        self.p1 = pitch
        self.y1 = yaw
        self.start = start
        self.end = start + over
        self.done = done
        self._step(now, out)

    def stop(self):
        """No more steps (a pending timer becomes stale)."""
        self.done = None
        self.token = next_token(self.token)

    def on_timer(self, now, token, out):
        if token == self.token and self.done is not None:
            self._step(now, out)

    def _step(self, now, out):
        self.token = t = next_token(self.token)
        key = timer_key(t, SLOT_MOTION)
        if now < self.start - 1e-9:  # (a timer due at the start may land a hair early)
            out.append((TIMER, key, self.start - now))
            return
        dp = self.p1 - self.p0
        dy = self.y1 - self.y0
        n = abs(dp) if abs(dp) > abs(dy) else abs(dy)  # whole steps of the longer move
        span = self.end - self.start
        if n == 0 and now < self.end - 1e-9:
            # nothing to turn: there already, but the motion ends at its end, as its
            # fellows' do (the origin hears of it then)
            out.append((TIMER, key, self.end - now))
            return
        if n == 0 or span <= 0 or now >= self.end:
            k = n
        else:
            k = int(n * (now - self.start) / span)
        ctl = self.ctl
        ctl.move_joint(PITCH, _between(self.p0, self.p1, k, n) if n else self.p1, out)
        ctl.move_joint(YAW, _between(self.y0, self.y1, k, n) if n else self.y1, out)
        if k >= n:
            done = self.done
            self.done = None
            done(now, out)
            return
        wait = self.start + span * (k + 1) / n - now
        out.append((TIMER, key, wait if wait > 1e-6 else 1e-6))

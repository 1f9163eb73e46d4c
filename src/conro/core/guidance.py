"""Guided docking: the module that is to dock closes the loop on its docking receiver.

CONRO's connector faces each carry an infrared emitter and receiver, which the hardware
used to align two connectors before latching.  The module asks its host for a reading
(SENSE), and each reading (on_sense: strength 0..255 and a coarse bearing, in steps of
the receiver's own frame, positive to the left and up) decides what it does next:

* centred (bearing within one step both ways) and at least `dock_strength`: DOCK.  If
  the latch does not catch (on_dock not ok), guidance goes on;
* otherwise it turns its own joints towards the bearing, `steer_gain` servo steps per
  bearing step, when they can move the docking connector (the other half of the module
  is the one held by its links), and reads again;
* `guide_patience` readings that steering cannot improve (nothing sensed, centred but
  weak, or off-centre where the joints cannot turn the connector: the other half is not
  the held one, or the joints are at their limits), counted together since the last
  latch, and it tries the latch anyway (the host's capture rule decides);
* after `guide_timeout` the dock has failed: the plan's step is reported not ok.

The signs: turning the yaw joint left turns a connector of the front half (l, r, f) left,
and one of the back half (b) right when the front is the half that is held; raising the
pitch raises the facing of either (docs/protocol.md, "Guided docking").
"""

from .actions import DOCK, NOTE, SENSE
from .joints import PITCH, YAW
from .ports import B

IDLE = 0
SENSING = 1  # a SENSE is out
LATCHING = 2  # a DOCK is out


class Guide:
    """One module's guided dock of connector c."""

    __slots__ = ("ctl", "c", "state", "deadline", "weak", "done")

    def __init__(self, ctl):
        self.ctl = ctl
        self.state = IDLE
        self.c = -1
        self.done = None  # called (now, ok, out) when the dock is over

    def begin(self, now, c, done, out):
        self.c = c
        self.deadline = now + self.ctl.p.guide_timeout
        self.weak = 0
        self.done = done
        out.append((NOTE, "guiding", c))
        self._sense(out)

    def _sense(self, out):
        self.state = SENSING
        out.append((SENSE, self.c, None))

    def _latch(self, out):
        self.state = LATCHING
        self.weak = 0
        out.append((DOCK, self.c, None))

    def stop(self):
        """Abandon the dock (another task won): what arrives for it later is ignored."""
        self.state = IDLE
        self.done = None

    def _finish(self, now, ok, out):
        self.state = IDLE
        done = self.done
        self.done = None
        done(now, ok, out)

    def sensed(self, now, c, reading, out):
        """A reading of connector c's receiver (ours only while SENSING)."""
        if self.state != SENSING or c != self.c:
            return
        if now >= self.deadline:
            self._finish(now, False, out)
            return
        p = self.ctl.p
        if reading is None:
            self.weak += 1
            if self.weak >= p.guide_patience:
                self._latch(out)
            else:
                self._sense(out)
            return
        strength, h, v = reading
        centred = -1 <= h <= 1 and -1 <= v <= 1
        if centred and strength >= p.dock_strength:
            self._latch(out)
            return
        if not self._steer(h, v, out) or centred:
            # centred but weak, or off-centre where our joints cannot turn the connector
            # (the other half is not the held one, or the joints are at their limits):
            # patience, then the latch (the capture rule decides)
            self.weak += 1
            if self.weak >= p.guide_patience:
                self._latch(out)
                return
        self._sense(out)

    def _steer(self, h, v, out):
        """Turn the joints towards the bearing, if they move the docking connector;
        returns whether a joint moved."""
        ctl = self.ctl
        topo = ctl.prober.topo
        held = topo & 0b1110 if self.c == B else topo & 1  # the other half's links
        if not held:
            return False
        n = len(out)
        gain = ctl.p.steer_gain
        turn = gain * h if self.c != B else -gain * h
        if turn:
            ctl.move_joint(YAW, ctl.yaw + turn, out)
        if v:
            ctl.move_joint(PITCH, ctl.pitch + gain * v, out)
        return len(out) > n

    def latched(self, now, c, ok, out):
        """Our DOCK on c was carried out (ok) or found nothing to catch."""
        if self.state != LATCHING or c != self.c:
            return False
        if ok:
            self._finish(now, True, out)
        elif now >= self.deadline:
            self._finish(now, False, out)
        else:
            self._sense(out)
        return True

"""Reconfiguration plans: the module given `reconfigure` has its steps carried out in order.

A plan is a tuple of steps (path, connector, do): `path` is the connector hops from the
module that received the task to the module that acts, `connector` the connector it docks
or undocks, `do` DOCK or UNDOCK.  The initiator sends each step along its path (PLAN),
the acting module carries it out and the outcome travels back along the way it came
(PLAN_DONE); only then does the next step leave.  (An undock that would cut that very way
back is confirmed first and carried out as soon as the confirmation has crossed the link.)
When the last step is confirmed the initiator takes up the task that follows (`then`,
default move): a newer negotiation, so
the component settles on it with its new shape.  A step that fails (nothing to dock to)
ends the plan early, with the same hand-over.

    PLAN       step B | do B | connector B | hops ahead B | ahead I | hops back B | back I
    PLAN_DONE  step B | ok B | hops back B | back I

Hops are packed two bits each, first hop in the lowest bits (at most 16 each way).
"""

import struct

from .actions import DOCK, NOTE, SLOTS, TIMER, UNDOCK

K_PLAN = 7
K_PLAN_DONE = 8
DO_UNDOCK = 0
DO_DOCK = 1
SLOT_PLAN = 7
STEP_TIMEOUT = 30.0  # local seconds for a step to be confirmed before the plan is given up

_PLAN = ">BBBBIBI"
_DONE = ">BBBI"
PLAN_SIZE = struct.calcsize(_PLAN)
DONE_SIZE = struct.calcsize(_DONE)


def pack_hops(hops):
    v = 0
    for k, c in enumerate(hops):
        v |= (c & 3) << (2 * k)
    return len(hops), v


def pop_hop(n, v):
    """(first hop, remaining count, remaining packed)."""
    return v & 3, n - 1, v >> 2


def push_hop(n, v, c):
    """Put hop c in front."""
    return n + 1, ((v << 2) | (c & 3)) & 0xFFFFFFFF


def encode_plan(step, do, connector, ahead, back):
    return struct.pack(_PLAN, step, do, connector, ahead[0], ahead[1], back[0], back[1])


def decode_plan(b):
    if len(b) != PLAN_SIZE:
        return None
    step, do, connector, na, va, nb, vb = struct.unpack(_PLAN, b)
    return step, do, connector, (na, va), (nb, vb)


def encode_done(step, ok, back):
    return struct.pack(_DONE, step, 1 if ok else 0, back[0], back[1])


def decode_done(b):
    if len(b) != DONE_SIZE:
        return None
    step, ok, nb, vb = struct.unpack(_DONE, b)
    return step, ok == 1, (nb, vb)


class Plan:
    """The initiator's side (steps in flight) and any module's part as router or actor."""

    __slots__ = ("ctl", "steps", "index", "then", "priority", "token", "acting", "letting_go")

    def __init__(self, ctl):
        self.ctl = ctl
        self.steps = ()
        self.index = -1
        self.then = 0
        self.priority = 0
        self.token = 0
        self.acting = None  # (step, connector, way back) of the step this module carries out
        self.letting_go = -1  # a connector to undock once our reply has crossed it

    # -- the initiator -------------------------------------------------------------------
    def begin(self, now, steps, then, priority, out):
        self.steps = steps
        self.then = then
        self.priority = priority
        self.index = -1
        out.append((NOTE, "plan", len(steps)))
        self._next(now, True, out)

    def _next(self, now, ok, out):
        self.token = (self.token + 1) & 0xFFFF
        if not ok or self.index + 1 >= len(self.steps):
            what = "done" if ok else "failed"
            out.append((NOTE, "plan_" + what, self.index + 1))
            self.steps = ()
            self.index = -1
            self.ctl.plan_finished(now, self.then, self.priority, out)
            return
        self.index += 1
        path, connector, do = self.steps[self.index]
        out.append((TIMER, self.token * SLOTS + SLOT_PLAN, STEP_TIMEOUT))
        self._arrive(now, self.index, do, connector, pack_hops(path), (0, 0), out)

    def on_timer(self, now, token, out):
        if token == self.token and self.steps:
            self._next(now, False, out)  # the step was never confirmed

    def _confirmed(self, now, step, ok, out):
        if self.steps and step == self.index:
            self._next(now, ok, out)

    # -- every module: routing and acting ------------------------------------------------
    def on_plan(self, now, c, step, do, connector, ahead, back, out):
        self._arrive(now, step, do, connector, ahead, push_hop(back[0], back[1], c), out)

    def _arrive(self, now, step, do, connector, ahead, back, out):
        if ahead[0] > 0:  # pass it on
            hop, n, v = pop_hop(ahead[0], ahead[1])
            msg = encode_plan(step, do, connector, (n, v), back)
            self.ctl.send_message(now, hop, K_PLAN, msg, out)
            return
        if do == DO_UNDOCK and back[0] > 0 and back[1] & 3 == connector:
            # The way back crosses the very link we are to let go: confirm first, and
            # undock once the confirmation is through (link_delivered).
            self.letting_go = connector
            self._reply(now, step, True, back, out)
            return
        self.acting = (step, connector, back)
        out.append((DOCK if do == DO_DOCK else UNDOCK, connector, None))

    def delivered(self, now, c, kind, out):
        """A frame of ours crossed c: if it was that confirmation, let go now."""
        if kind == K_PLAN_DONE and c == self.letting_go:
            self.letting_go = -1
            out.append((UNDOCK, c, None))

    def docked(self, now, c, ok, out):
        """The host carried out our DOCK or UNDOCK on c."""
        acting = self.acting
        if acting is None or acting[1] != c:
            return
        self.acting = None
        self._reply(now, acting[0], ok, acting[2], out)

    def on_done(self, now, c, step, ok, back, out):
        self._reply(now, step, ok, back, out)

    def _reply(self, now, step, ok, back, out):
        if back[0] == 0:  # we are the initiator
            self._confirmed(now, step, ok, out)
            return
        hop, n, v = pop_hop(back[0], back[1])
        self.ctl.send_message(now, hop, K_PLAN_DONE, encode_done(step, ok, (n, v)), out)

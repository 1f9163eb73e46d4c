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

from .actions import DOCK, NOTE, TIMER, UNDOCK
from .registry import K_PLAN, K_PLAN_DONE, SLOT_PLAN, next_token, timer_key

DO_UNDOCK = 0
DO_DOCK = 1

# -- the machine ---------------------------------------------------------------------------
# The origin's side: no plan, or one step out (waiting for its outcome).  Any module's
# side: nothing to do, acting (its DOCK or UNDOCK is under way), or letting go (an undock
# confirmed first, carried out once the confirmation has crossed the link).
NO_PLAN = 0
STEP_OUT = 1
STATE_NAMES = ("NO_PLAN", "STEP_OUT")
BEGIN = 0  # the task with a plan was taken up here
OUTCOME = 1  # the outcome of our current step came back
STEP_DUE = 2  # the current step's deadline
EVENT_NAMES = ("begin", "outcome", "deadline")
# fmt: off
TRANSITIONS = (
    # state     event     guard (in words)                         action        next
    (NO_PLAN,  BEGIN,    "",                                      "next_step",  (STEP_OUT,)),
    (STEP_OUT, OUTCOME,  "ok, and steps remain",                  "next_step",  (STEP_OUT,)),
    (STEP_OUT, OUTCOME,  "ok, the last step: plan_done",           "hand_over",  (NO_PLAN,)),
    (STEP_OUT, OUTCOME,  "failed: plan_failed",                    "hand_over",  (NO_PLAN,)),
    (STEP_OUT, OUTCOME,  "an outcome of another step",             "nothing",    (STEP_OUT,)),
    (STEP_OUT, STEP_DUE, "the step was never confirmed",           "hand_over",  (NO_PLAN,)),
    (NO_PLAN,  OUTCOME,  "(a late outcome)",                       "nothing",    (NO_PLAN,)),
    (NO_PLAN,  STEP_DUE, "(a stale deadline)",                     "nothing",    (NO_PLAN,)),
)
# fmt: on
WHY = {
    "next_step": "send the next step along its path (PLAN), arm its deadline",
    "hand_over": "take up the task that follows the plan (a newer negotiation)",
    "nothing": "",
}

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

    @property
    def state(self):
        return STEP_OUT if self.steps else NO_PLAN

    # -- the initiator -------------------------------------------------------------------
    def begin(self, now, steps, then, priority, out):
        """The task with a plan was taken up here: this module is its origin (BEGIN)."""
        self.steps = steps
        self.then = then
        self.priority = priority
        self.index = -1
        out.append((NOTE, "plan", len(steps)))
        self._next(now, True, out)

    def _next(self, now, ok, out):
        """The current step went well (or failed, or this is the start): send the next
        step, or hand over to the task that follows the plan."""
        self.token = next_token(self.token)
        if not ok or self.index + 1 >= len(self.steps):
            what = "done" if ok else "failed"
            out.append((NOTE, "plan_" + what, self.index + 1))
            self.steps = ()
            self.index = -1
            self.ctl.plan_finished(now, self.then, self.priority, out)
            return
        self.index += 1
        path, connector, do = self.steps[self.index]
        out.append((TIMER, timer_key(self.token, SLOT_PLAN), self.ctl.p.step_timeout))
        self._arrive(now, self.index, do, connector, pack_hops(path), (0, 0), out)

    def on_timer(self, now, token, out):
        """The current step's deadline (STEP_DUE): never confirmed, the plan ends."""
        if token == self.token and self.steps:
            self._next(now, False, out)  # the step was never confirmed

    def _confirmed(self, now, step, ok, out):
        if self.steps and step == self.index:
            self._next(now, ok, out)

    # -- every module: routing and acting ------------------------------------------------
    def on_plan(self, now, c, step, do, connector, ahead, back, out):
        """A step arrived on c: pass it on, or carry it out here."""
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

    def sensed(self, now, c, reading, out):
        """A reading of c's docking receiver (guided docking)."""

    def on_done(self, now, c, step, ok, back, out):
        """A step's outcome arrived on its way back: pass it on, or take it (the origin)."""
        self._reply(now, step, ok, back, out)

    def _reply(self, now, step, ok, back, out):
        if back[0] == 0:  # we are the initiator
            self._confirmed(now, step, ok, out)
            return
        hop, n, v = pop_hop(back[0], back[1])
        self.ctl.send_message(now, hop, K_PLAN_DONE, encode_done(step, ok, (n, v)), out)

"""Reconfiguration plans: the module given `reconfigure` has its steps carried out in order.

A plan is a tuple of steps, each ending in what it does: (path, connector, do) with do
DOCK or UNDOCK, where `path` is the connector hops from the module that received the task
to the module that acts and `connector` the connector it docks or undocks; or a joint
motion (poses, over, MOVE), where poses is ((path, pitch step, yaw step), ...) of the
modules that move together and `over` the seconds they take.  The initiator sends each
step along its path (PLAN, MOVE for each pose of a motion), the acting module carries it
out and the outcome travels back along the way it came (PLAN_DONE); only when every
outcome of a step is in does the next step leave.  (An undock that would cut that very way
back is confirmed first and carried out as soon as the confirmation has crossed the link.)
A dock is guided (guidance.py): the acting module aligns its connector on what its
docking receiver senses before it latches.  A motion (motion.py) starts for every module
at one moment that the initiator fixes: MOVE carries the wait until it, re-stamped at
every hop for the time it spent there and on the wire (as START carries the gaits' time
reference).  When the last step is confirmed the initiator takes up the task that follows
(`then`, default move): a newer negotiation, so the component settles on it with its new
shape.  A step that fails (nothing to dock to, a deadline) ends the plan early, with the
same hand-over.

    PLAN       step B | do B | connector B | hops ahead B | ahead I | hops back B | back I
    MOVE       step B | pitch B | yaw B | over H (10 ms) | hops ahead B | ahead I
               | hops back B | back I | wait f (s, from the frame's arrival)
    PLAN_DONE  step B | ok B | hops back B | back I

Hops are packed two bits each, first hop in the lowest bits (at most 16 each way).
"""

import struct

from .actions import NOTE, TIMER, UNDOCK
from .guidance import Guide
from .motion import Ramp
from .registry import K_MOVE, K_PLAN, K_PLAN_DONE, SLOT_PLAN, next_token, timer_key

DO_UNDOCK = 0
DO_DOCK = 1
DO_MOVE = 2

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
SUPERSEDED = 3  # the component agreed on another task than the plan's
EVENT_NAMES = ("begin", "outcome", "deadline", "superseded")
# fmt: off
TRANSITIONS = (
    # state     event     guard (in words)                         action        next
    (NO_PLAN,  BEGIN,    "",                                      "next_step",  (STEP_OUT,)),
    (STEP_OUT, OUTCOME,  "ok, and outcomes of the step still out", "nothing",   (STEP_OUT,)),
    (STEP_OUT, OUTCOME,  "ok, and steps remain",                  "next_step",  (STEP_OUT,)),
    (STEP_OUT, OUTCOME,  "ok, the last step: plan_done",           "hand_over",  (NO_PLAN,)),
    (STEP_OUT, OUTCOME,  "failed: plan_failed",                    "hand_over",  (NO_PLAN,)),
    (STEP_OUT, OUTCOME,  "an outcome of another step",             "nothing",    (STEP_OUT,)),
    (STEP_OUT, STEP_DUE, "the step was never confirmed",           "hand_over",  (NO_PLAN,)),
    (STEP_OUT, SUPERSEDED, "another task won: plan_superseded",     "abandon",    (NO_PLAN,)),
    (NO_PLAN,  OUTCOME,  "(a late outcome)",                       "nothing",    (NO_PLAN,)),
    (NO_PLAN,  STEP_DUE, "(a stale deadline)",                     "nothing",    (NO_PLAN,)),
    (NO_PLAN,  SUPERSEDED, "(stops this module's part, if any)",    "abandon",    (NO_PLAN,)),
)
# fmt: on
WHY = {
    "next_step": "send the next step along its path (PLAN), arm its deadline",
    "hand_over": "take up the task that follows the plan (a newer negotiation)",
    "abandon": "stop this module's motion and guided dock; the origin drops its steps",
    "nothing": "",
}

_PLAN = ">BBBBIBI"
_MOVE = ">BBBHBIBIf"
_DONE = ">BBBI"
PLAN_SIZE = struct.calcsize(_PLAN)
MOVE_SIZE = struct.calcsize(_MOVE)
DONE_SIZE = struct.calcsize(_DONE)
_WAIT_SIZE = 4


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


def encode_move(step, pitch, yaw, over, ahead, back):
    """A MOVE; its wait is stamped as it leaves (stamp_wait)."""
    cs = int(over * 100 + 0.5)
    cs = cs if cs < 65535 else 65535
    return struct.pack(_MOVE, step, pitch, yaw, cs, ahead[0], ahead[1], back[0], back[1], 0.0)


def decode_move(b):
    if len(b) != MOVE_SIZE:
        return None
    step, pitch, yaw, cs, na, va, nb, vb, wait = struct.unpack(_MOVE, b)
    return step, pitch, yaw, cs / 100.0, (na, va), (nb, vb), wait


def stamp_wait(payload, wait):
    """A MOVE's payload with its wait (seconds from its arrival to the start) set."""
    return payload[:-_WAIT_SIZE] + struct.pack(">f", wait)


def encode_done(step, ok, back):
    return struct.pack(_DONE, step, 1 if ok else 0, back[0], back[1])


def decode_done(b):
    if len(b) != DONE_SIZE:
        return None
    step, ok, nb, vb = struct.unpack(_DONE, b)
    return step, ok == 1, (nb, vb)


class Plan:
    """The initiator's side (steps in flight) and any module's part as router or actor."""

    __slots__ = (
        "ctl",
        "steps",
        "index",
        "then",
        "priority",
        "token",
        "awaiting",
        "acting",
        "letting_go",
        "start",
        "ramp",
        "guide",
    )

    def __init__(self, ctl):
        self.ctl = ctl
        self.steps = ()
        self.index = -1
        self.then = 0
        self.priority = 0
        self.token = 0
        self.awaiting = 0  # outcomes of the current step still to come back
        self.acting = None  # (step, connector, way back) of the step this module carries out
        self.letting_go = -1  # a connector to undock once our reply has crossed it
        # the local start time of the last motion that passed through or reached here (for
        # the wait of the MOVEs it sends on)
        self.start = 0.0
        self.ramp = None  # this module's joint motion (motion.py), made on first use
        self.guide = None  # its guided dock (guidance.py), made on first use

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
        step = self.steps[self.index]
        key = timer_key(self.token, SLOT_PLAN)
        if step[2] == DO_MOVE:
            poses, over = step[0], step[1]
            far = 0
            for pose in poses:
                far = len(pose[0]) if len(pose[0]) > far else far
            # Every module starts when the farthest can have heard (a retry each hop).
            self.start = now + 2 * (far + 1) * self.ctl.hop_time(MOVE_SIZE)
            # the deadline counts from the motion's end: a long motion is not a lost step
            out.append((TIMER, key, self.start - now + over + self.ctl.p.step_timeout))
            self.awaiting = len(poses)
            for path, pitch, yaw in poses:
                self._arrive_move(now, self.index, pitch, yaw, over, pack_hops(path), (0, 0), out)
            return
        out.append((TIMER, key, self.ctl.p.step_timeout))
        path, connector, do = step
        self.awaiting = 1
        self._arrive(now, self.index, do, connector, pack_hops(path), (0, 0), out)

    def abandon(self, now, out):
        """Another task than the plan's won the negotiation: this module drops its part
        (its motion, its guided dock, an undock still to come) and, at the origin, the
        steps not yet done (note plan_superseded; no hand-over: the winner runs)."""
        if self.ramp is not None:
            self.ramp.stop()
        if self.guide is not None:
            self.guide.stop()
        self.acting = None
        self.letting_go = -1
        if self.steps:
            out.append((NOTE, "plan_superseded", self.index))
            self.steps = ()  # its deadline finds no plan: stale
            self.index = -1

    def on_timer(self, now, token, out):
        """The current step's deadline (STEP_DUE): never confirmed, the plan ends."""
        if token == self.token and self.steps:
            self._next(now, False, out)  # the step was never confirmed

    def _confirmed(self, now, step, ok, out):
        if self.steps and step == self.index:
            self.awaiting -= 1
            if not ok or self.awaiting <= 0:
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
        if do == DO_DOCK:
            if self.guide is None:
                self.guide = Guide(self.ctl)
            self.guide.begin(now, connector, self._guided, out)
            return
        out.append((UNDOCK, connector, None))

    def _guided(self, now, ok, out):
        """Our guided dock is over."""
        acting = self.acting
        self.acting = None
        if acting is not None:
            self._reply(now, acting[0], ok, acting[2], out)

    # -- joint motions -----------------------------------------------------------------
    def on_move(self, now, c, step, pitch, yaw, over, ahead, back, wait, out):
        """A motion's pose arrived on c (its start `wait` seconds from now)."""
        self.start = now + wait
        self._arrive_move(now, step, pitch, yaw, over, ahead, push_hop(back[0], back[1], c), out)

    def _arrive_move(self, now, step, pitch, yaw, over, ahead, back, out):
        """Pass a pose on along its path, or move to it here (from self.start)."""
        if ahead[0] > 0:  # pass it on; link_stamp writes the wait as it leaves
            hop, n, v = pop_hop(ahead[0], ahead[1])
            self.ctl.send_message(
                now, hop, K_MOVE, encode_move(step, pitch, yaw, over, (n, v), back), out
            )
            return
        if self.ramp is None:
            self.ramp = Ramp(self.ctl)
        self.ctl.posed = True
        out.append((NOTE, "motion", (step, pitch, yaw, over)))

        def moved(now, out):
            self._reply(now, step, True, back, out)

        self.ramp.run(now, self.start, over, pitch, yaw, moved, out)

    def move_wait(self, now, transit):
        """The wait a MOVE leaving now carries: from its arrival to the motion's start."""
        wait = self.start - now - transit
        return wait if wait > 0.0 else 0.0

    def on_ramp_timer(self, now, token, out):
        if self.ramp is not None:
            self.ramp.on_timer(now, token, out)

    def sensed(self, now, c, reading, out):
        """A reading of c's docking receiver (guided docking)."""
        if self.guide is not None:
            self.guide.sensed(now, c, reading, out)

    def delivered(self, now, c, kind, out):
        """A frame of ours crossed c: if it was that confirmation, let go now."""
        if kind == K_PLAN_DONE and c == self.letting_go:
            self.letting_go = -1
            out.append((UNDOCK, c, None))

    def docked(self, now, c, ok, out):
        """The host carried out our DOCK or UNDOCK on c."""
        if self.guide is not None and self.guide.latched(now, c, ok, out):
            return
        acting = self.acting
        if acting is None or acting[1] != c:
            return
        self.acting = None
        self._reply(now, acting[0], ok, acting[2], out)

    def on_done(self, now, c, step, ok, back, out):
        """A step's outcome arrived on its way back: pass it on, or take it (the origin)."""
        self._reply(now, step, ok, back, out)

    def _reply(self, now, step, ok, back, out):
        if back[0] == 0:  # we are the initiator
            self._confirmed(now, step, ok, out)
            return
        hop, n, v = pop_hop(back[0], back[1])
        self.ctl.send_message(now, hop, K_PLAN_DONE, encode_done(step, ok, (n, v)), out)

"""The handshake link layer of one module: a state machine per connector, as one table.

CONRO's IR link (the paper's Figure 2), with an acknowledgement so that loss is noticed:

    sender                                   receiver
    IDLE --raise line (A)--> REQ  ........>  IDLE --sees High, raises line (B)--> ANS
    REQ  --sees High (B): drops line (C), data after T3 (D)--> ACKW
                                    ...frame...> ANS --good frame: drop line--> IDLE
    ACKW --sees the receiver's line fall after the last byte: delivered--> IDLE

The preparation time T3 is carried out by the host's serial port: a SEND action means "the
line is down; start the data T3 from now", which spares a timer per message.  The sender's
T1 timer doubles as its acknowledgement deadline whenever the frame ends inside T1.

Every (state, event) the machine accepts is a row of TRANSITIONS below, with its guard, its
action and the states it may lead to; the Link dispatches through that table and nothing
else, and docs/protocol.md's diagram is drawn from it.  An event with no row is illegal:
it is counted (Link.illegal), reported (NOTE illegal) and changes nothing.

State lives in small per-connector arrays (C arrays in the compiled build, link.pxd: read
them through fields(), words() and times()), and the whole object is made on a module's
first communication: a module that only probes carries none of it.
"""

from array import array

from .actions import LINE, NOTE, SEND, TIMER
from .registry import next_token, timer_key
from .wire import MAX_FRAME, OVERHEAD, decode_frame, encode_frame

# -- states ---------------------------------------------------------------------------------
IDLE = 0  # nothing under way
REQ = 1  # sender: line raised, waiting for the receiver's High (T1)
ACKW = 2  # sender: line dropped, frame going out after T3, waiting for the line to fall
ANS = 3  # receiver: answered High, waiting for the frame (T2)
BACKOFF = 4  # waiting a (random) moment before the next try, or to give the other a turn
STATE_NAMES = ("IDLE", "REQ", "ACKW", "ANS", "BACKOFF")

# -- events ---------------------------------------------------------------------------------
UP = 0  # the neighbour's line rose
DOWN = 1  # the neighbour's line fell
FRAME = 2  # a good frame arrived
TIMER_DUE = 3  # the connector's current timer fired (a replaced one is no event)
SEND_QUEUED = 4  # a frame was queued from above
EVENT_NAMES = ("line up", "line down", "frame", "timer", "send")

# fmt: off
TRANSITIONS = (
    # state    event        guard               action        next states
    (IDLE,    UP,          None,               "answer",     (ANS,)),
    (IDLE,    DOWN,        None,               "nothing",    (IDLE,)),
    (IDLE,    FRAME,       None,               "take",       (IDLE,)),
    (IDLE,    SEND_QUEUED, None,               "request",    (REQ, ANS)),
    (REQ,     UP,          None,               "transmit",   (ACKW,)),
    (REQ,     DOWN,        None,               "nothing",    (REQ,)),
    (REQ,     FRAME,       None,               "take",       (REQ,)),
    (REQ,     TIMER_DUE,   None,               "absent",     (IDLE,)),
    (REQ,     SEND_QUEUED, None,               "nothing",    (REQ,)),
    (ACKW,    UP,          None,               "nothing",    (ACKW,)),
    (ACKW,    DOWN,        "after_last_byte",  "delivered",  (IDLE, REQ, ANS, BACKOFF)),
    (ACKW,    DOWN,        None,               "nothing",    (ACKW,)),
    (ACKW,    FRAME,       None,               "take",       (ACKW,)),
    (ACKW,    TIMER_DUE,   None,               "retry",      (BACKOFF,)),
    (ACKW,    SEND_QUEUED, None,               "nothing",    (ACKW,)),
    (ANS,     UP,          None,               "nothing",    (ANS,)),
    (ANS,     DOWN,        None,               "nothing",    (ANS,)),
    (ANS,     FRAME,       None,               "acknowledge", (IDLE, REQ, ANS)),
    (ANS,     TIMER_DUE,   "line_held_dead",   "absent",     (IDLE,)),
    (ANS,     TIMER_DUE,   None,               "wait_out",   (BACKOFF,)),
    (ANS,     SEND_QUEUED, None,               "nothing",    (ANS,)),
    (BACKOFF, UP,          None,               "answer",     (ANS,)),
    (BACKOFF, DOWN,        None,               "nothing",    (BACKOFF,)),
    (BACKOFF, FRAME,       None,               "take",       (BACKOFF,)),
    (BACKOFF, TIMER_DUE,   None,               "resume",     (IDLE, REQ, ANS)),
    (BACKOFF, SEND_QUEUED, None,               "nothing",    (BACKOFF,)),
)
# fmt: on
WHY = {
    "answer": "the neighbour asks to send: answer it (B), wait T2 + the longest frame",
    "request": "raise our line (A), wait T1 for the answer; answer first if it is asking",
    "transmit": "answered: drop the line (C), the frame leaves T3 later (D)",
    "take": "a frame we did not answer for (requests crossed): keep it, no acknowledgement",
    "absent": "nobody answered (T1), or a line held High brings no data: the neighbour is gone",
    "delivered": "the line fell after our last byte: the acknowledgement",
    "retry": "no acknowledgement: back off at random, try again (give up after max_tries)",
    "acknowledge": "the frame we waited for: drop our line (the acknowledgement)",
    "wait_out": "no data within T2: drop the line, back off before answering again",
    "resume": "the wait is over: answer a raised line, or send what is queued",
    "nothing": "(only the line level is noted)",
}

GUARDS = {
    "after_last_byte": "after our last byte (less half of T3, for drift)",
    "line_held_dead": "the line still High after max_tries answers brought no data",
}

TAG_NONE = 255  # rx tag before any frame was delivered: every first frame is new
TX_FRESH = 2  # tx tag bit: the next frame is the first after (re)finding the link

# Offsets of the per-connector fields in Link.b (bytes), Link.h (16 bits), Link.t (times)
STATE = 0  # the connector's state (above)
LINE_IN = 4  # the neighbour's line level
TX_TAG = 8  # our next frame's tag: sequence bit | TX_FRESH
RX_TAG = 12  # the tag of the last frame delivered up (TAG_NONE: none yet)
TX_TRIES = 16  # tries of the frame we send
RX_TRIES = 20  # answers in a row that brought no data (T2)
TOKEN = 0  # h: the token of the connector's latest timer
RX_SIG = 4  # h: the signature of the last frame delivered up (0: none yet)
DUE = 0  # t: local time the latest timer fires
FRAME_END = 4  # t: local time our frame's last byte leaves

# The LINE actions, one shared tuple each (four a frame: no tuple made, no number boxed)
_RAISE = tuple((LINE, c, 1) for c in range(4))
_DROP = tuple((LINE, c, 0) for c in range(4))

# What a new Link's three arrays start as (it takes copies): every connector IDLE, its
# next frame fresh, nothing delivered yet; no timer, no token, no signature.
_NEW_B = bytearray(6 * 4)
for _c in range(4):
    _NEW_B[TX_TAG + _c] = TX_FRESH
    _NEW_B[RX_TAG + _c] = TAG_NONE
_NEW_H = array("H", (0,) * 8)
_NEW_T = array("d", (0.0,) * 8)


class Link:
    """Per-connector handshake machines of one module.

    `up` is the owning controller; the link layer calls back into it:
    up.link_evidence(now, c)          the neighbour on c showed it is there
    up.link_signed(c, sig)            a frame on c carried the sender's link signature sig
    up.link_delivered(now, c, k)      a frame of kind k we sent on c was acknowledged
    up.link_received(now, c, k, p)    a new frame of kind k with payload p arrived on c
    up.link_absent(now, c)            nobody answered on c (T1)
    up.link_retry(now, c, k)          a frame of kind k on c went unacknowledged; it goes again
    up.link_gave_up(now, c, k)        a frame of kind k was lost max_tries times
    up.link_bad_frame(now, c)         a frame on c did not decode
    up.link_stamp(now, k, p, transit) the payload p of kind k as it leaves now (time fields)
    `rng` is the module's generator (the random back-offs); `sigs` our link signatures.
    """

    __slots__ = ("up", "p", "rng", "sigs", "b", "h", "t", "queue", "illegal")

    def __init__(self, up, params, sigs, rng):
        self.up = up
        self.p = params
        self.rng = rng
        self.sigs = sigs  # our link signature on each connector, sent in every frame
        # Per connector c, in three small arrays (a module's link layer costs a few hundred
        # bytes): b[STATE + c] etc. (the offsets below), h[TOKEN + c], h[RX_SIG + c],
        # t[DUE + c], t[FRAME_END + c].
        # (copies of ready ones: a link is made on each module's first communication)
        self.b = _NEW_B[:]
        self.h = _NEW_H[:]
        self.t = _NEW_T[:]
        self.queue = None  # per connector: None or a list of (kind, payload)
        self.illegal = 0  # events the table has no row for

    # -- from above ------------------------------------------------------------------------
    def send(self, now, c, kind, payload, out):
        """Queue a frame of `kind` on c; a handshake starts if the connector is idle."""
        q = self.queue
        if q is None:
            q = self.queue = [None, None, None, None]
        if q[c] is None:
            q[c] = [(kind, payload)]
        else:
            q[c].append((kind, payload))
        self._fire(now, c, SEND_QUEUED, out)

    def busy_mask(self):
        """Connectors in the middle of a handshake, as a mask."""
        b = self.b
        return (1 if b[0] else 0) | (2 if b[1] else 0) | (4 if b[2] else 0) | (8 if b[3] else 0)

    # readable views for tests and tools
    def state(self, c):
        return self.b[STATE + c]

    def fields(self):
        """b as a list: per connector c, [STATE + c] its state, [LINE_IN + c] the
        neighbour's line, [TX_TAG + c], [RX_TAG + c], [TX_TRIES + c], [RX_TRIES + c]."""
        return [self.b[k] for k in range(24)]

    def set_field(self, k, value):
        """Set b[k] (tests and tools: a state the machine would take several frames to
        reach)."""
        self.b[k] = value

    def words(self):
        """h as a list: [TOKEN + c] each connector's timer token, [RX_SIG + c] the
        signature of its last frame delivered up."""
        return [self.h[k] for k in range(8)]

    def times(self):
        """t as a list: [DUE + c] when each connector's timer fires, [FRAME_END + c] when
        its frame's last byte leaves (local times)."""
        return [self.t[k] for k in range(8)]

    def reset(self, c, out):
        """Forget everything on c (the connector was found inactive)."""
        if self.b[c] != IDLE:
            out.append(_DROP[c])
        self.b[c] = IDLE
        self.h[c] = next_token(self.h[c])  # any timer of c is stale now
        self.b[LINE_IN + c] = 0
        self._drop_queue(c)
        self.b[RX_TRIES + c] = 0
        # Keep the sequence bit: the neighbour may not have noticed the break, and the fresh
        # bit alone would not tell our next frame from the last one it took.
        self.b[TX_TAG + c] = (self.b[TX_TAG + c] & 1) | TX_FRESH
        self.b[RX_TAG + c] = TAG_NONE
        self.h[RX_SIG + c] = 0

    # -- from the host ---------------------------------------------------------------------
    def on_line(self, now, c, level, out):
        """The neighbour's line on c changed to `level`."""
        self.b[LINE_IN + c] = level
        self._fire(now, c, UP if level else DOWN, out)

    def on_frame(self, now, c, data, out):
        """A frame arrived on c: a bad one is counted; a good one is evidence, is
        acknowledged if we answered for it, and is handed up unless it is a copy."""
        got = decode_frame(data)
        if got is None:
            self.up.link_bad_frame(now, c)
            return
        kind, seq, fresh, sig, payload = got
        self.up.link_evidence(now, c)
        self.up.link_signed(c, sig)
        self._fire(now, c, FRAME, out)
        # A copy repeats the tag of the last frame delivered from the same sender; a frame
        # signed by another sender (a hot swap) is new whatever its tag.
        tag = seq | (fresh << 1)
        if tag != self.b[RX_TAG + c] or sig != self.h[RX_SIG + c]:
            self.b[RX_TAG + c] = tag
            self.h[RX_SIG + c] = sig
            self.up.link_received(now, c, kind, payload)

    def on_timer(self, now, c, token, out):
        """Connector c's timer with `token` fired; one it has since replaced is ignored."""
        if self.armed(c, token):
            self._fire(now, c, TIMER_DUE, out)

    def armed(self, c, token):
        """Whether the timer with `token` is connector c's current one (on_timer acts on
        it); a replaced one is not."""
        return token == self.h[c]

    # -- the machine -------------------------------------------------------------------------
    def _fire(self, now, c, event, out):
        """Dispatch `event` on connector c through CELLS: the first row whose guard holds
        acts; an event with no row is counted and noted as illegal."""
        state = self.b[c]
        cell = CELLS[state * _EVENTS + event]
        if type(cell) is int:  # one row, no guard: its action
            self._act(cell, now, c, out)
            return
        for guard, action in cell:  # guarded rows in order, the unguarded one last
            if guard == NO_GUARD or self._guard(guard, now, c):
                self._act(action, now, c, out)
                return
        self.illegal += 1
        out.append((NOTE, "illegal", ("link", c, state, event)))

    def _guard(self, guard, now, c):
        """The guard numbered `guard` (its index in GUARD_NAMES)."""
        if guard == G_AFTER_LAST_BYTE:
            return self._after_last_byte(now, c)
        return self._line_held_dead(now, c)

    def _act(self, action, now, c, out):
        """The action numbered `action` (its index in ACTION_NAMES).  The table holds
        numbers, not the methods: the compiled build calls each method directly, where a
        method taken from the table would be a Python call (most frequent first)."""
        if action == A_NOTHING:
            return
        if action == A_ANSWER:
            self._answer(now, c, out)
        elif action == A_TRANSMIT:
            self._transmit(now, c, out)
        elif action == A_ACKNOWLEDGE:
            self._acknowledge(now, c, out)
        elif action == A_DELIVERED:
            self._delivered(now, c, out)
        elif action == A_REQUEST:
            self._request(now, c, out)
        elif action == A_TAKE:
            self._take(now, c, out)
        elif action == A_RESUME:
            self._resume(now, c, out)
        elif action == A_ABSENT:
            self._absent(now, c, out)
        elif action == A_RETRY:
            self._retry(now, c, out)
        else:  # A_WAIT_OUT
            self._wait_out(now, c, out)

    # guards
    def _after_last_byte(self, now, c):
        """Guard: the receiver's line fell after our frame's last byte (an acknowledgement)."""
        # A fall long before our last byte is no acknowledgement: it is the other module's
        # point C, both having requested at once.  (Half of T3 absorbs the clocks' drift.)
        return now >= self.t[FRAME_END + c] - 0.5 * self.p.t3

    def _line_held_dead(self, now, c):
        """Guard: the neighbour's line stays High through max_tries answers without data."""
        # The answers to a line held High keep bringing no data: the neighbour is broken.
        return self.b[RX_TRIES + c] + 1 >= self.p.max_tries and self.b[LINE_IN + c]

    # actions
    def _nothing(self, now, c, out):
        """Row action: the event changes nothing in this state."""
        pass

    def _answer(self, now, c, out):
        """IDLE, line up: the neighbour asks to send; answer it (B) and wait T2 for its
        frame."""
        self.up.link_evidence(now, c)
        self._answer_pending(now, c, out)

    def _request(self, now, c, out):
        """IDLE, a frame queued: raise our line (A) and wait T1 for the answer."""
        # Start a send, unless the neighbour is already asking to send to us: answer it
        # first; our own frame waits in the queue.
        if self.b[LINE_IN + c]:
            self._answer_pending(now, c, out)
            return
        self.b[c] = REQ
        out.append(_RAISE[c])
        self._timer(now, c, self.p.t1, out)

    def _answer_pending(self, now, c, out):
        """Answer a raised line (B); also one that rose while we could not take it."""
        self.b[c] = ANS
        out.append(_RAISE[c])
        # T2 runs to the first byte; the frame reaches us at its last byte.
        self._timer(now, c, self.p.t2 + self.p.frame_time(MAX_FRAME), out)

    def _transmit(self, now, c, out):
        """(B) seen: (C) drop the line, (D) the frame leaves T3 later; wait for the ack."""
        self.up.link_evidence(now, c)
        kind, payload = self.queue[c][0]
        p = self.p
        transit = p.t3 + p.frame_time(len(payload) + OVERHEAD)
        payload = self.up.link_stamp(now, kind, payload, transit)
        tx = self.b[TX_TAG + c]
        frame = encode_frame(kind, tx & 1, payload, tx >> 1, self.sigs[c])
        self.b[c] = ACKW
        out.append(_DROP[c])
        out.append((SEND, c, frame))
        end = now + p.t3 + p.frame_time(len(frame))
        self.t[FRAME_END + c] = end
        # The receiver's line falls one poll after the last byte; allow a few.
        deadline = end + 4 * p.bit
        if deadline > self.t[c]:
            self._timer(now, c, deadline - now, out)
        # else the T1 timer, still armed, fires later and serves as the ack deadline.

    def _take(self, now, c, out):
        """A frame we did not answer for (both requested at once and it crossed ours):
        on_frame hands it up; no acknowledgement is possible."""

    def _absent(self, now, c, out):
        """Nobody answered within T1 (REQ), or a line held High brings no data (ANS): the
        neighbour is gone; drop the queue and tell the module."""
        out.append(_DROP[c])
        self.b[c] = IDLE
        self._drop_queue(c)
        self.up.link_absent(now, c)

    def _delivered(self, now, c, out):
        """ACKW, the receiver's line fell after our last byte: the frame is delivered."""
        self.up.link_evidence(now, c)
        self.b[TX_TRIES + c] = 0
        self.b[TX_TAG + c] = (self.b[TX_TAG + c] & 1) ^ 1
        kind = self._pop(c)
        self.h[c] = next_token(self.h[c])  # forget the ack timer
        self.up.link_delivered(now, c, kind)
        if self.queue is not None and self.queue[c] and not self.b[LINE_IN + c]:
            # More to send: the receiver has the first turn (it may have an answer queued
            # and request at this very instant: both would take the other's High for an
            # answer and collide).  Wait T3 for its request.
            self.b[c] = BACKOFF
            self._timer(now, c, self.p.t3, out)
        else:
            self._resume(now, c, out)

    def _retry(self, now, c, out):
        """A frame went unacknowledged: try again after a back-off, or give it up after
        max_tries."""
        n = self.b[TX_TRIES + c] + 1
        if n >= self.p.max_tries:
            kind = self._pop(c)
            self.b[TX_TRIES + c] = 0
            self.up.link_gave_up(now, c, kind)
        else:
            self.b[TX_TRIES + c] = n
            self.up.link_retry(now, c, self.queue[c][0][0])
        # Back off either way: the receiver may still hold its line High for the frame it
        # never got, and would be taken for a neighbour asking to send.  Long enough for
        # its T2 to run out, random so that two modules that collided do not collide again.
        self.b[c] = BACKOFF
        p = self.p
        self._timer(now, c, p.t2 + p.frame_time(MAX_FRAME) + p.t1 * self.rng.uniform(), out)

    def _acknowledge(self, now, c, out):
        """ANS, a good frame: drop our line, which acknowledges it, and resume."""
        self.b[RX_TRIES + c] = 0
        out.append(_DROP[c])  # acknowledge
        self.h[c] = next_token(self.h[c])
        self._resume(now, c, out)

    def _wait_out(self, now, c, out):
        """ANS, T2 out without a frame: drop our line and back off a random moment."""
        out.append(_DROP[c])
        self.b[RX_TRIES + c] += 1
        # If the neighbour's line is still High it may be answering us in turn: wait a
        # random moment before answering it again, or the two could answer forever.
        self.b[c] = BACKOFF
        self._timer(now, c, self.p.t3 + self.p.t1 * self.rng.uniform(), out)

    def _resume(self, now, c, out):
        """Back to IDLE: answer a line raised meanwhile, or send what is queued."""
        self.b[c] = IDLE
        if self.b[LINE_IN + c]:
            self._answer_pending(now, c, out)  # an edge we could not take while busy
        elif self.queue is not None and self.queue[c]:  # None or empty: nothing to send
            self._request(now, c, out)

    # helpers
    def _timer(self, now, c, delay, out):
        """Arm connector c's one timer `delay` from now (a new token replaces the old)."""
        t = next_token(self.h[c])
        self.h[c] = t
        self.t[c] = now + delay
        out.append((TIMER, timer_key(t, c), delay))

    def _pop(self, c):
        """Drop the frame at the head of c's queue (it is done); returns its kind."""
        queue = self.queue
        q = queue[c]
        kind = q.pop(0)[0]
        if not q:
            queue[c] = None
            if queue[0] is None and queue[1] is None and queue[2] is None and queue[3] is None:
                self.queue = None  # the common case after a burst: nothing left anywhere
        return kind

    def _drop_queue(self, c):
        """Forget what was queued on c (its neighbour is gone)."""
        if self.queue is not None:
            self.queue[c] = None
        self.b[TX_TRIES + c] = 0


_EVENTS = len(EVENT_NAMES)

# The table's guards and actions by number (Link._guard and Link._act go by these).
GUARD_NAMES = ("after_last_byte", "line_held_dead")
NO_GUARD = -1
G_AFTER_LAST_BYTE = 0
G_LINE_HELD_DEAD = 1
ACTION_NAMES = (
    "nothing",
    "answer",
    "transmit",
    "acknowledge",
    "delivered",
    "request",
    "take",
    "resume",
    "absent",
    "retry",
    "wait_out",
)
A_NOTHING = 0
A_ANSWER = 1
A_TRANSMIT = 2
A_ACKNOWLEDGE = 3
A_DELIVERED = 4
A_REQUEST = 5
A_TAKE = 6
A_RESUME = 7
A_ABSENT = 8
A_RETRY = 9
A_WAIT_OUT = 10


def _compile():
    """TRANSITIONS as a flat tuple indexed by state * events + event: the action number of
    a cell with one unguarded row, else its rows as (guard, action) number pairs, the
    guard NO_GUARD for none (no rows: illegal)."""
    cells = [[] for _ in range(len(STATE_NAMES) * _EVENTS)]
    for state, event, guard, action, _ in TRANSITIONS:
        g = NO_GUARD if guard is None else GUARD_NAMES.index(guard)
        cells[state * _EVENTS + event].append((g, ACTION_NAMES.index(action)))
    return tuple(c[0][1] if len(c) == 1 and c[0][0] == NO_GUARD else tuple(c) for c in cells)


CELLS = _compile()

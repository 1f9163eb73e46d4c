"""The handshake link layer of one module: a state machine per connector.

CONRO's IR link (the paper's Figure 2), with an acknowledgement so that loss is noticed:

    sender                                   receiver
    IDLE --raise line (A)--> REQ  ........>  IDLE --sees High, raises line (B)--> ANS
    REQ  --sees High (B), drops line (C)--> PREP
    PREP --after T3: data (D)-------------> ACKW ...frame...> ANS --good frame: drop line--> IDLE
    ACKW --sees the receiver's line fall: delivered--> IDLE

    T1: REQ with no answer  -> the neighbour is absent; the connector is inactive.
    T2: ANS with no data    -> give up receiving (the sender will notice the missing ack).
    ACKW with no line fall  -> the frame was lost: send it again after a random back-off,
                               at most MAX_TRIES times.  The neighbour is still there.

A one-bit sequence number in every frame lets the receiver drop a copy it already
delivered (when two modules request at the same instant each takes the other's High for an
answer; both frames arrive, neither is acknowledged, both are sent again).

State lives in small per-connector lists instead of one object per connector: a module
that only probes carries four ints, and a million modules fit in memory.
"""

from .actions import LINE, SEND, SLOTS, TIMER
from .wire import MAX_FRAME, decode_frame, encode_frame

IDLE = 0
REQ = 1  # sender: line raised, waiting for the receiver's High (T1)
PREP = 2  # sender: answer seen, line dropped, preparation time T3
ACKW = 3  # sender: frame on the wire, waiting for the receiver's line to fall
ANS = 4  # receiver: answered High, waiting for the frame (T2)
BACKOFF = 5  # sender: a try failed; waits a random time before the next

STATE_NAMES = ("idle", "req", "prep", "ackw", "ans", "backoff")

MAX_TRIES = 16  # 0.3 loss loses a message this often: 4e-9


class Link:
    """Per-connector handshake machines of one module.

    `up` is the owning controller; the link layer calls back into it:
    up.link_evidence(now, c)          the neighbour on c showed it is there
    up.link_delivered(now, c)         a frame we sent on c was acknowledged
    up.link_received(now, c, k, p)    a new frame of kind k with payload p arrived on c
    up.link_absent(now, c)            nobody answered on c (T1)
    up.link_retry(now, c)             a frame on c went unacknowledged; it will be sent again
    up.link_gave_up(now, c, k)        a frame of kind k was lost MAX_TRIES times
    up.link_bad_frame(now, c)         a frame on c did not decode
    """

    __slots__ = ("up", "p", "st", "level", "token", "queue", "txseq", "rxseq", "tries")

    def __init__(self, up, params):
        self.up = up
        self.p = params
        self.st = [IDLE, IDLE, IDLE, IDLE]
        self.level = [0, 0, 0, 0]  # incoming line level seen on each connector
        self.token = [0, 0, 0, 0]
        self.queue = None  # per-connector lists of (kind, payload), made on first send
        self.txseq = [2, 2, 2, 2]  # bit 0: sequence bit; bit 1: next frame is fresh
        self.rxseq = [-1, -1, -1, -1]  # seq | fresh << 1 of the last frame delivered up
        self.tries = [0, 0, 0, 0]

    # -- helpers -----------------------------------------------------------------------
    def busy(self, c):
        return self.st[c] != IDLE

    def pending(self, c):
        q = self.queue
        return 0 if q is None else len(q[c])

    def _timer(self, out, c, delay):
        t = self.token[c] + 1
        self.token[c] = t
        out.append((TIMER, t * SLOTS + c, delay))

    def _request(self, out, c):
        # Start a send, unless the neighbour is already asking to send to us: answer it
        # first; our own frame waits in the queue.
        if self.level[c]:
            self._answer(out, c)
            return
        self.st[c] = REQ
        out.append((LINE, c, 1))
        self._timer(out, c, self.p.t1)

    def _answer(self, out, c):
        self.st[c] = ANS
        out.append((LINE, c, 1))
        # T2 runs to the first byte; the frame reaches us at its last byte.
        self._timer(out, c, self.p.t2 + self.p.frame_time(MAX_FRAME))

    def _idle(self, out, c):
        self.st[c] = IDLE
        if self.level[c]:
            self._answer(out, c)  # an edge we could not take while busy
        elif self.queue is not None and self.queue[c]:
            self._request(out, c)

    # -- from above --------------------------------------------------------------------
    def send(self, now, c, kind, payload, out):
        q = self.queue
        if q is None:
            q = self.queue = [[], [], [], []]
        q[c].append((kind, payload))
        if self.st[c] == IDLE:
            self._request(out, c)

    def drop_queue(self, c):
        if self.queue is not None:
            self.queue[c] = []
        self.tries[c] = 0

    # -- from the host -----------------------------------------------------------------
    def on_line(self, now, c, level, out):
        self.level[c] = level
        st = self.st[c]
        if level:
            if st == REQ:  # (B) the receiver answered
                self.up.link_evidence(now, c)
                self.st[c] = PREP
                out.append((LINE, c, 0))  # (C)
                self._timer(out, c, self.p.t3)
            elif st == IDLE or st == BACKOFF:  # the neighbour wants to send to us
                self.up.link_evidence(now, c)
                self._answer(out, c)
        elif st == ACKW:  # the receiver dropped its line: it has the frame
            self.up.link_evidence(now, c)
            self.tries[c] = 0
            self.txseq[c] = (self.txseq[c] & 1) ^ 1
            kind = self.queue[c].pop(0)[0]
            self.token[c] += 1  # forget the ack timer
            self.up.link_delivered(now, c, kind)
            self._idle(out, c)

    def on_frame(self, now, c, data, out):
        got = decode_frame(data)
        if got is None:
            self.up.link_bad_frame(now, c)
            return
        kind, seq, fresh, payload = got
        self.up.link_evidence(now, c)
        if self.st[c] == ANS:
            out.append((LINE, c, 0))  # acknowledge
            self.token[c] += 1
            self._idle(out, c)
        # else: both sides requested at once and this frame crossed ours; no ack is
        # possible, the sender will try again and we drop the copy below.
        tag = seq | (fresh << 1)
        if tag != self.rxseq[c]:
            self.rxseq[c] = tag
            self.up.link_received(now, c, kind, payload)

    def on_timer(self, now, c, token, out):
        if token != self.token[c]:
            return  # replaced by a later timer
        st = self.st[c]
        if st == REQ:  # T1: nobody there
            out.append((LINE, c, 0))
            self.st[c] = IDLE
            self.drop_queue(c)
            self.up.link_absent(now, c)
        elif st == PREP:  # (D) T3 is over: data
            kind, payload = self.queue[c][0]
            tx = self.txseq[c]
            frame = encode_frame(kind, tx & 1, payload, tx >> 1)
            self.st[c] = ACKW
            out.append((SEND, c, frame))
            # The receiver's line falls one poll after the last byte; allow a few.
            self._timer(out, c, self.p.frame_time(len(frame)) + self.p.t3 + 4 * self.p.bit)
        elif st == ACKW:  # no acknowledgement: the frame was lost
            n = self.tries[c] + 1
            if n >= MAX_TRIES:
                kind = self.queue[c].pop(0)[0]
                self.tries[c] = 0
                self.up.link_gave_up(now, c, kind)
                self._idle(out, c)
                return
            self.tries[c] = n
            self.up.link_retry(now, c)
            self.st[c] = BACKOFF
            # Long enough for the receiver's T2 to run out, random so that two modules
            # that collided do not collide again.
            p = self.p
            wait = p.t2 + p.frame_time(MAX_FRAME) + p.t1 * self.up.rng.uniform()
            self._timer(out, c, wait)
        elif st == ANS:  # T2: the data never came
            out.append((LINE, c, 0))
            self._idle(out, c)
        elif st == BACKOFF:
            self.st[c] = IDLE
            self._request(out, c)

    def reset(self, c, out):
        """Forget everything on c (the connector was found inactive)."""
        if self.st[c] != IDLE:
            out.append((LINE, c, 0))
        self.st[c] = IDLE
        self.token[c] += 1
        self.level[c] = 0
        self.drop_queue(c)
        self.txseq[c] = 2
        self.rxseq[c] = -1

"""Probing: the paper's Figure 5, GenerateProbe and CheckTopology, for one module, and the
machine that decides, connector by connector, whether a neighbour is there.

Every tick (a pulse spacing, `pulse_fraction` of a monitoring period, in local time):

* CheckTopology: a connector is *heard* if it showed evidence within the silence limit: a
  probing pulse, or communication (a handshake answered, a frame received or acknowledged).
  A connector heard becomes active at once.  An active connector that stays silent for the
  silence limit (one monitoring period without loss) becomes *suspect*: the controller
  probes it by communication, with a PING handshake.  If nobody answers within T1 it is
  inactive; an answer proves the neighbour is there and the silence was loss.
* GenerateProbe: a pulse on every inactive connector, and on every active one that has not
  communicated recently enough for the neighbour to count that as evidence.

Pulses leave every 0.8 period, so a live neighbour is never silent for a whole period (clock
drift is far below the 20 % margin); a cut is seen after at most one period of silence, one
tick and T1: 1.9 periods with the defaults.

Under loss the handshake lines are sound (only frames and pulses are lost), so a link is
declared gone only when a handshake fails, never on silence alone.  Each suspicion that an
answer refutes, and each gap between pulses of a live neighbour, counts the pulses loss took:
the module estimates the loss rate and widens its silence limit until loss alone makes a
connector suspect in at most `suspicion` of its checks.  A host may give a prior (the loss
the link was built for); the estimate only ever widens the limit beyond it.

Every pulse and frame is signed with the sender's link signature (its pulse code and
connector): a new signature on an active connector is a hot swap, reported at the next tick.
"""

from array import array

from .actions import NOTE, PROBE, TIMER
from .ports import MASK_COUNT
from .registry import TICK_KEY

NEVER = -1.0e30
NO_SIG = 0  # signatures are 4..65535 (codes 1..16383); 0: none heard on the connector yet
_NO_EVIDENCE = array("d", (NEVER,) * 8)  # what a new prober's last_ev starts as (a copy)
_NONE_HEARD = array("H", (NO_SIG,) * 4)  # and its heard
_NONE = ()

# -- one connector's machine ------------------------------------------------------------------
INACTIVE = 0  # no neighbour known
ACTIVE = 1  # a neighbour showed evidence within the silence limit
SUSPECT = 2  # active, but silent too long: a PING handshake settles it
STATE_NAMES = ("INACTIVE", "ACTIVE", "SUSPECT")

HEARD = 0  # at a tick: evidence within the silence limit
SILENT = 1  # at a tick: none
ANSWERED = 2  # a handshake was answered or a frame came (communication is evidence)
GONE = 3  # a handshake found nobody (T1), or a line held High never brought data
RESIGNED = 4  # at a tick: the connector's neighbour signed with another signature
EVENT_NAMES = ("heard", "silent", "answered", "gone", "new signature")

# fmt: off
TRANSITIONS = (
    # state     event     action      next state
    (INACTIVE, HEARD,    "appear",   ACTIVE),
    (INACTIVE, SILENT,   "nothing",  INACTIVE),
    (INACTIVE, ANSWERED, "nothing",  INACTIVE),
    (INACTIVE, GONE,     "forget",   INACTIVE),
    (ACTIVE,   HEARD,    "nothing",  ACTIVE),
    (ACTIVE,   SILENT,   "suspect",  SUSPECT),
    (ACTIVE,   ANSWERED, "nothing",  ACTIVE),
    (ACTIVE,   GONE,     "vanish",   INACTIVE),
    (ACTIVE,   RESIGNED, "swapped",  ACTIVE),
    (SUSPECT,  HEARD,    "nothing",  SUSPECT),
    (SUSPECT,  SILENT,   "nothing",  SUSPECT),
    (SUSPECT,  ANSWERED, "confirm",  ACTIVE),
    (SUSPECT,  GONE,     "vanish",   INACTIVE),
    (SUSPECT,  RESIGNED, "swapped",  SUSPECT),
)
# fmt: on
WHY = {
    "appear": "a new neighbour: the connector is active, the topology changed",
    "suspect": "silent beyond the silence limit: probe it by communication (PING)",
    "confirm": "the PING or a frame was answered: the silence was loss (counted)",
    "vanish": "nobody answered: the connector is inactive, the topology changed",
    "forget": "a handshake on an inactive connector failed: forget what was heard on it",
    "swapped": "another module is there now, with no gap: report it (FEATURE negotiates)",
    "nothing": "(nothing changes)",
}


class Prober:
    """Probing state of one module.  The controller feeds it evidence and ticks; it answers
    with what the tick must do (`check`): which connectors to PING and the new topology."""

    __slots__ = (
        "p",
        "topo",
        "suspect",
        "last_ev",
        "limit",
        "prior",
        "misses",
        "lost",
        "since",
        "lossy_gap",
        "fresh",
        "any_comm",
        "sigs",
        "heard",
        "swapped",
        "ticks",
        "alert",
        "illegal",
        "_ping",
        "_cache_mask",
        "_cache",
    )

    def __init__(self, params, code=1):
        p = self.p = params
        self.topo = 0  # bit c set: connector c is active (CurrentLocalTopology)
        self.suspect = 0  # bit c set: connector c is SUSPECT (a PING is under way)
        # Local times of the latest evidence and communication per connector; float arrays
        # hold no float objects, which halves the module's memory.
        # [c]: latest evidence on connector c; [4 + c]: latest communication on it.
        self.last_ev = _NO_EVIDENCE[:]  # (a copy of a ready array: no tuple to convert)
        self.prior = p.misses_needed(p.loss)
        self.misses = self.prior
        self.limit = p.silence_limit(self.misses)
        self.lost = 0  # pulses missed from live neighbours (estimate of loss) ...
        self.since = 0.0  # ... since this local time
        self.lossy_gap = p.lossy_gap * p.tick
        self.fresh = p.probe_period - p.tick - p.fresh_margin * p.probe_period
        self.any_comm = NEVER  # latest communication anywhere: lets the tick skip a loop
        # Every pulse and frame on connector c carries the link signature code << 2 | c
        # (the code is drawn at power-up: not unique, never an address); heard[c] is the
        # signature last heard on c.
        self.sigs = _signatures(code)
        self.heard = _NONE_HEARD[:]
        self.swapped = 0  # active connectors whose neighbour changed without a gap
        # Ticks done, counted up to settle_ticks; settle_ticks + 1 once the controller has
        # been told that probing settled.
        self.ticks = 0
        # Nonzero while the tick needs more than its fast path: not yet settled, or a swap.
        self.alert = 1
        self.illegal = 0  # events the table has no row for
        self._ping = 0  # what the machine asked for during a check: connectors to PING
        self._cache_mask = -1
        self._cache = None

    # -- evidence ------------------------------------------------------------------------
    def pulse(self, now, c, sig):
        """A probing pulse with the sender's link signature arrived on c.  Returns the
        (empty) actions of on_probe: what it learns waits for the next tick."""
        gap = now - self.last_ev[c]
        self.last_ev[c] = now
        if sig != self.heard[c]:
            self.hear(c, sig)
        # The gap since the last evidence, in pulse spacings, counts the pulses loss took
        # (a cut never counts: it ends in a failed handshake and resets last_ev).
        if gap > self.lossy_gap and self.topo >> c & 1:
            self.lost += int(gap / self.p.tick + 0.5) - 1
            self._reestimate(now)
        return _NONE

    def hear(self, c, sig):
        """The neighbour on c signed a pulse or a frame with `sig`."""
        heard = self.heard[c]
        if heard != sig:
            if heard != NO_SIG and self.topo >> c & 1:
                self.swapped |= 1 << c  # another module now: the next tick reports it
                self.alert = 1
            self.heard[c] = sig

    def answered(self, now, c, out):
        """A handshake on c was answered: evidence (ANSWERED).  Only a SUSPECT connector
        does anything with it (the table; tests/test_machine_tables.py checks it), so the
        others skip the dispatch: this runs at every handshake edge."""
        if self.suspect >> c & 1:
            self._step(now, c, ANSWERED, out)
        self.last_ev[c] = now

    def communicated(self, now, c):
        """A frame on c was received or acknowledged: evidence and communication."""
        ev = self.last_ev
        ev[c] = now
        ev[4 + c] = now
        self.any_comm = now

    def received(self, now, c, out):
        """A new frame arrived on c: ANSWERED, and communication."""
        if self.suspect >> c & 1:
            self._step(now, c, ANSWERED, out)
        self.communicated(now, c)

    def gone(self, now, c, out):
        """Nobody answered a handshake on c (GONE); returns whether it had been active."""
        was = self.topo >> c & 1
        self._step(now, c, GONE, out)
        return was

    # -- the periodic procedures ---------------------------------------------------------
    def tick(self, now, busy):
        """One tick: CheckTopology's evidence, then GenerateProbe.

        Returns (seen, actions): the mask of connectors with evidence inside the silence
        limit, and the tick's actions (PROBE mask, next TIMER) as one cached tuple per
        mask, so that a module that only probes allocates nothing.  `busy` masks the
        connectors in the middle of a handshake: no pulse is needed on them.  When `seen`
        differs from the topology, or `alert` is set, the controller calls check().
        """
        if self.ticks < self.p.settle_ticks:
            self.ticks += 1
        # CheckTopology
        limit = self.limit
        ev = self.last_ev
        seen = 0
        if now - ev[0] <= limit:
            seen = 1
        if now - ev[1] <= limit:
            seen |= 2
        if now - ev[2] <= limit:
            seen |= 4
        if now - ev[3] <= limit:
            seen |= 8
        # GenerateProbe: every inactive connector, and every active one whose last
        # communication is too old to count as evidence for the neighbour.
        mask = 15 & ~busy
        topo = self.topo
        if topo and now - self.any_comm < self.fresh:
            fresh = self.fresh
            for c in range(4):
                if topo >> c & 1 and now - ev[4 + c] < fresh:
                    mask &= ~(1 << c)
        if mask != self._cache_mask:
            self._cache_mask = mask
            timer = _tick_timer(self.p.tick)
            self._cache = ((PROBE, mask, self.sigs), timer) if mask else (timer,)
        return seen, self._cache

    def rest(self):
        """The host does the ticks on our behalf for a while (the simulator folds a quiet
        module's ticks): let go of the cached tick actions, made again at the next tick
        of our own (two tuples a module of a big robot's memory, while they wait)."""
        self._cache_mask = -1
        self._cache = None

    def check(self, now, seen, out):
        """The rest of CheckTopology, connector by connector through the table: returns
        (connectors to PING, connectors that appeared, connectors whose neighbour changed,
        whether probing settled at this tick)."""
        self._ping = 0
        before = self.topo
        swapped = self.swapped & before
        self.swapped = 0
        for c in range(4):
            self._step(now, c, HEARD if seen >> c & 1 else SILENT, out)
            if swapped >> c & 1:
                self._step(now, c, RESIGNED, out)
        settling = self.ticks == self.p.settle_ticks
        if settling:
            self.ticks += 1
        self.alert = 0 if self.ticks > self.p.settle_ticks else 1
        return self._ping, self.topo & ~before, swapped, settling

    @property
    def settled(self):
        """Whether probing has had time to find every neighbour (settle_ticks ticks)."""
        return self.ticks >= self.p.settle_ticks

    # -- readable views for tests and tools ------------------------------------------------
    def evidence(self):
        """The local times of the latest evidence on each connector, then of the latest
        communication on each (last_ev, as a list: NEVER for none)."""
        return [self.last_ev[k] for k in range(8)]

    def signatures(self):
        """The link signature last heard on each connector (NO_SIG: none yet)."""
        return [self.heard[c] for c in range(4)]

    # -- the machine -------------------------------------------------------------------------
    def state(self, c):
        """Connector c's state: INACTIVE, ACTIVE or SUSPECT."""
        if not self.topo >> c & 1:
            return INACTIVE
        return SUSPECT if self.suspect >> c & 1 else ACTIVE

    def _step(self, now, c, event, out):
        """Dispatch `event` on connector c through CELLS; an event with no row is counted
        and noted as illegal."""
        bit = 1 << c
        state = (SUSPECT if self.suspect & bit else ACTIVE) if self.topo & bit else INACTIVE
        action = CELLS[state * _EVENTS + event]
        if action is None:
            self.illegal += 1
            out.append((NOTE, "illegal", ("probing", c, state, event)))
            return
        self._act(action, now, c)

    def _act(self, action, now, c):
        """The action numbered `action` (its index in ACTION_NAMES).  The table holds
        numbers, not the methods: the compiled build calls each method directly, where a
        method taken from the table would be a Python call (most frequent first)."""
        if action == A_NOTHING:
            return
        if action == A_APPEAR:
            self._appear(now, c)
        elif action == A_SUSPECT:
            self._suspect(now, c)
        elif action == A_CONFIRM:
            self._confirm(now, c)
        elif action == A_VANISH:
            self._vanish(now, c)
        elif action == A_FORGET:
            self._forget(now, c)
        else:  # A_SWAPPED
            self._swapped(now, c)

    def _nothing(self, now, c):
        """Row action: the event changes nothing in this state."""
        pass

    def _appear(self, now, c):
        """INACTIVE, heard: a neighbour is there; the connector becomes active."""
        self.topo |= 1 << c

    def _suspect(self, now, c):
        """ACTIVE, silent past the limit: suspect it and PING it at this tick."""
        self.suspect |= 1 << c
        self._ping |= 1 << c

    def _confirm(self, now, c):
        """SUSPECT, answered: the neighbour is there after all; count the pulses loss took."""
        self.suspect &= ~(1 << c)
        missed = int((now - self.last_ev[c]) / self.p.tick)
        self.lost += missed if missed > 1 else 1
        self._reestimate(now)

    def _forget(self, now, c):
        """Forget what was heard on c (its last evidence, signature and swap)."""
        self.swapped &= ~(1 << c)
        self.last_ev[c] = NEVER
        self.last_ev[4 + c] = NEVER
        self.heard[c] = NO_SIG

    def _vanish(self, now, c):
        """A handshake found nobody: the connector becomes inactive and is forgotten."""
        self.suspect &= ~(1 << c)
        self.topo &= ~(1 << c)
        self._forget(now, c)

    def _swapped(self, now, c):
        """ACTIVE or SUSPECT, a new signature: a hot swap, reported by check()."""
        pass  # reported by check(); the neighbour's signature is already the new one

    # -- the loss estimate -------------------------------------------------------------------
    def _reestimate(self, now):
        """Update the loss estimate from the pulses expected and lost, and the silence limit
        from it."""
        # Pulses that arrived: one per active connector and pulse spacing, less those lost.
        p = self.p
        expected = (now - self.since) / p.tick * MASK_COUNT[self.topo]
        if expected > p.forget_after:  # forget slowly: loss may change
            self.since = now - (now - self.since) * 0.5
            self.lost >>= 1
            expected *= 0.5
        total = expected if expected > self.lost else self.lost
        m = p.misses_needed(self.lost / total) if total > 0 else 1
        if m < self.prior:
            m = self.prior
        if m != self.misses:
            self.misses = m
            self.limit = p.silence_limit(m)


# Tuples that many modules would each hold a copy of, made once: a module's four link
# signatures by its code (a million modules draw from 16,383 codes), the tick's timer
# action by the tick's length.  They are never changed, so sharing them changes nothing
# but the memory (about 250 bytes a module of a big robot).
_SIGNATURES = {}  # type: dict[int, tuple[int, int, int, int]]
_TICK_TIMERS = {}  # type: dict[float, tuple[int, int, float]]


def _signatures(code):
    sigs = _SIGNATURES.get(code)
    if sigs is None:
        sigs = _SIGNATURES[code] = (code << 2, code << 2 | 1, code << 2 | 2, code << 2 | 3)
    return sigs


def _tick_timer(tick):
    timer = _TICK_TIMERS.get(tick)
    if timer is None:
        timer = _TICK_TIMERS[tick] = (TIMER, TICK_KEY, tick)
    return timer


_EVENTS = len(EVENT_NAMES)


# The table's actions by number (Prober._act goes by these).
ACTION_NAMES = ("nothing", "appear", "suspect", "confirm", "vanish", "forget", "swapped")
A_NOTHING = 0
A_APPEAR = 1
A_SUSPECT = 2
A_CONFIRM = 3
A_VANISH = 4
A_FORGET = 5
A_SWAPPED = 6


def _compile():
    """TRANSITIONS as a flat tuple indexed by state * events + event: the action's number
    (or None: illegal)."""
    cells = [None] * (len(STATE_NAMES) * _EVENTS)
    for state, event, action, _ in TRANSITIONS:
        cells[state * _EVENTS + event] = ACTION_NAMES.index(action)
    return tuple(cells)


CELLS = _compile()


def topology_note(old, new):
    """The NOTE a host logs when a module's set of active connectors changes."""
    return (NOTE, "topology", (old, new))

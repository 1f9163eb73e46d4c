"""Probing: the paper's Figure 5, GenerateProbe and CheckTopology, for one module.

Every tick (PULSE_FRACTION of a monitoring period, in local time) the module

* CheckTopology: rebuilds its local topology.  A connector is active when it showed
  evidence of a neighbour (a probing pulse, or communication: a handshake answered, a
  frame received or acknowledged) within the silence limit; with no loss that limit is one
  monitoring period.  It reports whether the set of active connectors changed.
* GenerateProbe: sends a pulse on every inactive connector, and on every active one that
  has not communicated recently enough for the neighbour to count that as evidence.

Pulses leave every 0.8 period, so a live neighbour is never silent for a whole period (clock
drift is far below the 20 % margin); a cut is seen after at most one period of silence plus
one tick: 1.8 periods.  A handshake that nobody answers (T1) marks the connector inactive
at once.

Under loss, silence can be bad luck.  The module counts the pulses it missed from each live
neighbour (the gap between two pulses, in pulse spacings) and widens the silence limit so
that loss alone explains it with probability below FALSE_ALARM.  A host may give a prior
(the loss the link was built for); the estimate only ever widens the limit beyond it.
"""

from array import array

from .actions import NOTE, PROBE, SLOT_PROBE, TIMER
from .params import misses_needed, silence_limit

NEVER = -1.0e30

# The tick's actions when nothing changed are cached per pulse mask: a module that only
# probes allocates nothing per tick.
_PROBE_ACTIONS = tuple((PROBE, m, None) for m in range(16))


class Prober:
    __slots__ = (
        "p",
        "topo",
        "last_ev",
        "last_comm",
        "limit",
        "prior",
        "misses",
        "lost",
        "got",
        "fresh",
        "any_comm",
        "tick_key",
        "_cache_mask",
        "_cache",
    )

    def __init__(self, params):
        self.p = params
        self.topo = 0  # bit c set: connector c is active (CurrentLocalTopology)
        # Local times of the latest evidence and communication per connector; float arrays
        # hold no float objects, which halves the module's memory.
        self.last_ev = array("d", (NEVER, NEVER, NEVER, NEVER))
        self.last_comm = array("d", (NEVER, NEVER, NEVER, NEVER))
        self.prior = misses_needed(params.loss)
        self.misses = self.prior
        self.limit = silence_limit(params, self.misses)
        self.lost = 0  # pulses missed from live neighbours (estimate of loss)
        self.got = 0
        # Communication this recent stands in for a pulse: the neighbour's next evidence
        # (our next tick) still falls inside its silence limit.  5 % of a period margin.
        self.fresh = params.probe_period - params.tick - 0.05 * params.probe_period
        self.any_comm = NEVER  # latest of last_comm: lets the tick skip the loop below
        self.tick_key = SLOT_PROBE  # token 0: the tick is never replaced
        self._cache_mask = -1
        self._cache = None

    # -- evidence ------------------------------------------------------------------------
    def pulse(self, now, c):
        """A probing pulse arrived on c.  Returns the (empty) actions of on_probe."""
        last = self.last_ev[c]
        self.last_ev[c] = now
        if self.topo >> c & 1:
            gap = now - last
            tick = self.p.tick
            if gap > 1.5 * tick:
                self.lost += int(gap / tick + 0.5) - 1
                self._reestimate()
            self.got += 1
            if self.got > 4096:  # forget slowly: loss may change
                self.got >>= 1
                self.lost >>= 1
        return ()

    def evidence(self, now, c):
        self.last_ev[c] = now

    def comm(self, now, c):
        self.last_ev[c] = now
        self.last_comm[c] = now
        self.any_comm = now

    def absent(self, c):
        """Nobody answered a handshake on c: inactive without waiting for silence."""
        self.last_ev[c] = NEVER
        self.last_comm[c] = NEVER

    def _reestimate(self):
        total = self.lost + self.got
        m = misses_needed(self.lost / total) if total else 1
        if m < self.prior:
            m = self.prior
        if m != self.misses:
            self.misses = m
            self.limit = silence_limit(self.p, m)

    # -- the periodic procedures ---------------------------------------------------------
    def check_topology(self, now):
        """CheckTopology: the new mask of active connectors."""
        limit = self.limit
        ev = self.last_ev
        topo = 0
        if now - ev[0] <= limit:
            topo = 1
        if now - ev[1] <= limit:
            topo |= 2
        if now - ev[2] <= limit:
            topo |= 4
        if now - ev[3] <= limit:
            topo |= 8
        return topo

    def generate_probe(self, now, busy):
        """GenerateProbe: the mask of connectors to pulse; `busy` masks those mid-handshake."""
        mask = 15 & ~busy
        topo = self.topo
        if topo and now - self.any_comm < self.fresh:
            fresh = self.fresh
            lc = self.last_comm
            for c in range(4):
                if topo >> c & 1 and now - lc[c] < fresh:
                    mask &= ~(1 << c)
        return mask

    def tick_actions(self, mask, tick_delay):
        """(PROBE mask, next TIMER) as one cached tuple per mask."""
        if mask != self._cache_mask:
            self._cache_mask = mask
            timer = (TIMER, self.tick_key, tick_delay)
            self._cache = (_PROBE_ACTIONS[mask], timer) if mask else (timer,)
        return self._cache


def topology_note(old, new):
    return (NOTE, "topology", (old, new))

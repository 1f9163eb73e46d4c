"""A module's firmware constants: the link timing of SPEC section 4 and the protocol's
tunables, all in the module's own (local) seconds.

A host builds one LinkParams and hands it to every controller, like constants burnt into
identical modules; every layer reads its tunables from it (nothing is a module global), so
a test or an experiment changes one by building its own.
"""

import math


class LinkParams:
    __slots__ = (
        # SPEC section 4 (a scenario's `link:` sets these)
        "baud",
        "t1",
        "t2",
        "t3",
        "probe_period",
        "loss",
        "drift_ppm",
        # probing (probing.py)
        "pulse_fraction",
        "suspicion",
        "max_misses",
        "lossy_gap",
        "fresh_margin",
        "forget_after",
        "settle_ticks",
        # the link layer (link.py)
        "max_tries",
        # negotiation and synchronisation (negotiation.py)
        "sync_period",
        "max_lead",
        # reconfiguration (plan.py)
        "step_timeout",
        "guide_timeout",
        "dock_strength",
        "steer_gain",
        "guide_patience",
        # derived
        "tick",
        "bit",
    )

    def __init__(
        self,
        baud=9600,
        t1=0.05,
        t2=0.05,
        t3=0.002,
        probe_period=0.5,
        loss=0.0,
        drift_ppm=100,
        pulse_fraction=0.8,
        suspicion=0.01,
        max_misses=40,
        lossy_gap=1.5,
        fresh_margin=0.05,
        forget_after=4096,
        settle_ticks=2,
        max_tries=16,
        sync_period=10.0,
        max_lead=2.0,
        step_timeout=30.0,
        guide_timeout=20.0,
        dock_strength=190,
        steer_gain=4,
        guide_patience=8,
    ):
        if baud <= 0 or t1 <= 0 or t2 <= 0 or t3 < 0 or probe_period <= 0:
            raise ValueError("link timing parameters must be positive")
        if not 0.0 <= loss < 1.0:
            raise ValueError("loss must be in [0, 1)")
        self.baud = baud
        self.t1 = t1  # the sender's wait for the receiver's High
        self.t2 = t2  # the receiver's wait for the first byte
        self.t3 = t3  # the preparation time between the line falling and the data
        self.probe_period = probe_period  # the monitoring period
        self.loss = loss  # the loss the link was built for: probing's prior
        self.drift_ppm = drift_ppm
        # Pulses leave every pulse_fraction of a period, so that a live neighbour always
        # shows evidence inside any one period even with drifting clocks; docs/protocol.md
        # gives the detection bound this buys (1.8 periods and T1 without loss).
        self.pulse_fraction = pulse_fraction
        # Silence only makes a connector suspect; a handshake settles it.  The silence
        # limit widens until loss alone makes a connector suspect at most this often per
        # check, so that the confirming handshakes stay rare ...
        self.suspicion = suspicion
        self.max_misses = max_misses  # ... and at most this many pulses in a row
        # A gap between two pulses longer than this many pulse spacings counts the pulses
        # that loss took (shorter ones are the jitter of drifting clocks).
        self.lossy_gap = lossy_gap
        # Communication this recent (a period less a pulse spacing, less this margin of a
        # period) stands in for a pulse: the neighbour's next evidence still falls inside
        # its silence limit.
        self.fresh_margin = fresh_margin
        # The loss estimate halves its counts every this many expected pulses: it follows
        # a change of the loss rate.
        self.forget_after = forget_after
        # Ticks before a module takes part in negotiation: by then it has seen every
        # neighbour that powered up within a pulse spacing of it.
        self.settle_ticks = settle_ticks
        # Tries of one frame before it is given up (0.3 loss loses a frame this often:
        # 4e-9).
        self.max_tries = max_tries
        self.sync_period = sync_period  # between two of the root's re-synchronisations
        self.max_lead = max_lead  # at most this long from the end of negotiation to the step
        self.step_timeout = step_timeout  # for a plan's step to be confirmed
        # Guided docking (guidance.py): the receiver reading at which a centred connector
        # docks (about 3 cm on axis: the capture distance), the joint steps turned per
        # bearing step (a bearing step is 10 degrees, a joint step turns the connector's
        # axis by about 0.7: under-corrected, so noise does not make it swing), the
        # centred but weak readings after which it tries the latch anyway, and the time
        # it has before the dock counts as failed (less than the step's own timeout).
        self.guide_timeout = guide_timeout
        self.dock_strength = dock_strength
        self.steer_gain = steer_gain
        self.guide_patience = guide_patience
        self.tick = probe_period * pulse_fraction
        self.bit = 1.0 / baud

    def frame_time(self, nbytes):
        """Seconds that `nbytes` take on the wire: 10 bit times per byte (8N1 serial)."""
        return nbytes * 10.0 / self.baud

    def misses_needed(self, loss):
        """Consecutive lost pulses that loss alone produces with probability at most
        `suspicion` (at least 1, at most max_misses)."""
        if loss <= 0.0:
            return 1
        if loss >= 0.9:
            return self.max_misses
        m = int(math.ceil(math.log(self.suspicion) / math.log(loss)))
        if m < 1:
            return 1
        if m > self.max_misses:
            return self.max_misses
        return m

    def silence_limit(self, misses):
        """Local seconds without evidence after which a connector becomes suspect.

        With no loss it is one monitoring period (a neighbour pulses every pulse spacing);
        each further pulse that loss may swallow adds one pulse spacing.
        """
        return self.probe_period + (misses - 1) * self.tick

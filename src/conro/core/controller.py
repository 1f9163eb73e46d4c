"""THE module controller: one class, identical on every module, sans-IO.

The host hands it events by calling one method per event kind, each with the module's
local clock reading `now` (seconds), and carries out the actions it returns (see
actions.py).  The controller knows its four connectors and nothing else: no name, no
index, no global address, no module count.

    start(now)                   power-up: begin probing
    on_timer(now, key)           a timer it asked for fired
    on_line(now, c, level)       the neighbour's handshake line on connector c changed
    on_frame(now, c, data)       a frame (bytes) arrived on c
    on_probe(now, c)             a probing pulse arrived on c (the filter told it from data)
    on_task(now, task)           a task was given to this module from outside
    send(now, c, payload)        application data to the neighbour on c (hosts, tests)

Every method returns a sequence of actions (possibly a shared empty tuple; never mutate it).
"""

from .actions import JOINT, NOTE
from .joints import PITCH, STEP_STRAIGHT, clamp_step
from .link import Link
from .probing import Prober, topology_note
from .rng import Rng
from .wire import K_APP, K_PING

EMPTY = ()


class Controller:
    __slots__ = (
        "p",
        "rng",
        "link",
        "prober",
        "pitch",
        "yaw",
        "sent",
        "received",
        "bad_frames",
        "task",
        "_out",
        "on_probe",
    )

    def __init__(self, seed, params):
        self.p = params
        self.rng = Rng(seed)
        self.link = None  # the handshake machines, made on the first communication
        self.prober = Prober(params)
        # on_probe(now, c): a probing pulse arrived on c.  It only records evidence, so it
        # is the prober's own method: the host's most frequent call takes one hop.
        self.on_probe = self.prober.pulse
        # Internal state of the paper's module: joints and message counts.
        self.pitch = STEP_STRAIGHT
        self.yaw = STEP_STRAIGHT
        self.sent = 0
        self.received = 0
        self.bad_frames = 0
        self.task = None
        self._out = None

    # -- what the module knows of itself -------------------------------------------------
    @property
    def topology(self):
        """Bit mask of the connectors this module believes active."""
        return self.prober.topo

    # -- events from the host --------------------------------------------------------------
    def start(self, now):
        return self._tick(now)

    def on_timer(self, now, key):
        if key == self.prober.tick_key:
            return self._tick(now)
        slot = key & 7
        if slot >= 4:
            return EMPTY  # no other timers yet
        out = self._out = []
        self._link().on_timer(now, slot, key >> 3, out)
        return out

    def on_line(self, now, c, level):
        out = self._out = []
        self._link().on_line(now, c, level, out)
        return out

    def on_frame(self, now, c, data):
        out = self._out = []
        self._link().on_frame(now, c, data, out)
        return out

    def on_task(self, now, task):
        self.task = task
        return [(NOTE, "task", task)]

    def send(self, now, c, payload):
        out = self._out = []
        self._link().send(now, c, K_APP, payload, out)
        return out

    def ping(self, now, c):
        """Probe c by communication: an empty frame whose handshake proves the link."""
        out = self._out = []
        self._link().send(now, c, K_PING, b"", out)
        return out

    def _link(self):
        link = self.link
        if link is None:
            # A module that only probes never pays for these (a million modules fit).
            link = self.link = Link(self, self.p)
        return link

    # -- probing ------------------------------------------------------------------------
    def _tick(self, now):
        pr = self.prober
        new = pr.check_topology(now)
        link = self.link
        busy = 0
        if link is not None:
            st = link.st
            busy = (1 if st[0] else 0) | (2 if st[1] else 0) | (4 if st[2] else 0)
            busy |= 8 if st[3] else 0
        acts = pr.tick_actions(pr.generate_probe(now, busy), self.p.tick)
        if new == pr.topo:
            return acts
        out = self._out = list(acts)
        self._topology_changed(now, new, out)
        return out

    def _topology_changed(self, now, new, out):
        old = self.prober.topo
        self.prober.topo = new
        gone = old & ~new
        if self.link is not None:
            for c in range(4):
                if gone >> c & 1:
                    self.link.reset(c, out)
        out.append(topology_note(old, new))

    # -- callbacks of the link layer ---------------------------------------------------
    def link_evidence(self, now, c):
        self.prober.evidence(now, c)

    def link_delivered(self, now, c, kind):
        self.prober.comm(now, c)
        self.sent += 1

    def link_received(self, now, c, kind, payload):
        self.prober.comm(now, c)
        self.received += 1
        if kind == K_APP:
            self._out.append((NOTE, "app", (c, payload)))

    def link_absent(self, now, c):
        self.prober.absent(c)
        self._out.append((NOTE, "absent", c))
        new = self.prober.topo & ~(1 << c)
        if new != self.prober.topo:
            self._topology_changed(now, new, self._out)

    def link_retry(self, now, c):
        self._out.append((NOTE, "retry", c))

    def link_gave_up(self, now, c, kind):
        self._out.append((NOTE, "gave_up", (c, kind)))

    def link_bad_frame(self, now, c):
        self.bad_frames += 1
        self._out.append((NOTE, "bad_frame", c))

    # -- actuators (used by the behaviour layers) --------------------------------------
    def move_joint(self, joint, step, out):
        step = clamp_step(step)
        if joint == PITCH:
            self.pitch = step
        else:
            self.yaw = step
        out.append((JOINT, joint, step))

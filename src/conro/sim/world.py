"""The simulated robot: N identical controllers, the links between them, and time.

The world is the controllers' host.  It owns the only global view (who is linked to whom,
who is alive), delivers every handshake edge, frame and probing pulse along present links
with the link timing of SPEC section 4, applies topology events at their times, and hands
every NOTE action to the observer.  Controllers see only their own connectors.

Per-module state lives in flat arrays indexed by module number (`peer[i*4+c]` is the
port j*4+c' at the other end of connector c of module i, or -1), so a million modules
cost a few dozen bytes each here; the controller objects are the rest.

Timing:
* a handshake edge reaches the neighbour one bit time later (its polling loop);
* a frame of n bytes arrives 10·n/baud after it was sent, unless `loss` drops it;
* a probing pulse is narrow: it arrives at once, unless `loss` drops it;
* each module's clock runs at 1 + drift (drift uniform in ±drift_ppm, from the seed):
  controllers read and set timers in local seconds.
"""

import heapq
import random
from array import array

from ..core import actions as A
from ..core.controller import Controller
from ..core.rng import derive_seed
from .engine import Engine
from .observer import Observer

EV_TIMER = 0
EV_LINE = 1
EV_FRAME = 2
EV_BOOT = 3
EV_WORLD = 4  # a topology or loss event from the scenario

_HOST_SEED_SALT = 0x5EED


class World:
    def __init__(self, modules, links, params, seed=0, observer=None, boot_spread=None):
        """`links` are (male module, male connector, female module, female connector)."""
        self.p = params
        self.seed = seed
        self.engine = Engine()
        self.obs = observer if observer is not None else Observer()
        self.rng = random.Random(seed * 1000003 + _HOST_SEED_SALT)  # loss, drift, boot
        self.loss = params.loss
        self.names = []
        self.index = {}
        self.ctl = []
        self.rate = array("d")
        self.peer = array("q")
        self.out_level = bytearray()
        self.alive = bytearray()
        self.present = bytearray()
        self.obs.bind(self)
        self.frames_sent = 0
        self.frames_lost = 0
        self.pulses_lost = 0
        self.events = 0  # heap events processed
        self.pulses = 0  # probing pulses delivered (synchronously, not through the heap)
        # Modules boot at random moments within one pulse spacing, as after power-up.
        self.boot_spread = params.tick if boot_spread is None else boot_spread
        for name in modules:
            self._new_module(name, 0.0)
        for link in links:
            self._attach(*link)

    # -- building ----------------------------------------------------------------------
    def _new_module(self, name, t):
        old = self.index.get(name)
        if old is not None and self.present[old]:
            raise ValueError(f"module {name} already exists")
        i = len(self.names)
        self.names.append(name)
        self.index[name] = i
        self.ctl.append(Controller(derive_seed(self.seed, i), self.p))
        drift = self.p.drift_ppm * 1e-6
        self.rate.append(1.0 + self.rng.uniform(-drift, drift))
        self.peer.extend((-1, -1, -1, -1))
        self.out_level.extend(b"\0\0\0\0")
        self.alive.append(1)
        self.present.append(1)
        self.engine.at(t + self.rng.uniform(0.0, self.boot_spread), EV_BOOT, i)
        return i

    def _port(self, name, c):
        i = self.index.get(name)
        if i is None or not self.present[i]:
            raise ValueError(f"module {name} does not exist")
        return i * 4 + c

    def _attach(self, a, ca, b, cb):
        pa, pb = self._port(a, ca), self._port(b, cb)
        if self.peer[pa] >= 0 or self.peer[pb] >= 0:
            raise ValueError(f"connector already linked: {a}-{b}")
        self.peer[pa] = pb
        self.peer[pb] = pa
        # A line that is already High is seen by the new neighbour at once.
        t = self.engine.now
        for src, dst in ((pa, pb), (pb, pa)):
            if self.out_level[src]:
                self.engine.at(t + self.p.bit, EV_LINE, dst >> 2, dst & 3, 1)

    def _detach_port(self, pa):
        pb = self.peer[pa]
        if pb < 0:
            return
        self.peer[pa] = -1
        self.peer[pb] = -1
        t = self.engine.now
        for src, dst in ((pa, pb), (pb, pa)):
            if self.out_level[src]:  # the far line reads Low once the link is gone
                self.engine.at(t + self.p.bit, EV_LINE, dst >> 2, dst & 3, 0)

    # -- the global view (observer and tests only) ------------------------------------
    def true_topology(self, name):
        """Mask of connectors of `name` linked to a live module (what probing should see)."""
        i = self.index[name]
        mask = 0
        if not self.alive[i]:
            return 0
        for c in range(4):
            q = self.peer[i * 4 + c]
            if q >= 0 and self.alive[q >> 2]:
                mask |= 1 << c
        return mask

    def controller(self, name):
        return self.ctl[self.index[name]]

    def live_modules(self):
        return [n for i, n in enumerate(self.names) if self.alive[i]]

    def local_time(self, i, t):
        return t * self.rate[i]

    # -- scenario events ------------------------------------------------------------------
    def schedule(self, t, what, arg):
        """what: attach/detach (male mod, c, female mod, c), add (name, [links]), remove,
        fail (name), loss (p), task (name, task), send (name, c, payload)."""
        self.engine.at(t, EV_WORLD, -1, what, arg)

    def _apply(self, t, what, arg):
        obs = self.obs
        if what == "attach":
            self._attach(*arg)
        elif what == "detach":
            a, ca, b, cb = arg
            pa = self._port(a, ca)
            if self.peer[pa] != self._port(b, cb):
                raise ValueError(f"no link {a}-{b} to detach")
            self._detach_port(pa)
        elif what == "add":
            name, links = arg
            self._new_module(name, t)
            for link in links:
                self._attach(*link)
        elif what == "remove":
            i = self.index[arg]
            for c in range(4):
                self._detach_port(i * 4 + c)
            self.alive[i] = 0
            self.present[i] = 0
        elif what == "fail":
            self.alive[self.index[arg]] = 0
        elif what == "loss":
            self.loss = arg
        elif what == "task":
            name, task = arg
            i = self.index[name]
            if self.alive[i]:
                self._do(i, t, self.ctl[i].on_task(self.local_time(i, t), task))
        elif what == "send":
            name, c, payload = arg
            i = self.index[name]
            self._do(i, t, self.ctl[i].send(self.local_time(i, t), c, payload))
        else:
            raise ValueError(f"unknown world event {what!r}")
        obs.world(t, what, arg)

    # -- carrying out actions -------------------------------------------------------------
    def _do(self, i, t, acts):
        eng = self.engine
        p = self.p
        for op, a, b in acts:
            if op == A.TIMER:
                eng.at(t + b / self.rate[i], EV_TIMER, i, a)
            elif op == A.PROBE:
                self._pulse(i, t, a)
            elif op == A.LINE:
                port = i * 4 + a
                self.out_level[port] = b
                q = self.peer[port]
                if q >= 0:
                    eng.at(t + p.bit, EV_LINE, q >> 2, q & 3, b)
            elif op == A.SEND:
                self.frames_sent += 1
                q = self.peer[i * 4 + a]
                self.obs.frame_sent(t, i, a, b)
                if q < 0 or not self.alive[q >> 2]:
                    continue
                if self.loss and self.rng.random() < self.loss:
                    self.frames_lost += 1
                    self.obs.frame_lost(t, i, a)
                    continue
                eng.at(t + p.frame_time(len(b)), EV_FRAME, q >> 2, q & 3, (i * 4 + a, b))
            elif op == A.NOTE:
                self.obs.note(t, i, a, b)
            elif op == A.JOINT:
                self.obs.joint(t, i, a, b)
            elif op == A.DOCK or op == A.UNDOCK:
                self.obs.note(t, i, "dock" if op == A.DOCK else "undock", a)
                if op == A.UNDOCK:
                    self._detach_port(i * 4 + a)

    def _pulse(self, i, t, mask):
        peer = self.peer
        alive = self.alive
        base = i * 4
        loss = self.loss
        for c in range(4):
            if mask >> c & 1:
                q = peer[base + c]
                if q < 0:
                    continue
                j = q >> 2
                if not alive[j]:
                    continue
                if loss and self.rng.random() < loss:
                    self.pulses_lost += 1
                    continue
                self.pulses += 1
                acts = self.ctl[j].on_probe(t * self.rate[j], q & 3)
                if acts:
                    self._do(j, t, acts)

    # -- the loop ------------------------------------------------------------------------
    def run(self, until):
        """Process every event up to and including time `until`."""
        eng = self.engine
        heap = eng.heap
        pop = heapq.heappop
        push = heapq.heappush
        ctl = self.ctl
        rate = self.rate
        alive = self.alive
        peer = self.peer
        do = self._do
        rnd = self.rng.random
        PROBE, TIMER = A.PROBE, A.TIMER
        n = 0
        npulse = 0
        while heap and heap[0][0] <= until:
            t, _, kind, i, a, b = pop(heap)
            eng.now = t
            n += 1
            if kind == EV_TIMER:
                if not alive[i]:
                    continue
                acts = ctl[i].on_timer(t * rate[i], a)
                # The probing tick's usual answer, (PROBE, TIMER), is handled inline.
                if len(acts) == 2 and acts[0][0] == PROBE and acts[1][0] == TIMER:
                    mask = acts[0][1]
                    base = i * 4
                    loss = self.loss
                    for c in (0, 1, 2, 3):
                        if mask >> c & 1:
                            q = peer[base + c]
                            if q < 0 or not alive[q >> 2]:
                                continue
                            if loss and rnd() < loss:
                                self.pulses_lost += 1
                                continue
                            j = q >> 2
                            npulse += 1
                            more = ctl[j].on_probe(t * rate[j], q & 3)
                            if more:
                                do(j, t, more)
                    eng.seq += 1
                    push(heap, (t + acts[1][2] / rate[i], eng.seq, EV_TIMER, i, acts[1][1], None))
                else:
                    do(i, t, acts)
            elif kind == EV_LINE:
                if alive[i]:
                    do(i, t, ctl[i].on_line(t * rate[i], a, b))
            elif kind == EV_FRAME:
                src, data = b
                # The frame is lost if the link broke (or the receiver died) in flight.
                if alive[i] and peer[src] == i * 4 + a:
                    self.obs.frame_arrived(t, i, a, data)
                    do(i, t, ctl[i].on_frame(t * rate[i], a, data))
            elif kind == EV_BOOT:
                if alive[i]:
                    self.obs.note(t, i, "boot", None)
                    do(i, t, ctl[i].start(t * rate[i]))
            else:
                self._apply(t, a, b)
        if eng.now < until:
            eng.now = until
        self.events += n
        self.pulses += npulse
        return n

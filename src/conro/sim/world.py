"""The simulated robot: N identical controllers, the links between them, and time.

The world is the controllers' host.  It owns the only global view (who is linked to whom,
who is alive), delivers every handshake edge, frame and probing pulse along present links
with the link timing of SPEC section 4, applies topology events at their times, and hands
every NOTE action to the observer.  Controllers see only their own connectors.

Per-module state lives in flat arrays indexed by module number (`peer[i*4+c]` is the
port j*4+c' at the other end of connector c of module i, or -1), so a million modules
cost a few dozen bytes each here; the controller objects are the rest.

Timing:
* a handshake edge reaches the neighbour at once (its polling delay is part of T3);
* a frame of n bytes starts T3 (the sender's preparation time) after the SEND action and
  arrives 10·n/baud later, unless `loss` drops it;
* a probing pulse is narrow: it arrives at once, unless `loss` drops it;
* each module's clock runs at 1 + drift (drift uniform in ±drift_ppm, from the seed):
  controllers read and set timers in local seconds.
"""

import gc
import heapq
import random
from array import array
from collections import deque

from ..core import actions as A
from ..core.controller import Controller
from ..core.registry import TICK_KEY as TICK
from ..core.rng import derive_seed
from ..model._bulk import gc_paused
from .engine import Engine
from .observer import Observer

EV_TIMER = 0
EV_LINE = 1
EV_FRAME = 2
EV_BOOT = 3
EV_WORLD = 4  # a topology or loss event from the scenario
EV_DOCK = 5  # a module's DOCK or UNDOCK is over: tell it how it went

DOCK_TIME = 0.5  # seconds a latch takes to engage or release

_HOST_SEED_SALT = 0x5EED
_TOPOLOGY = ("attach", "detach", "add", "remove", "fail")

# Action codes as module globals: the dispatch in _do is the host's hottest code.
_TIMER, _LINE, _PROBE, _SEND, _NOTE = A.TIMER, A.LINE, A.PROBE, A.SEND, A.NOTE
_JOINT, _DOCK, _UNDOCK = A.JOINT, A.DOCK, A.UNDOCK


class World:
    # Buckets of the event queue per probing tick (engine.py); 0: one bucket, a plain
    # binary heap (the reference the tests compare the calendar queue with).
    buckets_per_tick = 32

    def __init__(self, modules, links, params, seed=0, observer=None, boot_spread=None, rules=None):
        """`links` are (male module, male connector, female module, female connector);
        `rules` is the decision-rule table every module holds (core.rules.RuleTable)."""
        self.p = params
        self.rules = rules
        self.seed = seed
        # The calendar queue's buckets: at N modules, about N / buckets_per_tick ticks each.
        k = self.buckets_per_tick
        self.engine = Engine(params.tick / k if k else float("inf"))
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
        self.frames_by_kind = {}  # message kind -> frames sent (repeats included)
        self.bytes_by_kind = {}  # message kind -> bytes of those frames
        self.sent_by = array("q")  # frames sent by each module (repeats included)
        self.before_change = None  # called as f(world, t) before a topology event
        # Where a module's connector can dock: {(module, connector): (module, connector)}.
        # The simulator has no geometry; a host that has it (physics) decides by distance.
        self.contacts = {}
        self.frames_lost = 0
        self.pulses_lost = 0
        self._edges = deque()  # handshake edges of this instant, not yet delivered
        self._draining = False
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
        self.ctl.append(Controller(derive_seed(self.seed, i), self.p, self.rules))
        drift = self.p.drift_ppm * 1e-6
        self.rate.append(1.0 + self.rng.uniform(-drift, drift))
        self.peer.extend((-1, -1, -1, -1))
        self.out_level.extend(b"\0\0\0\0")
        self.alive.append(1)
        self.present.append(1)
        self.sent_by.append(0)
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
            if self.peer[pa] == pb:
                return  # already there (the modules docked it themselves)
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
        fail (name), loss (p), task (name, task), send (name, c, payload), or call (a
        function f(world, t), for observers that look at a given moment)."""
        self.engine.at(t, EV_WORLD, -1, what, arg)

    def _apply(self, t, what, arg):
        obs = self.obs
        if what in _TOPOLOGY and self.before_change is not None:
            self.before_change(self, t)
        if what == "call":
            arg(self, t)
            return
        if what == "attach":
            self._attach(*arg)
        elif what == "detach":
            a, ca, b, cb = arg
            pa = self._port(a, ca)
            if self.peer[pa] != self._port(b, cb):
                # The modules may have undocked it themselves (a plan): nothing to cut.
                obs.world(t, "moot", (what, arg))
                return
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
            i = self.index[arg]
            self.alive[i] = 0
            # A dead module's lines go dark: a neighbour it was talking to sees Low.
            for c in range(4):
                port = i * 4 + c
                q = self.peer[port]
                if self.out_level[port]:
                    self.out_level[port] = 0
                    if q >= 0:
                        self.engine.at(t + self.p.bit, EV_LINE, q >> 2, q & 3, 0)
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
        for op, a, b in acts:
            if op == _TIMER:
                eng.seq += 1
                eng.push((t + b / self.rate[i], eng.seq, EV_TIMER, i, a, None))
            elif op == _LINE:
                # A handshake edge is seen by the neighbour at the same instant (its polling
                # delay is part of T3).  It waits in a first-in first-out queue until the
                # actions of this event are all carried out, so that causes still come
                # before effects, at a fraction of a heap event's cost.
                port = i * 4 + a
                self.out_level[port] = b
                q = self.peer[port]
                if q >= 0:
                    self._edges.append((q, b))
            elif op == _PROBE:
                self._pulse(i, t, a, b)
            elif op == _SEND:
                self._send(i, t, a, b)
            elif op == _NOTE:
                self.obs.note(t, i, a, b)
            elif op == _JOINT:
                self._joint(i, t, a, b)
            elif op == _DOCK or op == _UNDOCK:
                self._dock(i, t, a, op == _DOCK)
        if self._edges and not self._draining:
            self._drain(t)

    def _joint(self, i, t, joint, step):
        """A JOINT action: the simulator has no bodies, so it is only observed."""
        self.obs.joint(t, i, joint, step)

    def _dock_partner(self, i, c):
        """(module, connector) that connector c of module i can dock with now, or None.

        The simulator has no geometry: `contacts` (from a plan's `to:`) stands for the
        docking guidance.  The physics host overrides this with a capture range."""
        other = self.contacts.get((self.names[i], c))
        if other is None:
            return None
        j = self.index.get(other[0])
        return None if j is None else (j, other[1])

    def _dock(self, i, t, c, dock):
        """Carry out a module's DOCK or UNDOCK on connector c; report after DOCK_TIME."""
        port = i * 4 + c
        if dock:
            ok = False
            partner = self._dock_partner(i, c) if self.peer[port] < 0 else None
            if partner is not None:
                j, cj = partner
                if (
                    self.present[j]
                    and self.alive[j]
                    and self.peer[j * 4 + cj] < 0
                    and (c == 0) != (cj == 0)  # one male connector, one back connector
                ):
                    if self.before_change is not None:
                        self.before_change(self, t)
                    if c:
                        self._dock_link(self.names[i], c, self.names[j], cj)
                    else:
                        self._dock_link(self.names[j], cj, self.names[i], c)
                    ok = True
        else:
            ok = self.peer[port] >= 0
            if ok and self.before_change is not None:
                self.before_change(self, t)
            self._detach_port(port)
        self.obs.note(t, i, "dock" if dock else "undock", (c, ok))
        self.engine.at(t + DOCK_TIME, EV_DOCK, i, c, ok)

    def _dock_link(self, a, ca, b, cb):
        """The link a module's own DOCK makes (a host with bodies makes it differently
        from a scenario's attach)."""
        self._attach(a, ca, b, cb)

    def piece(self, i):
        """Module numbers joined to module i by present links, dead ones included (a
        failed module's latches still hold); epochs.components is the live view."""
        seen = {i}
        stack = [i]
        peer = self.peer
        while stack:
            j = stack.pop()
            for c in range(4):
                q = peer[j * 4 + c]
                if q >= 0 and (q >> 2) not in seen:
                    seen.add(q >> 2)
                    stack.append(q >> 2)
        return seen

    def motion(self, comp, start, end, converged_at):
        """Result fields on how a component (module numbers) moved from start to end."""
        return {"displacement_m": None}

    def _send(self, i, t, c, frame):
        self.frames_sent += 1
        self.sent_by[i] += 1
        kind = frame[0] >> 2
        self.frames_by_kind[kind] = self.frames_by_kind.get(kind, 0) + 1
        self.bytes_by_kind[kind] = self.bytes_by_kind.get(kind, 0) + len(frame)
        start = t + self.p.t3 / self.rate[i]  # the sender's preparation time, then data
        self.obs.frame_sent(start, i, c, frame)
        q = self.peer[i * 4 + c]
        if q < 0 or not self.alive[q >> 2]:
            return
        if self.loss and self.rng.random() < self.loss:
            self.frames_lost += 1
            self.obs.frame_lost(start, i, c)
            return
        eng = self.engine
        eng.seq += 1
        arrive = start + self.p.frame_time(len(frame))
        eng.push((arrive, eng.seq, EV_FRAME, q >> 2, q & 3, (i * 4 + c, frame)))

    def _drain(self, t):
        """Deliver the handshake edges raised at time t, in the order they were raised."""
        edges = self._edges
        self._draining = True
        try:
            while edges:
                q, level = edges.popleft()
                j = q >> 2
                if self.alive[j]:
                    more = self.ctl[j].on_line(t * self.rate[j], q & 3, level)
                    if more:
                        self._do(j, t, more)
        finally:
            self._draining = False

    def _pulse(self, i, t, mask, sigs):
        """Pulses of a PROBE action outside the tick's fast path (written out in _run)."""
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
                acts = self.ctl[j].on_probe(t * self.rate[j], q & 3, sigs[c])
                if acts:
                    self._do(j, t, acts)

    # -- the loop ------------------------------------------------------------------------
    def run(self, until):
        """Process every event up to and including time `until`."""
        # The loop makes no reference cycles, while a collection would traverse every
        # module's state again and again: pause the cyclic collector meanwhile, and move
        # what exists so far out of its sight (freeze), so that the collections that run
        # between calls stay cheap too.  What the run itself made (the heap's new entries,
        # new link state) is frozen too before the collector is back: else the first
        # allocation after it would scan all of it, at every one of a scenario's 200 steps
        # (22 ms each at 100,000 modules, docs/performance.md).  Garbage made here is freed
        # by reference counting; release() hands the world back to the collector when it
        # is no longer needed.
        gc.freeze()
        with gc_paused():
            n = self._run(until)
            gc.freeze()
        return n

    def release(self):
        """Let the cyclic collector see this world again (call when done with it)."""
        gc.unfreeze()

    def _run(self, until):
        eng = self.engine
        cur = eng.cur  # the calendar queue's current bucket (engine.py): always this list
        far = eng.far
        inv = eng.inv
        refill = eng.refill
        pop = heapq.heappop
        push = heapq.heappush
        ctl = self.ctl
        rate = self.rate
        alive = self.alive
        peer = self.peer
        do = self._do
        rnd = self.rng.random
        n = 0
        npulse = 0
        while (cur or refill()) and cur[0][0] <= until:
            t, _, kind, i, a, b = pop(cur)
            eng.now = t
            n += 1
            if kind == EV_TIMER:
                if not alive[i]:
                    continue
                if a != TICK:
                    do(i, t, ctl[i].on_timer(t * rate[i], a))
                    continue
                # The probing tick, the most frequent event of all.  Its usual answer is
                # pulses and the next tick: carried out here, inline (the pulse loop is
                # _pulse written out: calling it costs 6-15 % of a probing run).  Any other
                # action makes it a tick that changed something: the general path.
                acts = ctl[i].on_tick(t * rate[i])
                for act in acts:
                    if act[0] != _PROBE and act[0] != _TIMER:
                        do(i, t, acts)
                        break
                else:
                    for op, x, y in acts:
                        if op == _TIMER:
                            # eng.push, written out: the next tick, a bucket or more ahead
                            eng.seq += 1
                            tt = t + y / rate[i]
                            entry = (tt, eng.seq, EV_TIMER, i, x, None)
                            k = int(tt * inv)
                            if k <= eng.bucket:
                                push(cur, entry)
                            else:
                                waiting = far.get(k)
                                if waiting is None:
                                    far[k] = [entry]
                                    push(eng.later, k)
                                else:
                                    waiting.append(entry)
                            continue
                        base = i * 4
                        loss = self.loss
                        for c in (0, 1, 2, 3):
                            if x >> c & 1:
                                q = peer[base + c]
                                if q < 0 or not alive[q >> 2]:
                                    continue
                                if loss and rnd() < loss:
                                    self.pulses_lost += 1
                                    continue
                                j = q >> 2
                                npulse += 1
                                more = ctl[j].on_probe(t * rate[j], q & 3, y[c])
                                if more:
                                    do(j, t, more)
            elif kind == EV_LINE:
                if alive[i]:
                    do(i, t, ctl[i].on_line(t * rate[i], a, b))
            elif kind == EV_FRAME:
                src, data = b
                # The frame is lost if the link broke (or the receiver died) in flight.
                if alive[i] and peer[src] == i * 4 + a:
                    self.obs.frame_arrived(t, i, a, data)
                    do(i, t, ctl[i].on_frame(t * rate[i], a, data))
            elif kind == EV_DOCK:
                if alive[i]:
                    do(i, t, ctl[i].on_dock(t * rate[i], a, b))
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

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

What the modules' bodies do (joints, welds, docking reach, docking sensors, the host's
own clock) is the world's `body` (sim/body.py): forward kinematics in the simulator
(sim/kinematic.py), MuJoCo's in the physics host.
"""

import gc
import random
from array import array
from collections.abc import Callable, Collection, Iterable, Sequence
from typing import Any

from ..core import actions as A
from ..core.controller import Controller
from ..core.params import LinkParams
from ..core.registry import TICK_KEY
from ..core.rng import derive_seed
from ..core.rules import RuleTable
from ..model._bulk import gc_paused
from ..model.graph import component
from .body import Body, How
from .engine import Engine
from .kinematic import KinematicBody
from .observer import Observer

EV_TIMER = 0
EV_LINE = 1
EV_FRAME = 2
EV_BOOT = 3
EV_WORLD = 4  # a topology or loss event from the scenario
EV_DOCK = 5  # a module's DOCK or UNDOCK is over: tell it how it went
EV_SENSE = 6  # a module's SENSE is read: tell it what its receiver saw

DOCK_TIME = 0.5  # seconds a latch takes to engage or release
SENSE_TIME = 0.1  # seconds a docking receiver takes to read

_HOST_SEED_SALT = 0x5EED
_TOPOLOGY = ("attach", "detach", "add", "remove", "fail")

# Action codes as module globals: the dispatch in _do is the host's hottest code.
# (These and the kinds above are C constants in the compiled build, world.pxd: compared
# with a C integer at every event.)
_TIMER, _LINE, _PROBE, _SEND, _NOTE = A.TIMER, A.LINE, A.PROBE, A.SEND, A.NOTE
_JOINT, _DOCK, _UNDOCK, _SENSE = A.JOINT, A.DOCK, A.UNDOCK, A.SENSE
TICK = TICK_KEY  # the probing tick's timer key

PortLink = tuple[str, int, str, int]  # (male module, male connector, female module, its c)
Action = tuple[int, Any, Any]  # (op, a, b), as the controller returns them


def _age_young_objects() -> None:
    """Move every object the cyclic collector tracks into its oldest generation, unscanned.

    gc.freeze() then gc.unfreeze(): the first moves every generation into the permanent
    one, the second that one into the oldest (in CPython each is a merge of two lists,
    whatever their length), so the young collections that follow find nothing to scan.
    What is left changed is only which generation objects sit in, as if they had survived
    collections: the collector's state (gc.isenabled(), its thresholds) and the frozen set
    (empty) are as they were.  Garbage cycles made before the run are freed at the next
    full collection instead of a young one.  When something is frozen already (someone
    called gc.freeze(), as before a fork), unfreeze() would let it go too: then nothing is
    done, and the collections after the run scan what it made, as without this."""
    if gc.get_freeze_count() == 0:
        gc.freeze()
        gc.unfreeze()


# The fast paths' reference settings, which the tests compare with (module variables: in
# the compiled build World is an extension type, whose class attributes cannot be set).
# Buckets of the event queue per probing tick (engine.py); 0: one bucket, a plain binary
# heap.
BUCKETS_PER_TICK = 32
# Quiet probing folded into the host (the fold's functions below _loop); False: every tick
# and pulse is an event of its own.
FOLD_QUIET = True


class World:
    # A host whose cost is elsewhere may keep every tick an event (physics: MuJoCo's step).
    fold_quiet = True

    def __init__(
        self,
        modules: Iterable[str],
        links: Iterable[PortLink],
        params: LinkParams,
        seed: int = 0,
        observer: Observer | None = None,
        boot_spread: float | None = None,
        rules: RuleTable | None = None,
        body: Body | None = None,
    ) -> None:
        """`links` are (male module, male connector, female module, female connector);
        `rules` is the decision-rule table every module holds (core.rules.RuleTable);
        `body` what the host adds (sim.body.Body; default: the simulator's, none)."""
        self.p = params
        self.rules = rules
        self.seed = seed
        # The calendar queue's buckets: at N modules, about N / BUCKETS_PER_TICK ticks each.
        k = BUCKETS_PER_TICK
        self.engine = Engine(params.tick / k if k else float("inf"))
        self.obs = observer if observer is not None else Observer()
        self.rng = random.Random(seed * 1000003 + _HOST_SEED_SALT)  # loss, drift, boot
        self.loss = params.loss
        self.names: list[str] = []
        self.index: dict[str, int] = {}
        self.ctl: list[Controller] = []
        self.rate = array("d")
        self.peer = array("i")  # port -> port (i * 4 + c) or -1; 32 bits: 500 million modules
        self.out_level = bytearray()
        self.alive = bytearray()
        self.present = bytearray()
        self.obs.bind(self)
        self.frames_sent = 0
        self.frames_by_kind: dict[int, int] = {}  # message kind -> frames sent (repeats included)
        self.bytes_by_kind: dict[int, int] = {}  # message kind -> bytes of those frames
        self.sent_by = array("I")  # frames sent by each module (repeats included; 32 bits)
        # called as f(world, t) before a topology event
        self.before_change: Callable[[World, float], None] | None = None
        self.frames_lost = 0
        self.pulses_lost = 0
        # handshake edges of this instant, not yet delivered: (port, level), first in first
        # out (_drain): a list read from the front and emptied when all are delivered (a
        # typed list is C calls in the compiled build; a deque's methods go by name)
        self._edges: list[tuple[int, int]] = []
        self._draining = False
        self._events = 0  # heap events processed (and folded ticks: `events`)
        self._pulses = 0  # probing pulses delivered (synchronously, not through the heap)
        # The fold (see _fold_tick): per module, whether its ticks are folded, the time of
        # its next and of its latest folded tick, its tick spacing in global time, its
        # live neighbours when it was folded, and the connectors its latest tick pulsed.
        drift = params.drift_ppm * 1e-6
        gap = params.tick * (1.0 + drift) / (1.0 - drift) * (1.0 + 1e-9)
        floor = params.silence_limit(params.misses_needed(params.loss))
        # Folding is exact only if a neighbour's pulses, one spacing apart, are never
        # silence to the receiver nor a gap that loss made (probing.py).
        self.fold = (
            FOLD_QUIET and self.fold_quiet and gap < floor and gap < params.lossy_gap * params.tick
        )
        self.folded = bytearray()
        self.fnext = array("d")
        self.flast = array("d")
        self.fstep = array("d")
        self.fpeers = bytearray()
        self.pulsed = bytearray()
        # The per-module arrays of numbers the loop reads at every event, as it reads them:
        # the arrays themselves here; C views of them in the compiled build (world.pxd),
        # let go while a module is added (an array with a view held on it cannot grow).
        self._rate: Any = None
        self._peer: Any = None
        self._fnext: Any = None
        self._flast: Any = None
        self._fstep: Any = None
        self.nfolded = 0
        self.folds = 0  # ticks that folded the ticks after them
        self.unfolds = 0  # folded modules made to tick for real again
        self._synced = (-1.0, 0, 0)  # (time, folds, unfolds) of the latest sync()
        # Modules boot at random moments within one pulse spacing, as after power-up.
        self.boot_spread = params.tick if boot_spread is None else boot_spread
        self.body: Body = KinematicBody() if body is None else body
        self.body.bind(self)
        # Millions of acyclic objects: the collector would rescan them at every burst
        # (a second of 2 at 100,000 modules); what was built is aged as after run().
        with gc_paused():
            for name in modules:
                self._new_module(name, 0.0, True)
            self._views()
            for a, ca, b, cb in links:
                self._attach(a, ca, b, cb, "start")
            _age_young_objects()
        self.body.built()

    # -- building ----------------------------------------------------------------------
    def _views(self) -> None:
        """Take the views the loop reads the per-module arrays through (once they are
        built, and again after a module is added)."""
        self._rate = self.rate
        self._peer = self.peer
        self._fnext = self.fnext
        self._flast = self.flast
        self._fstep = self.fstep

    def _new_module(self, name: str, t: float, start: bool = False) -> int:
        old = self.index.get(name)
        if old is not None and self.present[old]:
            raise ValueError(f"module {name} already exists")
        held = self._rate is not None  # (none while the world is being built)
        self._rate = self._peer = self._fnext = self._flast = self._fstep = None
        i = len(self.names)
        self.body.new_module(i, name, start)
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
        self.folded.append(0)
        self.fnext.append(0.0)
        self.flast.append(0.0)
        self.fstep.append(0.0)
        self.fpeers.append(0)
        self.pulsed.append(0)
        self.engine.at(t + self.rng.uniform(0.0, self.boot_spread), EV_BOOT, i)
        if held:
            self._views()
        return i

    def _port(self, name: str, c: int) -> int:
        i = self.index.get(name)
        if i is None or not self.present[i]:
            raise ValueError(f"module {name} does not exist")
        return i * 4 + c

    def _attach(self, a: str, ca: int, b: str, cb: int, how: How = "hand") -> None:
        pa, pb = self._port(a, ca), self._port(b, cb)
        if self.peer[pa] >= 0 or self.peer[pb] >= 0:
            if self.peer[pa] == pb:
                return  # already there (the modules docked it themselves)
            raise ValueError(f"connector already linked: {a}-{b}")
        self.body.attach(*((pa, pb) if ca else (pb, pa)), how)
        t = self.engine.now
        if self.nfolded:
            _unfold_port(self, pa, t)
            _unfold_port(self, pb, t)
        self.peer[pa] = pb
        self.peer[pb] = pa
        # Neither end's latest tick pulsed the other (the link was not there yet).
        self.pulsed[pa >> 2] &= ~(1 << (pa & 3))
        self.pulsed[pb >> 2] &= ~(1 << (pb & 3))
        # A line that is already High is seen by the new neighbour at once.
        for src, dst in ((pa, pb), (pb, pa)):
            if self.out_level[src]:
                self.engine.at(t + self.p.bit, EV_LINE, dst >> 2, dst & 3, 1)

    def _detach_port(self, pa: int) -> None:
        pb = self.peer[pa]
        if pb < 0:
            return
        self.body.detach(*((pa, pb) if pa & 3 else (pb, pa)))
        t = self.engine.now
        if self.nfolded:
            _unfold_port(self, pa, t)
            _unfold_port(self, pb, t)
        self.peer[pa] = -1
        self.peer[pb] = -1
        for src, dst in ((pa, pb), (pb, pa)):
            if self.out_level[src]:  # the far line reads Low once the link is gone
                self.engine.at(t + self.p.bit, EV_LINE, dst >> 2, dst & 3, 0)

    # -- the global view (observer and tests only) ------------------------------------
    def true_topology(self, name: str) -> int:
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

    def controller(self, name: str) -> Controller:
        return self.ctl[self.index[name]]

    def live_modules(self) -> list[str]:
        return [n for i, n in enumerate(self.names) if self.alive[i]]

    def local_time(self, i: int, t: float) -> float:
        return t * self.rate[i]

    # -- scenario events ------------------------------------------------------------------
    def schedule(self, t: float, what: str, arg: Any) -> None:
        """what: attach/detach (male mod, c, female mod, c), add (name, [links]), remove,
        fail (name), loss (p), task (name, task), send (name, c, payload), or call (a
        function f(world, t), for observers that look at a given moment)."""
        self.engine.at(t, EV_WORLD, -1, what, arg)

    def _apply(self, t: float, what: str, arg: Any) -> None:
        obs = self.obs
        if what in _TOPOLOGY and self.before_change is not None:
            self.before_change(self, t)
        if self.nfolded:
            self._unfold_for(t, what, arg)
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
                _prepare(self, i, t)
                self._do(i, t, self.ctl[i].on_task(self.local_time(i, t), task))
        elif what == "send":
            name, c, payload = arg
            i = self.index[name]
            _prepare(self, i, t)
            self._do(i, t, self.ctl[i].send(self.local_time(i, t), c, payload))
        else:
            raise ValueError(f"unknown world event {what!r}")
        obs.world(t, what, arg)
        if what == "remove":
            self.body.remove(self.index[arg])
        elif what == "fail":
            self.body.fail(self.index[arg])

    # -- carrying out actions -------------------------------------------------------------
    def _do(self, i: int, t: float, acts: Iterable[Action]) -> None:
        eng = self.engine
        for op, a, b in acts:
            if op == _TIMER:
                eng.at(t + b / self._rate[i], EV_TIMER, i, a)
            elif op == _LINE:
                # A handshake edge is seen by the neighbour at the same instant (its polling
                # delay is part of T3).  It waits in a first-in first-out queue until the
                # actions of this event are all carried out, so that causes still come
                # before effects, at a fraction of a heap event's cost.
                port = i * 4 + a
                self.out_level[port] = b
                q = self._peer[port]
                if q >= 0:
                    self._edges.append((q, b))
            elif op == _PROBE:
                self._pulse(i, t, a, b)
            elif op == _SEND:
                self._send(i, t, a, b)
            elif op == _NOTE:
                self.obs.note(t, i, a, b)
            elif op == _JOINT:
                self.obs.joint(t, i, a, b)
                if self.body.joint(i, t, a, b) is False:  # a servo stalled against a module
                    self.obs.note(t, i, "blocked", (a, b))
            elif op == _DOCK or op == _UNDOCK:
                self._dock(i, t, a, op == _DOCK)
            elif op == _SENSE:
                eng.at(t + SENSE_TIME, EV_SENSE, i, a)
        if self._edges and not self._draining:
            self._drain(t)

    def _dock(self, i: int, t: float, c: int, dock: bool) -> None:
        """Carry out a module's DOCK or UNDOCK on connector c; report after DOCK_TIME."""
        port = i * 4 + c
        if dock:
            ok = False
            partner = self.body.dock_partner(i, c) if self.peer[port] < 0 else None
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
                        self._attach(self.names[i], c, self.names[j], cj, "dock")
                    else:
                        self._attach(self.names[j], cj, self.names[i], c, "dock")
                    ok = True
        else:
            ok = self.peer[port] >= 0
            if ok and self.before_change is not None:
                self.before_change(self, t)
            self._detach_port(port)
        self.obs.note(t, i, "dock" if dock else "undock", (c, ok))
        self.engine.at(t + DOCK_TIME, EV_DOCK, i, c, ok)

    def piece(self, i: int) -> set[int]:
        """Module numbers joined to module i by present links, dead ones included (a
        failed module's latches still hold); epochs.components is the live view."""
        peer = self.peer
        return component(i, lambda j: [q >> 2 for q in peer[j * 4 : j * 4 + 4] if q >= 0])

    def motion(
        self, comp: Collection[int], start: float, end: float, converged_at: float | None
    ) -> dict[str, Any]:
        """Result fields on how a component (module numbers) moved from start to end."""
        return self.body.motion(comp, start, end, converged_at)

    def _send(self, i: int, t: float, c: int, frame: bytes | bytearray) -> None:
        self.frames_sent += 1
        self.sent_by[i] += 1
        kind = frame[0] >> 2
        self.frames_by_kind[kind] = self.frames_by_kind.get(kind, 0) + 1
        self.bytes_by_kind[kind] = self.bytes_by_kind.get(kind, 0) + len(frame)
        start = t + self.p.t3 / self._rate[i]  # the sender's preparation time, then data
        self.obs.frame_sent(start, i, c, frame)
        q = self._peer[i * 4 + c]
        if q < 0 or not self.alive[q >> 2]:
            return
        if self.loss and self.rng.random() < self.loss:
            self.frames_lost += 1
            self.obs.frame_lost(start, i, c)
            return
        arrive = start + self.p.frame_time(len(frame))
        self.engine.at(arrive, EV_FRAME, q >> 2, q & 3, (i * 4 + c, frame))

    def _drain(self, t: float) -> None:
        """Deliver the handshake edges raised at time t, in the order they were raised."""
        edges = self._edges
        self._draining = True
        k = 0
        try:
            while k < len(edges):
                q, level = edges[k]
                k += 1
                j = q >> 2
                if self.alive[j]:
                    _prepare(self, j, t)
                    cj = self.ctl[j]
                    more = cj.on_line(t * self._rate[j], q & 3, level)
                    if more:
                        self._do(j, t, more)
        finally:
            # (all of them, unless an exception cut the delivery short)
            if k == len(edges):
                edges.clear()
            else:
                del edges[:k]
            self._draining = False

    def _pulse(self, i: int, t: float, mask: int, sigs: Sequence[int]) -> None:
        """Pulses of a PROBE action outside the tick's fast path (written out in _run)."""
        alive = self.alive
        base = i * 4
        loss = self.loss
        self.pulsed[i] = mask
        if mask != 15 and self.nfolded:
            _unfold_unpulsed(self, i, t, mask)
        for c in range(4):
            if mask >> c & 1:
                q = self._peer[base + c]
                if q < 0:
                    continue
                j = q >> 2
                if not alive[j]:
                    continue
                if loss and self.rng.random() < loss:
                    self.pulses_lost += 1
                    continue
                self._pulses += 1
                cj = self.ctl[j]  # (a Controller: typed in the compiled build, world.pxd)
                acts = cj.on_probe(t * self._rate[j], q & 3, sigs[c])
                if acts:
                    self._do(j, t, acts)

    # -- the fold's bookkeeping outside the loop --------------------------------------------
    def _unfold_for(self, t: float, what: str, arg: Any) -> None:
        """Before a scenario event: make real the ticks it could make other than quiet (a
        link made or cut makes both ends' ticks real, in _attach and _detach_port)."""
        if what == "call":  # an observer may look at any module's evidence
            self.sync()
        elif what == "remove" or what == "fail":
            i = self.index[arg]
            _unfold_port(self, i * 4, t)
            for c in range(4):  # a dead module's neighbours will hear it fall silent
                q = self.peer[i * 4 + c]
                if q >= 0:
                    _unfold_port(self, q, t)
        elif what == "loss" and arg:  # pulses draw from the world's generator: all real
            for k in range(len(self.folded)):
                if self.folded[k]:
                    _unfold(self, k, t)

    def sync(self) -> None:
        """Bring what the fold leaves pending up to now: the evidence every folded
        module's pulses gave its neighbours, and the counts of events and pulses (the
        modules stay folded).  Anything that reads a prober's evidence from outside a
        controller's own events calls this first (`events` and `pulses` do)."""
        t = self.engine.now
        folded = self.folded
        mark = (t, self.folds, self.unfolds)
        if not self.nfolded or mark == self._synced:  # (nothing new since the last)
            return
        self._synced = mark
        for k in range(len(folded)):
            if folded[k]:
                _spread(self, k, _advance(self, k, t))

    @property
    def events(self) -> int:
        """Heap events processed, folded ticks included (as if each had been one)."""
        self.sync()
        return self._events

    @property
    def pulses(self) -> int:
        """Probing pulses delivered, folded ones included."""
        self.sync()
        return self._pulses

    # -- the loop ------------------------------------------------------------------------
    def run(self, until: float) -> int:
        """Process every event up to and including time `until` (the body's clock may
        take the run a little further: physics stops at a whole control period)."""
        # The loop makes no reference cycles, while a collection would traverse every
        # module's state again and again: the cyclic collector is paused meanwhile and
        # left as it was found (garbage made here is freed by reference counting).  What
        # the run made (the queue's new entries, new link state) is handed to the oldest
        # generation before the collector is back: else the first allocation after it
        # would scan all of it, at every one of a scenario's 200 steps (22 ms each at
        # 100,000 modules, docs/performance.md).  Once per run, not per call of the
        # body's clock (physics calls _run every control period).
        with gc_paused():
            n = self.body.run(until, self._run)
            _age_young_objects()
        return n

    def _run(self, until: float) -> int:
        eng = self.engine
        if not eng.due(until):
            # Nothing is due: what the loop ends with.  The physics host calls this every
            # control period, and most periods have no event (bench/physics.py).
            if eng.now < until:
                eng.now = until
            return 0
        return _loop(self, until)


def _loop(world: World, until: float) -> int:
    """World._run: the loop, as a function of its own (the compiled build types its locals,
    world.pxd)."""
    eng = world.engine
    ctl = world.ctl
    rate = world._rate
    alive = world.alive
    peer = world._peer
    rnd = world.rng.random
    pulsed = world.pulsed
    fold = world.fold
    n = 0
    npulse = 0
    while eng.next_due(until):
        t = eng.now
        kind = eng.kind
        i = eng.mod
        a = eng.a
        b = eng.b
        n += 1
        if kind == EV_TIMER:
            if not alive[i]:
                continue
            ci = ctl[i]  # (a Controller: typed in the compiled build, world.pxd)
            if fold:
                if a != TICK and not ci.timer_armed(a):
                    # A timer its module has replaced (without loss, every handshake
                    # timer): on_timer would do nothing with it.
                    continue
                # Whatever a controller is handed may read its evidence: the pulses its
                # folded neighbours gave it first; and a folded module ticks for real
                # again from here on.
                _prepare(world, i, t)
            if a != TICK:
                world._do(i, t, ci.on_timer(t * rate[i], a))
                continue
            # The probing tick, the most frequent event of all.  Its usual answer is
            # pulses and the next tick: carried out here, inline (the pulse loop is
            # _pulse written out: calling it costs 6-15 % of a probing run).  Any other
            # action makes it a tick that changed something: the general path.
            acts = ci.on_tick(t * rate[i])
            for act in acts:
                if act[0] != _PROBE and act[0] != _TIMER:
                    pulsed[i] = 0  # (_pulse records what it pulses, and unfolds for it)
                    world._do(i, t, acts)
                    if fold and pulsed[i] == 0 and world.nfolded:  # it pulsed nothing
                        _unfold_unpulsed(world, i, t, 0)
                    break
            else:
                mask = 0
                tt = t  # (a C double in the compiled build: the pulses' times are made in C)
                for op, x, y in acts:
                    if op == _TIMER:
                        step = y / rate[i]
                        # A quiet tick: fold the ticks that follow, until an event of
                        # the module's own (or a neighbour's silence) makes them real.
                        if not (
                            fold and mask == 15 and x == TICK and _fold_tick(world, i, ci, t, step)
                        ):
                            eng.at(t + step, EV_TIMER, i, x)
                        continue
                    mask = x
                    sigs = y  # (a tuple: typed in the compiled build)
                    base = i * 4
                    loss = world.loss
                    for c in (0, 1, 2, 3):
                        if mask >> c & 1:
                            q = peer[base + c]
                            if q < 0 or not alive[q >> 2]:
                                continue
                            if loss and rnd() < loss:
                                world.pulses_lost += 1
                                continue
                            j = q >> 2
                            npulse += 1
                            cj = ctl[j]
                            more = cj.on_probe(tt * rate[j], q & 3, sigs[c])
                            if more:
                                world._do(j, t, more)
                if fold:
                    pulsed[i] = mask
                    if mask != 15 and world.nfolded:
                        _unfold_unpulsed(world, i, t, mask)
        elif kind == EV_WORLD:
            # A module added grows the arrays, which a view held on them forbids: the
            # loop lets its own go meanwhile.
            rate = peer = None
            world._apply(t, a, b)
            rate = world._rate
            peer = world._peer
        elif alive[i]:
            if kind == EV_FRAME:
                src, data = b
                # The frame is lost if the link broke (or the receiver died) in flight.
                if peer[src] != i * 4 + a:
                    continue
                world.obs.frame_arrived(t, i, a, data)
            if fold:
                _prepare(world, i, t)
            ci = ctl[i]
            if kind == EV_LINE:
                acts = ci.on_line(t * rate[i], a, b)
            elif kind == EV_FRAME:
                acts = ci.on_frame(t * rate[i], a, data)
            elif kind == EV_DOCK:
                acts = ci.on_dock(t * rate[i], a, b)
            elif kind == EV_SENSE:
                reading = world.body.sense(i, a)
                world.obs.note(t, i, "sensed", (a, reading))
                acts = ci.on_sense(t * rate[i], a, reading)
            else:  # EV_BOOT
                world.obs.note(t, i, "boot", None)
                acts = ci.start(t * rate[i])
            world._do(i, t, acts)
    if eng.now < until:
        eng.now = until
    world._events += n
    world._pulses += npulse
    return n


# -- quiet probing, folded -------------------------------------------------------------------
#
# Most of a big robot's events are probing ticks that change nothing: a settled module
# with every neighbour heard, no handshake and no recent frame pulses all four connectors
# and arms its next tick, and each pulse only sets one number in a neighbour's prober (the
# time of its latest evidence on that connector).  Such a module's ticks are folded: no
# heap event, no pulse call.  The host keeps its tick schedule (the time of its next tick
# and its spacing: the same float additions as the events would have made) and, before
# anything reads a neighbour's evidence (a controller is handed an event, a world event,
# sync()), writes there the time of its latest folded pulse.  Folding lasts until the
# module is handed an event of its own (it then ticks for real from its next tick on), a
# link of its is made or cut, or a neighbour dies or stops pulsing it (a real pulse that
# reaches a folded module only sets its evidence: its links are the ones it folded with,
# its neighbours' signatures never change); under loss nothing is folded (pulses draw
# from the world's generator).  The results and traces are the same bytes as with every
# tick an event (FOLD_QUIET = False; tests/test_fold.py), and so are the counts of
# events and pulses (`events`, `pulses`).


def _fold_tick(world: World, i: int, ci: Controller, t: float, step: float) -> bool:
    """Module i's tick at t pulsed all four connectors and changed nothing: fold the
    ticks that follow if they cannot change anything either (True), until unfolded."""
    pr = ci.prober
    if pr.suspect or pr.alert or pr.swapped or pr.ticks <= world.p.settle_ticks:
        return False
    if world.loss:
        return False
    alive = world.alive
    folded = world.folded
    pulsed = world.pulsed
    live = 0
    n = 0
    for c in range(4):
        q = world._peer[i * 4 + c]
        if q >= 0 and alive[q >> 2]:
            k = q >> 2
            # Its evidence on c must come one spacing apart: from a neighbour that is
            # folded too, or one that pulsed c at its latest tick (it will at its next,
            # or unfold this one).
            if not folded[k] and not pulsed[k] >> (q & 3) & 1:
                return False
            live |= 1 << c
            n += 1
    if live != pr.topo:  # nothing may appear or go silent
        return False
    folded[i] = 1
    pr.rest()  # its next tick of its own makes its actions again
    world.nfolded += 1
    world.folds += 1
    world._fnext[i] = t + step
    world._flast[i] = t
    world._fstep[i] = step
    world.fpeers[i] = n
    return True


def _advance(world: World, k: int, t: float) -> float:
    """Folded module k's ticks up to and including time t, counted as the events and
    pulses they stand for; returns the time of the latest (or of the tick that folded)."""
    nxt = world._fnext[k]
    if nxt > t:
        return world._flast[k]
    step = world._fstep[k]
    last = nxt
    n = 0
    while nxt <= t:
        last = nxt
        nxt += step  # the very addition the tick's TIMER makes (t + tick / rate)
        n += 1
    world._fnext[k] = nxt
    world._flast[k] = last
    world._events += n
    world._pulses += n * world.fpeers[k]
    return last


def _spread(world: World, k: int, last: float) -> None:
    """Folded module k's latest pulse, at `last`, as its neighbours' evidence."""
    alive = world.alive
    for c in range(4):
        q = world._peer[k * 4 + c]
        if q >= 0 and alive[q >> 2]:
            j = q >> 2
            cj = world.ctl[j]
            cj.prober.last_ev[q & 3] = last * world._rate[j]


def _unfold(world: World, k: int, t: float) -> None:
    """Module k ticks for real again from its first tick after t."""
    _spread(world, k, _advance(world, k, t))
    world.folded[k] = 0
    world.nfolded -= 1
    world.unfolds += 1
    world.engine.at(world._fnext[k], EV_TIMER, k, TICK)


def _unfold_port(world: World, port: int, t: float) -> None:
    """_unfold for the module of a port, if it is folded."""
    if world.folded[port >> 2]:
        _unfold(world, port >> 2, t)


def _prepare(world: World, j: int, t: float) -> None:
    """Module j is handed an event at t: it ticks for real again, and its evidence from
    folded neighbours is brought up to t."""
    if world.folded[j]:
        _unfold(world, j, t)
    if not world.nfolded:
        return
    folded = world.folded
    for c in range(4):
        q = world._peer[j * 4 + c]
        if q >= 0 and folded[q >> 2]:
            cj = world.ctl[j]
            cj.prober.last_ev[c] = _advance(world, q >> 2, t) * world._rate[j]


def _unfold_unpulsed(world: World, i: int, t: float, mask: int) -> None:
    """Module i's tick at t pulsed only `mask`: its folded neighbours on the others will
    not hear it one spacing on, so they tick for real."""
    for c in range(4):
        if not mask >> c & 1:
            q = world._peer[i * 4 + c]
            if q >= 0:
                _unfold_port(world, q, t)

"""A storm host for the controller core that runs on MicroPython and CPython alike.

tests/test_micropython.py prepends two literals, STORMS and RULES (made in CPython from the
storm campaign and the default rule file), and runs this file under both interpreters; the
two traces must be the same bytes.  The host imports nothing but the core and heapq: it
links the controllers by their connectors, delivers handshake edges (in the order they were
raised), frames after T3 and their byte time, pulses with their signatures; loss and clock
drift come from the core's own generator, so both interpreters draw the same numbers.
Topology events (detach, attach, add, remove, fail), loss changes, tasks with priorities
and reconfiguration plans with joint motions and guided docks (a DOCK succeeds where the
storm says the connectors meet; the docking receiver reads an integer model of how far
the module's joints are from the storm's aligned pose).

Every action of every module is printed with its time in whole microseconds.
"""

import heapq

from conro.core import actions as A
from conro.core.controller import Controller
from conro.core.params import LinkParams
from conro.core.rng import Rng, derive_seed
from conro.core.rules import RuleTable

BOOT, TIMER, LINE, FRAME, WORLD, DOCKED, SENSED = 0, 1, 2, 3, 4, 5, 6
DOCK_TIME = 0.5
SENSE_TIME = 0.1


class Host:
    def __init__(self, storm, rules, quiet=False):
        seed, names, links, loss, drift, until, events, contacts = storm
        self.p = LinkParams(loss=loss, drift_ppm=drift)
        self.rng = Rng(seed * 7 + 1)
        self.rules = rules
        self.seed = seed
        self.loss = loss
        self.until = until
        # {(module, connector): (module, connector, pitch, yaw)}: a dock's partner and the
        # joint steps at which the two connectors are aligned
        self.contacts = contacts
        self.joints = {}  # (module number, joint) -> step, as commanded
        self.names = []
        self.index = {}
        self.ctl = []
        self.rate = []
        self.alive = []
        self.peer = {}
        self.level = {}
        self.heap = []
        self.seq = 0
        self.edges = []
        self.lines = []
        self.quiet = quiet  # no trace (for measuring the modules' memory)
        for name in names:
            self.new_module(name, 0.0)
        for link in links:
            self.attach(link)
        for ev in events:
            self.at(ev[1], WORLD, -1, ev, None)

    def at(self, t, kind, i, a, b):
        self.seq += 1
        heapq.heappush(self.heap, (t, self.seq, kind, i, a, b))

    def log(self, t, i, text):
        if self.quiet:
            return
        self.lines.append("%d %s %s" % (int(t * 1000000), self.names[i] if i >= 0 else "-", text))

    def new_module(self, name, t):
        i = len(self.names)
        self.names.append(name)
        self.index[name] = i
        self.ctl.append(Controller(derive_seed(self.seed, i), self.p, self.rules))
        d = self.p.drift_ppm * 1e-6
        self.rate.append(1.0 + d * (2.0 * self.rng.uniform() - 1.0))
        self.alive.append(True)
        self.at(t + self.p.tick * self.rng.uniform(), BOOT, i, None, None)

    def port(self, name, c):
        return self.index[name] * 4 + c

    def attach(self, link):
        a, ca, b, cb = link
        pa, pb = self.port(a, ca), self.port(b, cb)
        if self.peer.get(pa) == pb:
            return True
        if pa in self.peer or pb in self.peer:
            return False
        self.peer[pa] = pb
        self.peer[pb] = pa
        return True

    def detach_port(self, pa):
        pb = self.peer.pop(pa, None)
        if pb is not None:
            del self.peer[pb]

    # -- actions -------------------------------------------------------------------------
    def do(self, i, t, acts):
        for op, a, b in acts:
            if op == A.TIMER:
                self.at(t + b / self.rate[i], TIMER, i, a, None)
            elif op == A.LINE:
                q = self.peer.get(i * 4 + a)
                if q is not None:
                    self.edges.append((q, b))
            elif op == A.PROBE:
                for c in range(4):
                    if (a >> c) & 1:
                        q = self.peer.get(i * 4 + c)
                        if q is None or not self.alive[q >> 2]:
                            continue
                        if self.loss and self.rng.uniform() < self.loss:
                            continue
                        j = q >> 2
                        self.do(j, t, self.ctl[j].on_probe(t * self.rate[j], q & 3, b[c]))
            elif op == A.SEND:
                self.log(t, i, "send %d %d %d" % (a, b[0] >> 2, len(b)))
                q = self.peer.get(i * 4 + a)
                if q is None or not self.alive[q >> 2]:
                    continue
                if self.loss and self.rng.uniform() < self.loss:
                    continue
                start = t + self.p.t3 / self.rate[i]
                self.at(start + self.p.frame_time(len(b)), FRAME, q >> 2, q & 3, (i * 4 + a, b))
            elif op == A.JOINT:
                self.joints[(i, a)] = b
                self.log(t, i, "joint %d %d" % (a, b))
            elif op == A.SENSE:
                self.at(t + SENSE_TIME, SENSED, i, a, None)
            elif op == A.DOCK or op == A.UNDOCK:
                self.dock(i, t, a, op == A.DOCK)
            elif op == A.NOTE:
                self.log(t, i, "note %s %s" % (a, plain(b)))
        while self.edges:
            q, level = self.edges.pop(0)
            j = q >> 2
            if self.alive[j]:
                self.do(j, t, self.ctl[j].on_line(t * self.rate[j], q & 3, level))

    def dock(self, i, t, c, docking):
        port = i * 4 + c
        ok = False
        if docking:
            other = self.contacts.get((self.names[i], c))
            off = self.offset(i, c)
            near = off is not None and off[0] >= 150  # the capture range
            if near and port not in self.peer:
                j = self.index[other[0]]
                if self.alive[j] and (c == 0) != (other[1] == 0):
                    ok = self.attach((self.names[i], c, other[0], other[1]))
        else:
            ok = port in self.peer
            self.detach_port(port)
        self.log(t, i, "%s %d %d" % ("dock" if docking else "undock", c, 1 if ok else 0))
        self.at(t + DOCK_TIME, DOCKED, i, c, ok)

    def reading(self, i, c):
        """What connector c of module i senses: nothing without a partner or when lost,
        else a strength falling with the joints' distance from the aligned pose and a
        bearing of a step per 8 servo steps (integers: both interpreters agree)."""
        lost = self.rng.uniform() < 0.1
        off = self.offset(i, c)
        if off is None or lost:
            return None
        strength, dy, dp = off
        return (strength, max(-3, min(3, dy // 8)), max(-3, min(3, dp // 8)))

    def offset(self, i, c):
        """(strength, yaw and pitch steps from the aligned pose) or None: no partner."""
        other = self.contacts.get((self.names[i], c))
        if other is None or (i * 4 + c) in self.peer:
            return None
        dy = other[3] - self.joints.get((i, 1), 127)
        dp = other[2] - self.joints.get((i, 0), 127)
        if c == 0:
            dy = -dy  # a back connector turns the other way (core/guidance.py)
        strength = 255 - 3 * (abs(dy) + abs(dp))
        return None if strength < 4 else (strength, dy, dp)

    def world(self, t, ev):
        what = ev[0]
        self.log(t, -1, "%s %s" % (what, plain(ev[2:])))
        if what == "task":
            i = self.index[ev[2]]
            if self.alive[i]:
                self.do(i, t, self.ctl[i].on_task(t * self.rate[i], ev[3]))
        elif what == "detach":
            a, ca, b, cb = ev[2]
            if self.peer.get(self.port(a, ca)) == self.port(b, cb):
                self.detach_port(self.port(a, ca))
        elif what == "attach":
            self.attach(ev[2])
        elif what == "add":
            self.new_module(ev[2], t)
            for link in ev[3]:
                self.attach(link)
        elif what == "remove":
            i = self.index[ev[2]]
            for c in range(4):
                self.detach_port(i * 4 + c)
            self.alive[i] = False
        elif what == "fail":
            self.alive[self.index[ev[2]]] = False
        elif what == "loss":
            self.loss = ev[2]

    def run(self):
        while self.heap and self.heap[0][0] <= self.until:
            t, _, kind, i, a, b = heapq.heappop(self.heap)
            if kind == WORLD:
                self.world(t, a)
                continue
            if not self.alive[i]:
                continue
            ctl = self.ctl[i]
            now = t * self.rate[i]
            if kind == BOOT:
                acts = ctl.start(now)
            elif kind == TIMER:
                acts = ctl.on_timer(now, a)
            elif kind == LINE:
                acts = ctl.on_line(now, a, b)
            elif kind == FRAME:
                src, data = b
                if self.peer.get(src) != i * 4 + a:
                    continue  # the link broke in flight
                acts = ctl.on_frame(now, a, data)
            elif kind == SENSED:
                reading = self.reading(i, a)
                self.log(t, i, "sensed %d %s" % (a, plain(reading)))
                acts = ctl.on_sense(now, a, reading)
            else:
                acts = ctl.on_dock(now, a, b)
            self.do(i, t, acts)
        for i in range(len(self.names)):
            n = self.ctl[i].neg
            if n is None or not self.alive[i]:
                continue
            self.log(
                self.until,
                i,
                "end %d %s %d %d %d" % (n.task, plain(n.key), n.state, n.total, n.gait),
            )


def plain(x):
    """A deterministic text for notes' details: ints, strings, tuples; floats in µs."""
    if isinstance(x, float):
        return "%d" % int(x * 1000000)
    if isinstance(x, (tuple, list)):
        return "(" + ",".join(plain(v) for v in x) + ")"
    if isinstance(x, (bytes, bytearray)):
        return "".join("%02x" % v for v in x)
    return str(x)


def main():
    rules = RuleTable(*RULES)  # noqa: F821 (prepended by the test)
    for storm in STORMS:  # noqa: F821
        host = Host(storm, rules)
        host.run()
        print("== storm %d: %d lines" % (storm[0], len(host.lines)))
        for line in host.lines:
            print(line)


main()

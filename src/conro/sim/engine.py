# cython: boundscheck=False, wraparound=False, initializedcheck=False
# (The compiled build's directives for this module alone: every index here is a slot,
# heap position or count the queue keeps below its arrays' length, never negative; the
# checks were half of a sift's instructions.  The pure path is unchanged.)
"""A discrete-event engine in the style of SimPy's core: entries are (time, seq, ...) tuples,
served in (time, seq) order.

The sequence number makes ties deterministic (first scheduled, first served) and keeps
the queue from ever comparing the payload.  No callbacks, no generators: the host that
owns the engine pops entries and dispatches on their kind itself, which is what makes the
hot loop cheap.

The queue is a calendar queue.  Time is cut into buckets of `width` seconds; the entries
of the current bucket (and of any earlier one) are in a small binary heap, `cur`; those of
each later bucket wait unsorted in a list of their own (`far`), and are heapified into
`cur` when their bucket's turn comes.  Every entry of `cur` is earlier than every entry of
`far` (its bucket is, and buckets follow time), so popping `cur` serves the entries in
exactly the (time, seq) order a single heap serves them: (time, seq) pairs are all
different, so that order is one and the same whatever the queue.  What it saves is the
single heap's depth: a robot of N modules keeps about N probing ticks queued, and a pop
from a heap of a hundred thousand entries walks 17 levels of tuples scattered in memory,
while `cur` holds one bucket's share of them.

In the compiled build (`KEYED` below) no entry is a tuple: an entry is numbers in flat
arrays (its time as a double, exact for any time a run reaches, its sequence number, its
kind and module) and its two arguments in two lists, side by side in a `Block`.  Each
later bucket is a Block its entries are appended to; the heap is a Block of its own
(`slots`: an entry's kind, module and arguments, at a slot kept until it is popped) and
three arrays (`hk`, `hs`: each heap entry's time and sequence number, so that a sift
compares numbers in one block of memory; `hx`: its slot).  An entry costs 40 bytes
instead of a tuple of six and the float and integers it points to (about 190 bytes), and
a big robot queues two entries a module at the negotiation's first wave, most of them in
later buckets (docs/performance.md); the compiled build reads the arrays as C arrays
(engine.pxd).  A time that is not a float (a scenario's integer time) is kept as given,
beside (`exact`), so that the entry pops with it as the pure path's does.  On the
pure-Python path the arrays' sifts, written out in Python, would be slower than
`heapq`'s, written in C: there `cur` is a heapq heap of (time, seq, kind, module, a, b)
tuples and each later bucket a list of them, as before.  Both pop in the one (time, seq)
order (tests/test_engine.py, and the compiled build's bytes against the pure path's,
tests/test_compiled_build.py).

The world's loop takes an entry by `next_due(until)`, which leaves its parts in `now`,
`kind`, `mod`, `a` and `b` (no tuple made); `pop()` and `first()` give the entry as a
tuple, for tests and tools.
"""

from array import array
from heapq import heapify, heappop, heappush
from typing import Any

# (time, sequence number, kind, module number, and two arguments of the kind's own)
Entry = tuple[float, int, int, int, Any, Any]

# Whether the queue keeps its entries in arrays (the compiled build: this module is an
# extension module) or as tuples, in a heapq heap and lists (pure Python).
KEYED = not __file__.endswith(".py")


def _zeros(code: str, n: int) -> Any:
    return array(code, bytes(array(code).itemsize * n))


def _more(room: int) -> int:
    """How much room a full array of the queue grows by: half as much again (doubling
    would leave a quarter of a big robot's queue empty on average, where this leaves a
    sixth), at least 16."""
    return max(16, room >> 1)


class Block:
    """Entries side by side: times, sequence numbers, kinds and modules in arrays, the
    arguments in two lists; `n` of them, room for `len(a)`, grown by half again (KEYED).
    Without `keys`, no times nor sequence numbers (the heap's slots: the heap has them)."""

    __slots__ = ("tk", "sq", "kd", "mi", "a", "b", "n", "keys", "_tk", "_sq", "_kd", "_mi")

    def __init__(self, room: int, keys: bool = True) -> None:
        self.keys = keys
        self.tk = _zeros("d", room if keys else 0)
        self.sq = _zeros("q", room if keys else 0)
        self.kd = _zeros("i", room)
        self.mi = _zeros("i", room)
        self.a: list[Any] = [None] * room
        self.b: list[Any] = [None] * room
        self.n = 0
        self._views()

    def _views(self) -> None:
        # The arrays as they are written and read: the arrays themselves here; in the
        # compiled build, C views of them (let go while they grow: an array with a view
        # held on it cannot be resized).
        self._tk: Any = self.tk
        self._sq: Any = self.sq
        self._kd: Any = self.kd
        self._mi: Any = self.mi

    def add(self, t: float, s: int, kind: int, i: int, a: Any, b: Any) -> None:
        n = self.n
        if n == len(self.a):
            self.grow()
        self._tk[n] = t
        self._sq[n] = s
        self._kd[n] = kind
        self._mi[n] = i
        self.a[n] = a
        self.b[n] = b
        self.n = n + 1

    def grow(self) -> None:
        """More room (_more)."""
        m = _more(len(self.a))
        self._tk = None
        self._sq = None
        self._kd = None
        self._mi = None
        if self.keys:
            self.tk.frombytes(bytes(8 * m))
            self.sq.frombytes(bytes(8 * m))
        self.kd.frombytes(bytes(4 * m))
        self.mi.frombytes(bytes(4 * m))
        self.a.extend([None] * m)
        self.b.extend([None] * m)
        self._views()


class Engine:
    __slots__ = (
        "cur",
        "hk",
        "hs",
        "hx",
        "n",
        "_hk",
        "_hs",
        "_hx",
        "slots",
        "free",
        "nfree",
        "_free",
        "exact",
        "far",
        "later",
        "bucket",
        "inv",
        "seq",
        "now",
        "kind",
        "mod",
        "a",
        "b",
        "last",
    )

    def __init__(self, width: float = 0.0125) -> None:
        room = 16 if KEYED else 0
        # pure Python: the heap of the entries of buckets up to `bucket` (heapq)
        self.cur: list[Entry] = []
        # KEYED: that heap as arrays: time, sequence number and slot of its entries
        self.hk = _zeros("d", room)
        self.hs = _zeros("q", room)
        self.hx = _zeros("i", room)
        self.n = 0  # entries in the heap (KEYED)
        self.slots = Block(room, keys=False)  # the heap entries' kinds, modules, arguments
        self.free = _zeros("i", room)  # slots free below slots.n (a stack)
        self.nfree = 0
        self._heap_views()
        self.exact: dict[int, Any] = {}  # sequence number -> its time, if not a float
        # bucket number -> its entries (unsorted: a Block, or a list in pure Python), for
        # buckets > bucket
        self.far: dict[int, Any] = {}
        self.later: list[int] = []  # a heap of the bucket numbers in `far`
        self.bucket = 0  # the current bucket
        self.inv = 1.0 / width
        self.seq = 0
        self.now: Any = 0.0
        # the entry next_due took: its kind, module, arguments and sequence number
        self.kind = 0
        self.mod = 0
        self.a: Any = None
        self.b: Any = None
        self.last = 0

    def _heap_views(self) -> None:
        # (as Block._views)
        self._hk: Any = self.hk
        self._hs: Any = self.hs
        self._hx: Any = self.hx
        self._free: Any = self.free

    def at(self, t: float, kind: int, i: int, a: Any = None, b: Any = None) -> None:
        """Schedule event `kind` for module `i` at absolute time t."""
        # The world's one way into the queue, and its hot loop's: kept in one piece.
        self.seq += 1
        tt = t  # (a C double in the compiled build, t itself here)
        k = int(tt * self.inv)
        if not KEYED:
            entry = (t, self.seq, kind, i, a, b)
            if k <= self.bucket:
                heappush(self.cur, entry)
                return
            waiting = self.far.get(k)
            if waiting is None:
                self.far[k] = [entry]
                heappush(self.later, k)
            else:
                waiting.append(entry)
            return
        if type(t) is not float:
            self.exact[self.seq] = t
        if k <= self.bucket:
            self._push(tt, self.seq, self._slot(kind, i, a, b))
            return
        block = self.far.get(k)
        if block is None:
            block = Block(16)
            self.far[k] = block
            heappush(self.later, k)
        block.add(tt, self.seq, kind, i, a, b)

    def refill(self) -> bool:
        """Move the next bucket's entries into the heap (the loop calls it when the heap is
        empty; whatever it still holds stays).  False when no later bucket is queued."""
        if not self.later:
            return False
        k = heappop(self.later)
        entries = self.far.pop(k)
        self.bucket = k
        if not KEYED:
            cur = self.cur
            cur.extend(entries)
            heapify(cur)
            return True
        base = self.n
        m = base + entries.n
        while len(self.hx) < m:
            self._grow()
        hk, hs, hx = self._hk, self._hs, self._hx
        tk, sq, kd, mi = entries._tk, entries._sq, entries._kd, entries._mi
        ea, eb = entries.a, entries.b
        for j in range(base, m):
            e = j - base
            hk[j] = tk[e]
            hs[j] = sq[e]
            hx[j] = self._slot(kd[e], mi[e], ea[e], eb[e])
        self.n = m
        for j in range(m // 2 - 1, -1, -1):  # heapify: sift every parent down, last first
            self._down(j)
        return True

    def __len__(self) -> int:
        if not KEYED:
            return len(self.cur) + sum(len(v) for v in self.far.values())
        return self.n + sum(v.n for v in self.far.values())

    def first(self) -> Entry | None:
        """The earliest entry, or None (the queue is left as it is, but for a refill)."""
        if not self._ready():
            return None
        if not KEYED:
            return self.cur[0]
        x, s = self._hx[0], self._hs[0]
        slots = self.slots
        t = self.exact.get(s, self._hk[0])
        return (t, s, slots._kd[x], slots._mi[x], slots.a[x], slots.b[x])

    def due(self, until: float) -> bool:
        """Whether an entry is queued for `until` or earlier."""
        if not self._ready():
            return False
        return (self._hk[0] if KEYED else self.cur[0][0]) <= until

    def pop(self) -> Entry | None:
        """Take the earliest entry out, or None (`now` is left as it is)."""
        now = self.now
        if not self.next_due(float("inf")):
            return None
        t, self.now = self.now, now
        return (t, self.last, self.kind, self.mod, self.a, self.b)

    def next_due(self, until: float) -> bool:
        """Take the earliest entry out if it is for `until` or earlier: its time is then
        `now`, its kind, module and arguments `kind`, `mod`, `a` and `b` (the world's loop,
        once an event).  False, and nothing changed, if none is due."""
        if not self._ready():
            return False
        if not KEYED:
            entry = self.cur[0]
            if entry[0] > until:
                return False
            heappop(self.cur)
            self.now, self.last, self.kind, self.mod, self.a, self.b = entry
            return True
        if self._hk[0] > until:
            return False
        self._take()
        return True

    def _ready(self) -> bool:
        """Whether the heap holds an entry, after a refill if it was empty."""
        return (self.n > 0 if KEYED else len(self.cur) > 0) or self.refill()

    # -- the heap (hk, hs, hx) and its slots (KEYED) ----------------------------------
    def _slot(self, kind: int, i: int, a: Any, b: Any) -> int:
        """A slot holding an entry's kind, module and arguments (a freed one if any)."""
        slots = self.slots
        if self.nfree:
            self.nfree -= 1
            x = self._free[self.nfree]
        else:
            x = slots.n
            if x == len(slots.a):
                slots.grow()
            slots.n = x + 1
            if len(self.free) < slots.n:  # room to free every slot
                self._free = None
                self.free.frombytes(bytes(4 * _more(len(self.free))))
                self._free = self.free
        slots._kd[x] = kind
        slots._mi[x] = i
        slots.a[x] = a
        slots.b[x] = b
        return x

    def _take(self) -> None:
        """Remove the root (the heap is not empty): its parts into now, kind, mod, a, b."""
        x = self._hx[0]
        s = self._hs[0]
        slots = self.slots
        self.kind = slots._kd[x]
        self.mod = slots._mi[x]
        self.a = slots.a[x]
        self.b = slots.b[x]
        slots.a[x] = None
        slots.b[x] = None
        self._free[self.nfree] = x
        self.nfree += 1
        self.last = s
        if self.exact and s in self.exact:
            self.now = self.exact.pop(s)
        else:
            self.now = self._hk[0]
        n = self.n - 1
        self.n = n
        if n:
            self._hk[0] = self._hk[n]
            self._hs[0] = self._hs[n]
            self._hx[0] = self._hx[n]
            self._down(0)

    def _push(self, t: float, s: int, x: int) -> None:
        """Add slot x's entry, of time t and sequence number s: sift it up from the end."""
        if self.n == len(self.hx):
            self._grow()
        pos = self.n
        self.n = pos + 1
        while pos > 0:
            parent = (pos - 1) >> 1
            pt = self._hk[parent]
            if pt < t or (pt == t and self._hs[parent] < s):
                break
            self._hk[pos] = pt
            self._hs[pos] = self._hs[parent]
            self._hx[pos] = self._hx[parent]
            pos = parent
        self._hk[pos] = t
        self._hs[pos] = s
        self._hx[pos] = x

    def _down(self, pos: int) -> None:
        """Sift the entry at pos down to where its children are both later."""
        n = self.n
        t = self._hk[pos]
        s = self._hs[pos]
        x = self._hx[pos]
        child = 2 * pos + 1
        while child < n:
            right = child + 1
            if right < n:
                rt = self._hk[right]
                lt = self._hk[child]
                if rt < lt or (rt == lt and self._hs[right] < self._hs[child]):
                    child = right
            ct = self._hk[child]
            if t < ct or (t == ct and s < self._hs[child]):
                break
            self._hk[pos] = ct
            self._hs[pos] = self._hs[child]
            self._hx[pos] = self._hx[child]
            pos = child
            child = 2 * pos + 1
        self._hk[pos] = t
        self._hs[pos] = s
        self._hx[pos] = x

    def _grow(self) -> None:
        """More room for the heap (_more)."""
        m = _more(len(self.hx))
        self._hk = None
        self._hs = None
        self._hx = None
        self.hk.frombytes(bytes(8 * m))
        self.hs.frombytes(bytes(8 * m))
        self.hx.frombytes(bytes(4 * m))
        self._hk = self.hk
        self._hs = self.hs
        self._hx = self.hx

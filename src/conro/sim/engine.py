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

The heap's keys are kept beside its entries, in two flat arrays (`tk`: each entry's time
as a double, exact for any time a run reaches; `sq`: its sequence number), so that a sift
compares numbers in one block of memory instead of tuples and the float objects they
point to, scattered over the heap of a big robot's process (in the compiled build the
arrays are read as C arrays, engine.pxd).  `cur[k]`, `tk[k]` and `sq[k]` are one entry,
for k below `n`; the three grow together, by doubling.  On the pure-Python path those
sifts, written out in Python, would be slower than `heapq`'s, written in C: there `cur` is
a heapq heap of the entries themselves, as before (`KEYED` below), and the arrays stay
empty.  Both pop in the one (time, seq) order (tests/test_engine.py, and the compiled
build's bytes against the pure path's, tests/test_compiled_build.py).
"""

from array import array
from heapq import heapify, heappop, heappush
from typing import Any

# (time, sequence number, kind, module number, and two arguments of the kind's own)
Entry = tuple[float, int, int, int, Any, Any]

# Whether the heap keeps its keys in the arrays (the compiled build: this module is an
# extension module) or is a heapq heap of the entries (pure Python).
KEYED = not __file__.endswith(".py")


class Engine:
    __slots__ = (
        "cur",
        "tk",
        "sq",
        "n",
        "_tk",
        "_sq",
        "far",
        "later",
        "bucket",
        "inv",
        "seq",
        "now",
    )

    def __init__(self, width: float = 0.0125) -> None:
        room = 16 if KEYED else 0
        # The heap: entries of buckets up to `bucket` (KEYED: and None in the room beyond n)
        self.cur: list[Any] = [None] * room
        self.tk = array("d", bytes(8 * room))  # cur[k]'s time (KEYED)
        self.sq = array("q", bytes(8 * room))  # cur[k]'s sequence number (KEYED)
        self.n = 0  # entries in the heap
        # The arrays as the sifts read them: the arrays themselves here; in the compiled
        # build, C views of them (released while they grow: an array with a view held on
        # it cannot be resized).
        self._tk: Any = self.tk
        self._sq: Any = self.sq
        # bucket number -> its entries (a list, unsorted), for buckets > bucket
        self.far: dict[int, list[Entry]] = {}
        self.later: list[int] = []  # a heap of the bucket numbers in `far`
        self.bucket = 0  # the current bucket
        self.inv = 1.0 / width
        self.seq = 0
        self.now = 0.0

    def at(self, t: float, kind: int, i: int, a: Any = None, b: Any = None) -> None:
        """Schedule event `kind` for module `i` at absolute time t."""
        # The world's one way into the queue, and its hot loop's: kept in one piece.
        self.seq += 1
        entry = (t, self.seq, kind, i, a, b)
        k = int(t * self.inv)
        if k <= self.bucket:
            if KEYED:
                self._push(entry, t, self.seq)
            else:
                heappush(self.cur, entry)
            return
        waiting = self.far.get(k)
        if waiting is None:
            self.far[k] = [entry]
            heappush(self.later, k)
        else:
            waiting.append(entry)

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
        m = base + len(entries)
        while len(self.cur) < m:
            self._grow()
        cur, tk, sq = self.cur, self._tk, self._sq
        for j in range(base, m):
            e = entries[j - base]
            cur[j] = e
            tk[j] = e[0]
            sq[j] = e[1]
        self.n = m
        for j in range(m // 2 - 1, -1, -1):  # heapify: sift every parent down, last first
            self._down(j)
        return True

    def __len__(self) -> int:
        return (self.n if KEYED else len(self.cur)) + sum(len(v) for v in self.far.values())

    def first(self) -> Entry | None:
        """The earliest entry, or None (the queue is left as it is, but for a refill)."""
        if not self._ready():
            return None
        return self.cur[0]

    def due(self, until: float) -> bool:
        """Whether an entry is queued for `until` or earlier."""
        if not self._ready():
            return False
        return (self._tk[0] if KEYED else self.cur[0][0]) <= until

    def pop(self) -> Entry | None:
        """Take the earliest entry out, or None."""
        if not self._ready():
            return None
        return self._take() if KEYED else heappop(self.cur)

    def pop_due(self, until: float) -> Entry | None:
        """Take the earliest entry out if it is for `until` or earlier, else None: the
        world's loop, once an event."""
        if not self._ready():
            return None
        if KEYED:
            if self._tk[0] > until:
                return None
            return self._take()
        if self.cur[0][0] > until:
            return None
        return heappop(self.cur)

    def _ready(self) -> bool:
        """Whether the heap holds an entry, after a refill if it was empty."""
        return (self.n > 0 if KEYED else len(self.cur) > 0) or self.refill()

    # -- the heap (cur, tk, sq) --------------------------------------------------------
    def _take(self) -> Entry:
        """Remove and return the root (the heap is not empty)."""
        cur, tk, sq = self.cur, self._tk, self._sq
        root = cur[0]
        n = self.n - 1
        self.n = n
        if n:
            cur[0] = cur[n]
            tk[0] = tk[n]
            sq[0] = sq[n]
            cur[n] = None
            self._down(0)
        else:
            cur[0] = None
        return root

    def _push(self, entry: Entry, t: float, s: int) -> None:
        """Add an entry of time t and sequence number s: sift it up from the end."""
        if self.n == len(self.cur):
            self._grow()
        cur, tk, sq = self.cur, self._tk, self._sq
        pos = self.n
        self.n = pos + 1
        while pos > 0:
            parent = (pos - 1) >> 1
            pt = tk[parent]
            if pt < t or (pt == t and sq[parent] < s):
                break
            cur[pos] = cur[parent]
            tk[pos] = pt
            sq[pos] = sq[parent]
            pos = parent
        cur[pos] = entry
        tk[pos] = t
        sq[pos] = s

    def _down(self, pos: int) -> None:
        """Sift the entry at pos down to where its children are both later."""
        cur, tk, sq = self.cur, self._tk, self._sq
        n = self.n
        entry = cur[pos]
        t = tk[pos]
        s = sq[pos]
        child = 2 * pos + 1
        while child < n:
            right = child + 1
            if right < n:
                rt = tk[right]
                lt = tk[child]
                if rt < lt or (rt == lt and sq[right] < sq[child]):
                    child = right
            ct = tk[child]
            if t < ct or (t == ct and s < sq[child]):
                break
            cur[pos] = cur[child]
            tk[pos] = ct
            sq[pos] = sq[child]
            pos = child
            child = 2 * pos + 1
        cur[pos] = entry
        tk[pos] = t
        sq[pos] = s

    def _grow(self) -> None:
        """Double the heap's room."""
        m = len(self.cur)
        self._tk = None  # (compiled: let go of the views, so that the arrays may grow)
        self._sq = None
        self.cur.extend([None] * m)
        self.tk.frombytes(bytes(8 * m))
        self.sq.frombytes(bytes(8 * m))
        self._tk = self.tk
        self._sq = self.sq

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
"""

from heapq import heapify, heappop, heappush
from typing import Any

# (time, sequence number, kind, module number, and two arguments of the kind's own)
Entry = tuple[float, int, int, int, Any, Any]


class Engine:
    __slots__ = ("cur", "far", "later", "bucket", "inv", "seq", "now")

    def __init__(self, width: float = 0.0125) -> None:
        self.cur: list[Entry] = []  # a heap: the entries of buckets up to `bucket`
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
            heappush(self.cur, entry)
            return
        waiting = self.far.get(k)
        if waiting is None:
            self.far[k] = [entry]
            heappush(self.later, k)
        else:
            waiting.append(entry)

    def refill(self) -> bool:
        """`cur` is empty: move the next bucket's entries into it (the same list object).
        False when nothing is queued at all."""
        if not self.later:
            return False
        k = heappop(self.later)
        cur = self.cur
        cur.extend(self.far.pop(k))
        heapify(cur)
        self.bucket = k
        return True

    def __len__(self) -> int:
        return len(self.cur) + sum(len(v) for v in self.far.values())

    def first(self) -> Entry | None:
        """The earliest entry, or None (the queue is left as it is, but for a refill)."""
        if not self.cur and not self.refill():
            return None
        return self.cur[0]

    def pop(self) -> Entry | None:
        """Take the earliest entry out, or None."""
        if not self.cur and not self.refill():
            return None
        return heappop(self.cur)

"""A discrete-event engine in the style of SimPy's core: a heap of (time, seq, ...) tuples.

The sequence number makes ties deterministic (first scheduled, first served) and keeps
the heap from ever comparing the payload.  No callbacks, no generators: the host that owns
the engine pops entries and dispatches on their kind itself, which is what makes the hot
loop cheap.
"""

import heapq
from typing import Any

# (time, sequence number, kind, module number, and two arguments of the kind's own)
Entry = tuple[float, int, int, int, Any, Any]


class Engine:
    __slots__ = ("heap", "seq", "now")

    def __init__(self) -> None:
        self.heap: list[Entry] = []
        self.seq = 0
        self.now = 0.0

    def at(self, t: float, kind: int, i: int, a: Any = None, b: Any = None) -> None:
        """Schedule event `kind` for module `i` at absolute time t."""
        self.seq += 1
        heapq.heappush(self.heap, (t, self.seq, kind, i, a, b))

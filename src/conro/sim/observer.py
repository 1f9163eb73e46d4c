"""The observer: the one place with the global view and the module names.

It keeps a trace of what happened (boots, topology events, what controllers noted, and
optionally every frame) as raw tuples (time, module number, what, detail), and turns them
into named JSON records only on output, so that a million-module run stays small.  The
JSON lines are byte for byte the same on every run with the same seed.  Controllers never
read any of it.
"""

import json
import os
import sys
from array import array
from collections.abc import Iterable, Iterator
from math import copysign
from typing import TYPE_CHECKING, Any, cast

from ..core.ports import NAMES

if TYPE_CHECKING:
    from .world import World


def _share_key(detail: Any) -> Any:
    """What a behaviour note's detail is kept under for sharing: two details with one key
    print alike.  (index, phase, wait) of an int and two floats: the values and each
    float's sign (equal values of one type print alike, but for 0.0 and -0.0; a NaN equals
    nothing and is never shared); anything else: its text (1, 1.0 and True are equal but
    print apart).  Cheaper than the text, which formats both floats at every note."""
    if type(detail) is tuple and len(detail) == 3:
        index, phase, wait = detail
        if type(index) is int and type(phase) is float and type(wait) is float:
            return (index, phase, copysign(1.0, phase), wait, copysign(1.0, wait))
    return repr(detail)


def mask_letters(mask: int) -> str:
    """Connector mask as letters in b, l, r, f order: 0b1001 -> 'bf'."""
    return "".join(NAMES[c] for c in range(4) if mask >> c & 1)


_CONNECTOR_NOTES = ("absent", "suspect", "bad_frame", "frame_lost")
# a topology note's (old mask, new mask), one tuple for each of the 256 pairs
_MASK_PAIRS = tuple((old, new) for old in range(16) for new in range(16))
_BATCH = 1024  # records that wait in lists before they move to the arrays
# A behaviour note's (index, phase, wait): a module each, and few distinct ones in a robot
# (the gait's phases): each kept once, by its text (1, 1.0 and True, or 0.0 and -0.0, are
# equal but print apart), up to this many.
_SHARED_MAX = 4096


class Observer:
    def __init__(
        self, frames: bool = False, joints: bool = False, notes: Iterable[str] | None = None
    ) -> None:
        """notes: the kinds of controller notes to keep (default: all).  Whatever is kept,
        `last[kind]` is the time of the latest note of each kind and `counts[kind]` their
        number, so that a benchmark can watch a million modules without a trace."""
        self.frames = frames
        self.joints = joints
        self.keep = None if notes is None else frozenset(notes)
        # The records (t, module number or -1 for the world, what, detail), kept by column
        # (`records` makes the tuples on demand): a tuple and a float object a record would
        # be about 100 bytes, and a big robot keeps two or three records a module.  The
        # newest records wait in lists (an append to a list is a C call where an array's
        # is a method looked up by name) and move to the arrays a batch at a time.
        self._t = array("d")
        self._i = array("l")
        self._what = array("B")  # index into _kinds
        self._detail: list[Any] = []
        self._new_t: list[float] = []
        self._new_i: list[int] = []
        self._new_what: list[int] = []
        self._kinds: list[str] = []
        self._code: dict[str, int] = {}
        self._shared: dict[Any, Any] = {}  # behaviour details kept, by _share_key
        self.last: dict[str, float] = {}
        self.counts: dict[str, int] = {}
        # by module number: the time its behaviour starts and the behaviour's index (-1:
        # none yet); see started()
        self._start_t = array("d")
        self._start_b = array("h")  # (a behaviour's index, or -1)
        # message kind -> frames sent again after a missing acknowledgement (the world's
        # frame counts include them): frames minus these are messages
        self.retried: dict[int, int] = {}
        self.names: list[str] | None = None

    def bind(self, world: "World") -> None:
        self.names = world.names  # append-only, so module numbers stay valid

    # -- from the world ------------------------------------------------------------------
    def note(self, t: float, i: int, what: str, detail: Any) -> None:
        if what == "behaviour":
            self._started(i, t + detail[2], detail[0])
            key = _share_key(detail)
            shared = self._shared.get(key)
            if shared is not None:
                detail = shared  # one fewer tuple and float pair kept (about 125 bytes)
            elif len(self._shared) < _SHARED_MAX:
                self._shared[key] = detail
        elif what == "retry":
            self.retried[detail[1]] = self.retried.get(detail[1], 0) + 1
        elif what == "topology":
            detail = _MASK_PAIRS[detail[0] << 4 | detail[1]]  # shared: one fewer tuple kept
        self.last[what] = t
        counts = self.counts
        counts[what] = counts.get(what, 0) + 1
        keep = self.keep
        if keep is None or what in keep:
            code = self._code.get(what)
            if code is None:
                self._keep(t, i, what, detail)  # (a kind kept for the first time)
                return
            # _keep, written out: the most frequent call of all on the observer
            self._new_t.append(t)
            self._new_i.append(i)
            self._new_what.append(code)
            self._detail.append(detail)
            if len(self._new_t) == _BATCH:
                self._settle()

    def world(self, t: float, what: str, arg: Any) -> None:
        self._keep(t, -1, what, arg)

    def frame_sent(self, t: float, i: int, c: int, data: bytes | bytearray) -> None:
        if self.frames:
            self._keep(t, i, "frame_sent", (c, len(data)))

    def frame_lost(self, t: float, i: int, c: int) -> None:
        if self.frames:
            self._keep(t, i, "frame_lost", c)

    def frame_arrived(self, t: float, i: int, c: int, data: bytes | bytearray) -> None:
        if self.frames:
            self._keep(t, i, "frame_arrived", (c, len(data)))

    def joint(self, t: float, i: int, joint: int, step: int) -> None:
        if self.joints:
            self._keep(t, i, "joint", (joint, step))

    def _keep(self, t: float, i: int, what: str, detail: Any) -> None:
        code = self._code.get(what)
        if code is None:
            code = self._code[what] = len(self._kinds)
            self._kinds.append(what)
        self._new_t.append(t)
        self._new_i.append(i)
        self._new_what.append(code)
        self._detail.append(detail)
        if len(self._new_t) == _BATCH:
            self._settle()

    def _settle(self) -> None:
        """Move the newest records into the arrays (every reader of the records calls it)."""
        self._t.fromlist(self._new_t)  # (fromlist: no iterator, one resize)
        self._i.fromlist(self._new_i)
        self._what.fromlist(self._new_what)
        self._new_t.clear()
        self._new_i.clear()
        self._new_what.clear()

    def _started(self, i: int, t: float, index: int) -> None:
        have = len(self._start_b)
        if i >= have:  # grown by half again at least, not a module at a time
            grow = max(i + 1 - have, have >> 1, 64)
            self._start_t.extend(array("d", (0.0,)) * grow)
            self._start_b.extend(array("h", (-1,)) * grow)
        self._start_t[i] = t
        self._start_b[i] = index

    # -- questions -----------------------------------------------------------------------
    @property
    def records(self) -> list[tuple[float, int, str, Any]]:
        """The kept records (t, module number or -1 for the world, what, detail) in the
        order they happened: a new list each time, made from the columns."""
        self._settle()
        kinds = self._kinds
        return [
            (t, i, kinds[w], d)
            for t, i, w, d in zip(self._t, self._i, self._what, self._detail, strict=True)
        ]

    def kept(self) -> int:
        """The number of records kept (not __len__: an empty observer would be false)."""
        return len(self._detail)

    def nbytes(self) -> int:
        """Bytes the records and start times hold: their columns, and each detail that is
        the records' own (not a shared small int, None or mask pair), once however many
        records share it."""
        self._settle()
        cols = (self._t, self._i, self._what, self._detail, self._start_t, self._start_b)
        seen = {id(x) for x in _MASK_PAIRS}
        seen.add(id(None))
        total = sum(map(sys.getsizeof, cols))
        for d in self._detail:
            if id(d) in seen:
                continue
            seen.add(id(d))
            total += sys.getsizeof(d)
            if type(d) is tuple:
                total += sum(sys.getsizeof(v) for v in d if type(v) is float)
        return total

    def started(self, i: int) -> tuple[float | None, int | None]:
        """(the time module i's latest behaviour starts, that behaviour's index), or (None,
        None) if it has been given none."""
        if i < len(self._start_b) and self._start_b[i] >= 0:
            return self._start_t[i], self._start_b[i]
        return None, None

    # -- questions -----------------------------------------------------------------------
    @property
    def detections(self) -> list[tuple[float, str, int, int]]:
        """(t, module, old mask, new mask) of every topology change a module reported."""
        names = cast(list[str], self.names)  # bound to its world by then
        return [(t, names[i], d[0], d[1]) for t, i, w, d in self.records if w == "topology"]

    # -- output --------------------------------------------------------------------------
    def dicts(self, only: Iterable[str] | None = None) -> Iterator[dict[str, Any]]:
        """The records as dicts {"t", "m", "ev", ...fields}, in the order they happened;
        only: just those of these kinds (the others are skipped before a dict is made)."""
        names = cast(list[str], self.names)  # bound to its world by then
        self._settle()
        kinds = self._kinds
        wanted = None if only is None else frozenset(only)
        for t, i, w, detail in zip(self._t, self._i, self._what, self._detail, strict=True):
            what = kinds[w]
            if wanted is not None and what not in wanted:
                continue
            rec = {"t": round(t, 9), "m": names[i] if i >= 0 else "", "ev": what}
            rec.update(_fields(what, detail))
            yield rec

    def jsonl(self) -> str:
        return "".join(self.lines())

    def lines(self) -> Iterator[str]:
        """jsonl's lines one by one, for writing a long trace without holding it whole."""
        dumps = json.dumps
        for r in self.dicts():
            yield dumps(r, sort_keys=True) + "\n"

    def write(self, path: str | os.PathLike[str]) -> None:
        with open(path, "w", encoding="utf-8") as fh:
            fh.writelines(self.lines())


def _fields(what: str, detail: Any) -> dict[str, Any]:
    if what == "topology":
        return {"old": mask_letters(detail[0]), "new": mask_letters(detail[1])}
    if what == "app":
        return {"c": NAMES[detail[0]], "data": bytes(detail[1]).hex()}
    if what in _CONNECTOR_NOTES:
        return {"c": NAMES[detail]}
    if what in ("dock", "undock"):
        return {"c": NAMES[detail[0]], "ok": detail[1]}
    if what in ("gave_up", "retry"):
        return {"c": NAMES[detail[0]], "kind": detail[1]}
    if what in ("frame_sent", "frame_arrived"):
        return {"c": NAMES[detail[0]], "n": detail[1]}
    if what == "joint":
        return {"joint": detail[0], "step": detail[1]}
    if detail is None:
        return {}
    return {"arg": _plain(detail)}


def _plain(x: Any) -> Any:
    if isinstance(x, bytes | bytearray):
        return x.hex()
    if isinstance(x, tuple | list):
        return [_plain(v) for v in x]
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    return x

"""The observer: the one place with the global view and the module names.

It keeps a trace of what happened (boots, topology events, what controllers noted, and
optionally every frame) as raw tuples (time, module number, what, detail), and turns them
into named JSON records only on output, so that a million-module run stays small.  The
JSON lines are byte for byte the same on every run with the same seed.  Controllers never
read any of it.
"""

import json
import os
from collections.abc import Iterable, Iterator
from typing import TYPE_CHECKING, Any, cast

from ..core.ports import NAMES

if TYPE_CHECKING:
    from .world import World


def mask_letters(mask: int) -> str:
    """Connector mask as letters in b, l, r, f order: 0b1001 -> 'bf'."""
    return "".join(NAMES[c] for c in range(4) if mask >> c & 1)


_CONNECTOR_NOTES = ("absent", "suspect", "bad_frame", "frame_lost")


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
        # (t, module number or -1 for the world, what, detail)
        self.records: list[tuple[float, int, str, Any]] = []
        self.last: dict[str, float] = {}
        self.counts: dict[str, int] = {}
        # module number -> (time its behaviour starts, behaviour index)
        self.started: dict[int, tuple[float, int]] = {}
        # message kind -> frames sent again after a missing acknowledgement (the world's
        # frame counts include them): frames minus these are messages
        self.retried: dict[int, int] = {}
        self.names: list[str] | None = None

    def bind(self, world: "World") -> None:
        self.names = world.names  # append-only, so module numbers stay valid

    # -- from the world ------------------------------------------------------------------
    def note(self, t: float, i: int, what: str, detail: Any) -> None:
        if what == "behaviour":
            self.started[i] = (t + detail[2], detail[0])
        elif what == "retry":
            self.retried[detail[1]] = self.retried.get(detail[1], 0) + 1
        self.last[what] = t
        self.counts[what] = self.counts.get(what, 0) + 1
        if self.keep is None or what in self.keep:
            self.records.append((t, i, what, detail))

    def world(self, t: float, what: str, arg: Any) -> None:
        self.records.append((t, -1, what, arg))

    def frame_sent(self, t: float, i: int, c: int, data: bytes | bytearray) -> None:
        if self.frames:
            self.records.append((t, i, "frame_sent", (c, len(data))))

    def frame_lost(self, t: float, i: int, c: int) -> None:
        if self.frames:
            self.records.append((t, i, "frame_lost", c))

    def frame_arrived(self, t: float, i: int, c: int, data: bytes | bytearray) -> None:
        if self.frames:
            self.records.append((t, i, "frame_arrived", (c, len(data))))

    def joint(self, t: float, i: int, joint: int, step: int) -> None:
        if self.joints:
            self.records.append((t, i, "joint", (joint, step)))

    # -- questions -----------------------------------------------------------------------
    @property
    def detections(self) -> list[tuple[float, str, int, int]]:
        """(t, module, old mask, new mask) of every topology change a module reported."""
        names = cast(list[str], self.names)  # bound to its world by then
        return [(t, names[i], d[0], d[1]) for t, i, w, d in self.records if w == "topology"]

    # -- output --------------------------------------------------------------------------
    def dicts(self) -> Iterator[dict[str, Any]]:
        """The records as dicts {"t", "m", "ev", ...fields}, in the order they happened."""
        names = cast(list[str], self.names)  # bound to its world by then
        for t, i, what, detail in self.records:
            rec = {"t": round(t, 9), "m": names[i] if i >= 0 else "", "ev": what}
            rec.update(_fields(what, detail))
            yield rec

    def jsonl(self) -> str:
        return "".join(json.dumps(r, sort_keys=True) + "\n" for r in self.dicts())

    def write(self, path: str | os.PathLike[str]) -> None:
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(self.jsonl())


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

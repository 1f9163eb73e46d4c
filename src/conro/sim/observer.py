"""The observer: the one place with the global view and the module names.

It keeps a trace of what happened (boots, topology events, what controllers noted, and
optionally every frame), as plain records that serialise to JSON lines byte for byte the
same on every run with the same seed.  Controllers never read it.
"""

import json

from ..core.ports import NAMES


def mask_letters(mask):
    """Connector mask as letters in b, l, r, f order: 0b1001 -> 'bf'."""
    return "".join(NAMES[c] for c in range(4) if mask >> c & 1)


class Observer:
    def __init__(self, frames=False, joints=False):
        self.frames = frames
        self.joints = joints
        self.records = []
        self.names = None
        self.detections = []  # (t, module, old mask, new mask) of every topology change

    def bind(self, world):
        self.names = world.names

    def _add(self, t, who, ev, **fields):
        rec = {"t": round(t, 9), "m": who, "ev": ev}
        rec.update(fields)
        self.records.append(rec)

    # -- from the world ------------------------------------------------------------------
    def note(self, t, i, what, detail):
        name = self.names[i]
        if what == "topology":
            old, new = detail
            self.detections.append((t, name, old, new))
            self._add(t, name, "topology", old=mask_letters(old), new=mask_letters(new))
        elif what == "app":
            c, payload = detail
            self._add(t, name, "app", c=NAMES[c], data=bytes(payload).hex())
        elif what in ("absent", "retry", "bad_frame", "dock", "undock"):
            self._add(t, name, what, c=NAMES[detail])
        elif what == "gave_up":
            self._add(t, name, what, c=NAMES[detail[0]], kind=detail[1])
        else:
            self._add(t, name, what, detail=_plain(detail))

    def world(self, t, what, arg):
        self._add(t, "", what, arg=_plain(arg))

    def frame_sent(self, t, i, c, data):
        if self.frames:
            self._add(t, self.names[i], "frame_sent", c=NAMES[c], n=len(data))

    def frame_lost(self, t, i, c):
        if self.frames:
            self._add(t, self.names[i], "frame_lost", c=NAMES[c])

    def frame_arrived(self, t, i, c, data):
        if self.frames:
            self._add(t, self.names[i], "frame_arrived", c=NAMES[c], n=len(data))

    def joint(self, t, i, joint, step):
        if self.joints:
            self._add(t, self.names[i], "joint", joint=joint, step=step)

    # -- output --------------------------------------------------------------------------
    def jsonl(self):
        return "".join(json.dumps(r, sort_keys=True) + "\n" for r in self.records)

    def write(self, path):
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(self.jsonl())


def _plain(x):
    if isinstance(x, bytes | bytearray):
        return x.hex()
    if isinstance(x, tuple | list):
        return [_plain(v) for v in x]
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    return x

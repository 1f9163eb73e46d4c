"""The capture rule: when a DOCK on a connector finds a partner, in every host.

A dock succeeds with the nearest free connector of the other kind (a back connector for
l, r, f; a male one for b) that lies within `capture_distance` of it, faces it within
`capture_angle` (the two outward normals nearly opposite) and is the same way up within
the same angle (CONRO's connectors latch in one orientation).
"""

import math
from collections.abc import Hashable, Iterable
from typing import TypeVar

import numpy as np

from ..core.ports import B
from .frames import ConnectorPose, Dimensions


def meets(mm: Dimensions, here: ConnectorPose, there: ConnectorPose) -> tuple[bool, float]:
    """(ok, distance) for two connector poses (point, outward normal, up)."""
    dist = float(np.linalg.norm(there[0] - here[0]))
    cos_limit = math.cos(math.radians(mm.capture_angle))
    ok = (
        dist <= mm.capture_distance
        and -float(here[1] @ there[1]) >= cos_limit  # facing each other
        and float(here[2] @ there[2]) >= cos_limit  # and the same way up
    )
    return ok, dist


K = TypeVar("K", bound=Hashable)


def dock_partner(
    mm: Dimensions, c: int, here: ConnectorPose, candidates: Iterable[tuple[K, int, ConnectorPose]]
) -> K | None:
    """The key of the candidate that a DOCK on connector c (at pose `here`) captures, or
    None.  `candidates` yields (key, connector, pose) of free connectors; those of the
    same kind as c are skipped.  On a tie in distance the later candidate wins."""
    best: K | None = None
    best_dist = mm.capture_distance
    for key, cj, pose in candidates:
        if (cj == B) == (c == B):
            continue
        ok, dist = meets(mm, here, pose)
        if ok and dist <= best_dist:
            best, best_dist = key, dist
    return best


__all__ = ["dock_partner", "meets"]

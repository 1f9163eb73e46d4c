"""Centre-of-mass paths: sampled on a fixed schedule, cut into epochs on request."""

import bisect
import math
from collections.abc import Collection
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    from .body import MujocoBody


class Motion:
    def __init__(self, body: "MujocoBody") -> None:
        self.body = body  # what the samples are read from
        self.times: list[float] = []
        # per sample: every physics slot's centre of mass (n x 3)
        self.coms: list[npt.NDArray[np.float64]] = []
        self.next = 0.0

    def tick(self, t: float) -> None:
        if t + 1e-9 >= self.next:
            self.sample(t)

    def sample(self, t: float) -> None:
        """Record every module's centre of mass now (a sample at the same time is redone)."""
        w = self.body
        com = w.d.subtree_com[w.back_id].copy()
        if self.times and self.times[-1] == t:
            self.coms[-1] = com
        else:
            self.times.append(t)
            self.coms.append(com)
        self.next = t + w.mm.sample_period

    def fields(
        self, comp: Collection[int], start: float, end: float, converged_at: float | None
    ) -> dict[str, Any]:
        """displacement_m (horizontal, whole epoch), speed_cm_per_min (from the moment the
        component's gait converged, or the epoch's start), and the path [[t, x, y], ...]."""
        w = self.body
        if self.times[-1] < w.t_phys:
            self.sample(w.t_phys)
        # Events are handled at the end of a control period, so the sample taken when an
        # epoch closes is at most one period after its nominal end (and the next epoch's
        # first sample is that one, or the one a hand move redid at the same time).
        period = w.mm.control_period
        first = bisect.bisect_left(self.times, start - 1e-9)
        last = bisect.bisect_right(self.times, end + period - 1e-9) - 1
        slots = [w.slot[i] for i in comp]
        path = []
        for k in range(first, last + 1):
            c = self.coms[k][slots].mean(axis=0)
            path.append([round(self.times[k], 3), round(float(c[0]), 4), round(float(c[1]), 4)])
        if not path:
            return {"displacement_m": None, "speed_cm_per_min": None, "path": []}
        disp = math.dist(path[0][1:], path[-1][1:])
        since = start if converged_at is None else max(start, converged_at)
        k0 = min(bisect.bisect_left(self.times, since - 1e-9, first, last + 1), last)
        p0 = path[k0 - first]
        span = path[-1][0] - p0[0]
        speed = math.dist(p0[1:], path[-1][1:]) / span * 6000.0 if span >= 1.0 else None
        return {
            "displacement_m": round(disp, 4),
            "speed_cm_per_min": None if speed is None else round(speed, 2),
            "path": path,
        }


__all__ = ["Motion"]

"""What a docking connector's infrared receiver senses of the partner emitters around it.

Each CONRO connector face carries an IR emitter and a receiver (the paper: "a pair of
infrared transmitters/receivers ... to support communication as well as docking
guidance").  The model, per emitter of a free connector of the other kind:

* strength = (1 - d / range)^2 * cos(a)^k * cos(e)^k, zero beyond `range` or past 90
  degrees, where d is the distance between the two connector points, a the angle off the
  receiver's axis (its outward normal) at which the emitter lies, and e the angle off the
  emitter's axis at which the receiver lies (both cones narrow with k = `sharpness`).
  Emitter and receiver sit `depth` behind their faces, and the angles are taken between
  those points: two faces that nearly touch see each other on axis, not at a slant;
  quantised to 0..255 (an 8-bit converter), with relative gaussian noise `noise`;
* the bearing: the direction to the emitter in the receiver's own frame (x its normal,
  y to its left, z up), as two coarse signed steps, horizontal (positive: to the left)
  and vertical (positive: up), each `bearing_step` degrees wide and at most
  +-`bearing_steps`, after gaussian noise of `bearing_noise` degrees;
* the strongest emitter is the one reported; with probability `loss` (and always below
  `floor`) nothing is sensed.

Deterministic: every random draw comes from the `random.Random` the host passes in
(seeded from the scenario's seed).  The controller gets only the Reading.
"""

import math
import random
from collections.abc import Iterable
from typing import NamedTuple

import numpy as np

from ..core.ports import B
from .frames import ConnectorPose, Vec
from .receiver import Infrared


class Reading(NamedTuple):
    strength: int  # 0..255
    horizontal: int  # bearing steps, positive: the emitter is to the receiver's left
    vertical: int  # bearing steps, positive: the emitter is above the receiver's axis


def _angle(u: Vec, v: Vec) -> float:
    return math.acos(max(-1.0, min(1.0, float(u @ v))))


def signal(ir: Infrared, here: ConnectorPose, there: ConnectorPose) -> tuple[float, float, float]:
    """(strength 0..1, horizontal degrees, vertical degrees) of emitter `there` seen by
    receiver `here` (connector poses: point, outward normal, up), without noise."""
    point, normal, up = here
    dist = float(np.linalg.norm(there[0] - point))
    if dist >= ir.range:
        return 0.0, 0.0, 0.0
    d = (there[0] - ir.depth * there[1]) - (point - ir.depth * normal)
    gap = float(np.linalg.norm(d))
    if gap == 0.0:  # emitter and receiver at one point (depth 0, faces together): on axis
        return (1 - dist / ir.range) ** 2, 0.0, 0.0
    u = d / gap
    off_receiver = _angle(normal, u)
    off_emitter = _angle(there[1], -u)
    if off_receiver >= math.pi / 2 or off_emitter >= math.pi / 2:
        return 0.0, 0.0, 0.0
    k = ir.sharpness
    strength = (1 - dist / ir.range) ** 2 * (math.cos(off_receiver) * math.cos(off_emitter)) ** k
    left = np.cross(up, normal)
    x, y, z = float(u @ normal), float(u @ left), float(u @ up)
    return strength, math.degrees(math.atan2(y, x)), math.degrees(math.atan2(z, x))


def sense(
    ir: Infrared,
    c: int,
    here: ConnectorPose,
    emitters: Iterable[tuple[int, ConnectorPose]],
    rng: random.Random,
) -> Reading | None:
    """The Reading of a DOCK-bound connector c at pose `here`, or None (nothing sensed).
    `emitters` yields (connector, pose) of the free connectors around; those of the same
    kind as c are not its partners and are ignored."""
    best = None
    for cj, pose in emitters:
        if (cj == B) == (c == B):
            continue
        s = signal(ir, here, pose)
        if s[0] > 0 and (best is None or s[0] > best[0]):
            best = s
    lost = rng.random() < ir.loss  # drawn always, so that the stream does not depend on it
    n_strength, n_h, n_v = rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)
    if best is None or lost:
        return None
    strength = round(255 * min(1.0, max(0.0, best[0] * (1 + ir.noise * n_strength))))
    if strength < ir.floor:
        return None
    lim = ir.bearing_steps

    def steps(deg: float) -> int:
        return max(-lim, min(lim, round(deg / ir.bearing_step)))

    return Reading(
        strength,
        steps(best[1] + ir.bearing_noise * n_h),
        steps(best[2] + ir.bearing_noise * n_v),
    )


__all__ = ["Infrared", "Reading", "sense", "signal"]

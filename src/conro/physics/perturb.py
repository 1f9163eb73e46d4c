"""Imperfect modules for benchmarks: servos whose zero is off, as hand-built ones are.

Every servo of the robot reaches its commanded angle plus a fixed error drawn uniformly
within +-`degrees` from a generator seeded by `seed`, so a planned pose comes out a
little wrong (around a ring the errors add up) and docking guidance must find the
partner connector anyway.  Applied before the run; the servos' present targets move with
it, so the robot starts in its perturbed pose.
"""

import math
import random
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .world import PhysicsWorld


def servo_zero_errors(world: "PhysicsWorld", seed: int, degrees: float) -> None:
    body = world.body
    rng = random.Random(seed * 7919 + 17)
    for u in range(len(body.zero_error)):
        error = math.radians(rng.uniform(-degrees, degrees))
        body.target[u] += error - body.zero_error[u]
        body.zero_error[u] = error


__all__ = ["servo_zero_errors"]

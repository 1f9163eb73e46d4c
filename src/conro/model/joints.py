"""Model-level joint helpers: validated conversions around conro.core.joints.

The core clamps silently (a controller must never crash on a bad number); users and
scenario files instead deserve a ValueError when they ask for an impossible step.
"""

import math

from conro.core.joints import (
    DEG_PER_STEP,
    JOINT_NAMES,
    PITCH,
    RANGE_DEG,
    STEP_MAX,
    STEP_MIN,
    STEP_STRAIGHT,
    YAW,
    clamp_step,
    step_to_deg,
)

__all__ = [
    "PITCH",
    "YAW",
    "JOINT_NAMES",
    "STEP_MIN",
    "STEP_MAX",
    "STEP_STRAIGHT",
    "RANGE_DEG",
    "DEG_PER_STEP",
    "DEG_MIN",
    "DEG_MAX",
    "clamp_step",
    "check_step",
    "joint_index",
    "steps_to_deg",
    "deg_to_steps",
]

DEG_MIN = step_to_deg(STEP_MIN)  # -65.0: the angle of step 0
DEG_MAX = step_to_deg(STEP_MAX)  # +65.0: the angle of step 254


def check_step(step):
    """Return `step` if it is an integer in 0..254, else raise ValueError."""
    # bool is an int subclass but "True steps" is always a caller bug.
    if isinstance(step, bool) or not isinstance(step, int):
        raise ValueError(f"joint step {step!r} is not an integer")
    if not STEP_MIN <= step <= STEP_MAX:
        raise ValueError(f"joint step {step} is outside {STEP_MIN}..{STEP_MAX}")
    return step


def joint_index(joint):
    """Joint number from 'pitch'/'yaw' or 0/1; ValueError otherwise."""
    if isinstance(joint, int) and not isinstance(joint, bool) and joint in (PITCH, YAW):
        return joint
    if joint in JOINT_NAMES:
        return JOINT_NAMES.index(joint)
    raise ValueError(f"unknown joint {joint!r} (expected pitch or yaw)")


def steps_to_deg(step):
    """Angle from straight, in degrees, of a valid step."""
    return step_to_deg(check_step(step))


def deg_to_steps(deg, clamp=False):
    """Nearest step for an angle from straight.

    Angles beyond the servo range (about +-65 degrees) raise ValueError, unless `clamp`
    is true, in which case they give the nearest end of the range.
    """
    if isinstance(deg, bool) or not isinstance(deg, int | float) or math.isnan(deg):
        raise ValueError(f"joint angle {deg!r} is not a number")
    x = deg / DEG_PER_STEP + STEP_STRAIGHT
    if clamp:
        x = min(max(x, STEP_MIN), STEP_MAX)  # before round(): round(inf) would raise
    elif not STEP_MIN - 0.5 <= x <= STEP_MAX + 0.5:
        raise ValueError(f"joint angle {deg!r} degrees is outside {DEG_MIN:.1f}..{DEG_MAX:.1f}")
    return clamp_step(round(x))

"""Joint numbering and the step scale of CONRO's servos.

Each module has a pitch joint (DOF1) and a yaw joint (DOF2), commanded in integer steps
0..254 over about 0..130 degrees; step 127 is straight.
"""

PITCH = 0
YAW = 1
JOINT_NAMES = ("pitch", "yaw")

STEP_MIN = 0
STEP_MAX = 254
STEP_STRAIGHT = 127
RANGE_DEG = 130.0
DEG_PER_STEP = RANGE_DEG / STEP_MAX


def clamp_step(step):
    step = int(step)
    if step < STEP_MIN:
        return STEP_MIN
    if step > STEP_MAX:
        return STEP_MAX
    return step


def step_to_deg(step):
    """Angle from straight, in degrees (negative below step 127)."""
    return (step - STEP_STRAIGHT) * DEG_PER_STEP


def deg_to_step(deg):
    """Nearest step for an angle from straight, clamped to 0..254."""
    return clamp_step(round(deg / DEG_PER_STEP + STEP_STRAIGHT))

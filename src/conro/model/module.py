"""The internal state of one CONRO module: joints and message counts.

Hosts and observers keep one ModuleState per module; `__slots__` because a simulated
robot may have a great many of them.
"""

from conro.model.joints import (
    JOINT_NAMES,
    PITCH,
    STEP_STRAIGHT,
    check_step,
    clamp_step,
    joint_index,
)


class ModuleState:
    """Current pitch and yaw (in steps) and the counts of messages sent and received."""

    __slots__ = ("pitch", "yaw", "messages_sent", "messages_received")

    def __init__(self, pitch=STEP_STRAIGHT, yaw=STEP_STRAIGHT):
        self.pitch = check_step(pitch)
        self.yaw = check_step(yaw)
        self.messages_sent = 0
        self.messages_received = 0

    def joint(self, joint):
        """Current step of joint 'pitch'/'yaw' (or 0/1)."""
        return self.pitch if joint_index(joint) == PITCH else self.yaw

    def move(self, joint, step, clamp=False):
        """Set a joint to `step` and return the step taken.

        Out-of-range steps raise ValueError, or are clamped to 0..254 when `clamp` is
        true (what a servo does with a command past its end stop).
        """
        j = joint_index(joint)
        step = clamp_step(step) if clamp else check_step(step)
        if j == PITCH:
            self.pitch = step
        else:
            self.yaw = step
        return step

    def count_sent(self, n=1):
        self.messages_sent += n

    def count_received(self, n=1):
        self.messages_received += n

    def copy(self):
        other = ModuleState(self.pitch, self.yaw)
        other.messages_sent = self.messages_sent
        other.messages_received = self.messages_received
        return other

    def to_dict(self):
        return {
            JOINT_NAMES[0]: self.pitch,
            JOINT_NAMES[1]: self.yaw,
            "messages_sent": self.messages_sent,
            "messages_received": self.messages_received,
        }

    def __eq__(self, other):
        if not isinstance(other, ModuleState):
            return NotImplemented
        return self.to_dict() == other.to_dict()

    __hash__ = None  # mutable

    def __repr__(self):
        return (
            f"ModuleState(pitch={self.pitch}, yaw={self.yaw}, "
            f"sent={self.messages_sent}, received={self.messages_received})"
        )

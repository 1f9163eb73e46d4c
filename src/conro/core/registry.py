"""What every layer of the controller and every host must agree on, in one place: message
kinds, timer slots and the keys that carry them.  (The tunables are in params.py.)

A message kind is the 6-bit number in a frame's header (wire.py).  A timer key is

    key = token << SLOT_BITS | slot

where the slot says whose timer it is and the token lets its owner recognise a timer it
has since replaced (the host never cancels anything).
"""

# -- message kinds --------------------------------------------------------------------------
K_PING = 1  # probing by communication: an empty message that proves the link (link.py)
K_APP = 2  # opaque bytes from the host, handed up (tests, tools)
K_EXPLORE = 3  # negotiation (negotiation.py, messages.py)
K_ECHO = 4
K_START = 5
K_SYNC = 6  # the root's periodic time reference
K_PLAN = 7  # a reconfiguration step on its way (plan.py)
K_PLAN_DONE = 8  # its outcome on the way back
K_MOVE = 9  # a joint motion of a plan on its way (plan.py, motion.py)

KIND_NAMES = (
    "kind0",
    "ping",
    "app",
    "explore",
    "echo",
    "start",
    "sync",
    "plan",
    "plan_done",
    "move",
)
NEGOTIATION_KINDS = (K_EXPLORE, K_ECHO, K_START)
STAMPED_KINDS = (K_START, K_SYNC)  # their last 4 bytes are an age, written as they leave


def kind_name(kind):
    return KIND_NAMES[kind] if 0 < kind < len(KIND_NAMES) else "kind%d" % kind


# -- timer slots ----------------------------------------------------------------------------
SLOT_BITS = 4
SLOT_MASK = (1 << SLOT_BITS) - 1
# slots 0..3: the link layer's handshake machine of connector 0..3
SLOT_PROBE = 4  # the probing tick (token 0: it is never replaced)
SLOT_BEHAVIOUR = 5  # the running behaviour's next keyframe
SLOT_SYNC = 6  # the root's next SYNC
SLOT_PLAN = 7  # the deadline of a reconfiguration step
SLOT_MOTION = 8  # the next whole step of a plan's joint motion
SLOT_NAMES = (
    "link b",
    "link l",
    "link r",
    "link f",
    "probe",
    "behaviour",
    "sync",
    "plan",
    "motion",
)
TOKEN_MASK = 0xFFFF  # tokens wrap: a timer lives far less than 65,536 replacements


# (The functions spell SLOT_BITS, SLOT_MASK and TOKEN_MASK out: in the compiled build they
# are C arithmetic, registry.pxd, where the names would be Python lookups; a test pins that
# they agree.)
def timer_key(token, slot):
    return token << 4 | slot


def key_slot(key):
    return key & 15


def key_token(key):
    return key >> 4


def next_token(token):
    return (token + 1) & 0xFFFF


TICK_KEY = timer_key(0, SLOT_PROBE)  # the key of every probing tick

"""Tasks as the controller knows them: a code, a priority, and (for reconfigure) a plan.

A task is the tuple (code, priority).  The host turns the user's names into codes; the
controller only compares and forwards them.
"""

NONE = 0
MOVE = 1
STOP = 2
RECONFIGURE = 3

TASK_NAMES = ("none", "move", "stop", "reconfigure")

PRIORITY_MIN = -32768
PRIORITY_MAX = 32767


def task_code(name):
    for code in range(1, len(TASK_NAMES)):
        if TASK_NAMES[code] == name:
            return code
    raise ValueError("unknown task %r (expected move, stop or reconfigure)" % (name,))


def make_task(name, priority=0):
    if not PRIORITY_MIN <= priority <= PRIORITY_MAX:
        raise ValueError("task priority %r out of range" % (priority,))
    return (task_code(name), priority)


def task_name(code):
    return TASK_NAMES[code] if 0 <= code < len(TASK_NAMES) else "task%d" % code

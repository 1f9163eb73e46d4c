# Cython declarations for negotiation.py (the optional compiled build, setup.py).  The .py
# file is the source and runs as it is on CPython and MicroPython; this only makes the
# negotiation an extension type, whose attributes are C fields (each a slot descriptor's
# lookup on a Python class) and whose methods call one another directly.  `ctl` is the
# Controller (a cycle of cimports, as the link's), so that its calls back (a message to
# send, the behaviour to start) are C calls; a test's stand-in subclasses it.  Python
# objects: the task, the keys, the
# counts, the roles, the sync token.  C fields: the lead and the time reference (doubles:
# a float object of its own each, per module, otherwise; they are only ever floats), what
# is known of the neighbours (four C bytes: a bytearray of its own otherwise), and the
# numbers that fit the frames' fields: the newest epoch and generation heard, total,
# depth, axial, masks, flags, gait, state, parent (160 bytes a module instead of 240).

from conro.core.controller cimport Controller
from conro.core.messages cimport encode_echo, encode_explore, encode_start, encode_sync

cdef class Negotiation:
    cdef public Controller ctl
    cdef public object task
    cdef public object key
    cdef public object acc
    cdef public object found
    cdef public object role
    cdef public object sync_token
    cdef public object heard
    cdef public double lead
    cdef public double ref
    # (the narrow numbers last, as the frames carry them: the key's epoch and generation,
    # START's total and depth as 32-bit unsigned, its axial offset signed; connector
    # masks, the ECHO's flags, the gait and the state a byte each, the parent connector
    # -1 to 3)
    cdef public unsigned int max_epoch
    cdef public unsigned int max_gen
    cdef public unsigned int total
    cdef public unsigned int depth
    cdef public int axial
    cdef public bint root
    cdef unsigned char remote[4]
    cdef public signed char parent
    cdef public unsigned char waiting
    cdef public unsigned char sent
    cdef public unsigned char children
    cdef public unsigned char mask
    cdef public unsigned char flags
    cdef public unsigned char gait
    cdef public unsigned char state

    cpdef give(self, now, task, priority, out)
    cpdef initiate(self, now, task, priority, out, gen=*)
    cpdef _info(self, c)
    cpdef _join(self, now, task, key, parent, out)
    cpdef on_explore(self, now, c, task, key, info, out)
    cpdef _hear(self, c, task, key, info)
    cpdef heard_priority(self)
    cpdef replay_heard(self, now, out)
    cpdef on_echo(self, now, c, key, info, counts, flags, role, out)
    cpdef on_start(self, now, c, task, key, info, total, depth, gait, role, axial, lead, age, out)
    cpdef on_sync(self, now, c, key, age, out)
    cpdef _check(self, now, out)
    cpdef _done(self, now, out)
    cpdef _send_start(self, now, c, out)
    cpdef stamp_age(self, now, transit)
    cpdef _arm_sync(self, now, out, delay=*)
    cpdef on_sync_timer(self, now, token, out)
    cpdef _send_sync(self, now, out)
    cpdef topology_changed(self, now, out)

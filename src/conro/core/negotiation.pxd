# Cython declarations for negotiation.py (the optional compiled build, setup.py).  The .py
# file is the source and runs as it is on CPython and MicroPython; this only makes the
# negotiation an extension type, whose attributes are C fields (each a slot descriptor's
# lookup on a Python class) and whose methods call one another directly.  Everything
# stays a Python object: `ctl` (tests drive it with a stand-in for the controller), the
# keys, the counts and the times, but for the lead and the time reference: C doubles (a
# float object of its own each, per module, otherwise; they are only ever floats), and
# what is known of the neighbours: four C bytes (a bytearray of its own otherwise).

cdef class Negotiation:
    cdef public object ctl
    cdef public object task
    cdef public object key
    cdef public object max_epoch
    cdef public object max_gen
    cdef public object parent
    cdef public object waiting
    cdef public object sent
    cdef public object children
    cdef public object mask
    cdef unsigned char remote[4]
    cdef public object acc
    cdef public object flags
    cdef public object found
    cdef public object state
    cdef public object root
    cdef public object total
    cdef public object depth
    cdef public object gait
    cdef public object role
    cdef public object axial
    cdef public double lead
    cdef public double ref
    cdef public object sync_token
    cdef public object heard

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

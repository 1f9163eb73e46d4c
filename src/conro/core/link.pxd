# Cython declarations for link.py (the optional compiled build, setup.py).  The .py file
# is the source and runs as it is on CPython and MicroPython; this only makes the link
# layer an extension type with C fields.  `up` stays any object (tests drive the machine
# with stand-ins for the controller); connector numbers are C longs.  The bytes, the
# tokens and the times are C arrays in the object (no bytearray or array objects of their
# own: 81 bytes a module for the bytes alone); they are not attributes from Python (a copy
# would take writes silently): fields(), words() and times() read them.

cimport cython
from conro.core.params cimport LinkParams
from conro.core.rng cimport Rng

# The table's width (events per state), read at every dispatch: a C constant.
cdef long _EVENTS

cdef class Link:
    cdef public object up
    cdef public LinkParams p
    cdef public Rng rng
    cdef public object sigs
    cdef unsigned char b[24]
    cdef unsigned short h[8]
    cdef double t[8]
    cdef public object queue
    cdef public object illegal

    cpdef send(self, now, long c, kind, payload, out)
    @cython.locals(b=cython.p_uchar)  # the bytes in place (a copy of them otherwise)
    cpdef long busy_mask(self) except? -1
    cpdef on_line(self, now, long c, level, out)
    cpdef on_frame(self, now, long c, data, out)
    cpdef on_timer(self, now, long c, token, out)
    cpdef bint armed(self, long c, token) except -1
    @cython.locals(state=cython.long)
    cpdef _fire(self, now, long c, long event, out)
    # the table's guards and actions, and their helpers: called from _fire through the
    # table (as Python callables) and from one another (directly)
    cpdef _after_last_byte(self, now, long c)
    cpdef _line_held_dead(self, now, long c)
    cpdef _nothing(self, now, long c, out)
    cpdef _answer(self, now, long c, out)
    cpdef _request(self, now, long c, out)
    cpdef _answer_pending(self, now, long c, out)
    cpdef _transmit(self, now, long c, out)
    cpdef _take(self, now, long c, out)
    cpdef _absent(self, now, long c, out)
    cpdef _delivered(self, now, long c, out)
    cpdef _retry(self, now, long c, out)
    cpdef _acknowledge(self, now, long c, out)
    cpdef _wait_out(self, now, long c, out)
    cpdef _resume(self, now, long c, out)
    cpdef _timer(self, now, long c, delay, out)
    cpdef _pop(self, long c)
    cpdef _drop_queue(self, long c)

# Cython declarations for link.py (the optional compiled build, setup.py).  The .py file
# is the source and runs as it is on CPython and MicroPython; this only makes the link
# layer an extension type with C fields.  `up` is the Controller (or None), so that the
# callbacks of every handshake are C calls; a stand-in for it (tests) subclasses
# Controller in Python and overrides the callbacks.  Connector numbers are C longs.  The
# bytes, the tokens and the times are C arrays in the object (no bytearray or array
# objects of their own: 81 bytes a module for the bytes alone); they are not attributes
# from Python (a copy would take writes silently): fields(), words() and times() read them.

cimport cython
from conro.core.controller cimport Controller
from conro.core.params cimport LinkParams
from conro.core.registry cimport next_token, timer_key
from conro.core.rng cimport Rng
from conro.core.wire cimport decode_frame, encode_frame

# The table's width (events per state), and the numbers of its guards and actions, read
# at every dispatch: C constants (not module attributes in this build: the names' order in
# ACTION_NAMES and GUARD_NAMES is what outside readers go by).
cdef long _EVENTS
cdef long NO_GUARD, G_AFTER_LAST_BYTE, G_LINE_HELD_DEAD
cdef long A_NOTHING, A_ANSWER, A_TRANSMIT, A_ACKNOWLEDGE, A_DELIVERED, A_REQUEST, A_TAKE
cdef long A_RESUME, A_ABSENT, A_RETRY, A_WAIT_OUT
cdef tuple _RAISE, _DROP
# What a new Link's arrays start as: C arrays too, so that its copies of them are three
# memcpy (converted from Python objects, they cost 3,800 instructions a link)
cdef unsigned char _NEW_B[24]
cdef unsigned short _NEW_H[8]
cdef double _NEW_T[8]

cdef class Link:
    cdef public Controller up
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
    @cython.locals(state=cython.long, guard=cython.long, action=cython.long)
    cpdef _fire(self, now, long c, long event, out)
    cpdef bint _guard(self, long guard, now, long c) except -1
    cpdef _act(self, long action, now, long c, out)
    # the table's guards and actions, and their helpers: called from _act and _guard by
    # number, and from one another (all directly)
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

# Cython declarations for probing.py (the optional compiled build, setup.py).  The .py
# file is the source and runs as it is on CPython and MicroPython; these only give the
# compiled module C types.  Connector masks are C chars (four bits, or -1 for none) and
# small counters C ints (ticks stops at the settling count; illegal counts events; prior
# and misses are at most max_misses); the silence
# limit and margins are C doubles (the same IEEE doubles as Python's floats); counts that
# could grow without bound (lost) and the times handed in stay Python objects (but the
# `now` of tick and of pulse, C doubles that are only compared and stored as doubles).
# The evidence times and the signatures heard are C arrays in the object (no array
# objects of their own: four allocations fewer per module, and C reads); they are not
# attributes from Python (a list copy would take writes silently): evidence() and
# signatures() read them.

cimport cython
from conro.core.params cimport LinkParams

# The table's action numbers, compared at every step: C constants (not module attributes
# in this build: ACTION_NAMES' order is what outside readers go by)
cdef long A_NOTHING, A_APPEAR, A_SUSPECT, A_CONFIRM, A_VANISH, A_FORGET, A_SWAPPED

# What a new prober's evidence and signatures heard start as: C arrays, copied by memcpy
# (NEVER and NO_SIG: probing.py)
cdef double _NO_EVIDENCE[8]
cdef unsigned short _NONE_HEARD[4]

cdef class Prober:
    # (objects, then doubles, then the narrower numbers: no padding between them)
    cdef public LinkParams p
    cdef public object lost
    cdef public tuple sigs
    cdef public object _cache
    cdef double last_ev[8]
    cdef public double limit
    cdef public double since
    cdef public double lossy_gap
    cdef public double fresh
    cdef public double any_comm
    cdef public int prior
    cdef public int misses
    cdef public int ticks
    cdef public int illegal
    cdef unsigned short heard[4]
    cdef public signed char topo
    cdef public signed char suspect
    cdef public signed char swapped
    cdef public signed char alert
    cdef public signed char _ping
    cdef public signed char _cache_mask

    @cython.locals(gap=cython.double)
    cpdef pulse(self, double now, long c, sig)
    cpdef hear(self, long c, sig)
    cpdef answered(self, now, long c, out)
    @cython.locals(ev=cython.p_double)
    cpdef communicated(self, now, long c)
    cpdef received(self, now, long c, out)
    cpdef gone(self, now, long c, out)
    @cython.locals(seen=cython.long, mask=cython.long, topo=cython.long, c=cython.long,
                   limit=cython.double, fresh=cython.double, ev=cython.p_double)
    cpdef tick(self, double now, long busy)
    cpdef rest(self)
    @cython.locals(before=cython.long, swapped=cython.long, c=cython.long)
    cpdef check(self, now, long seen, out)
    @cython.locals(bit=cython.long, state=cython.long)
    cpdef _step(self, now, long c, long event, out)
    # the table's actions, by number (_act) and directly
    cpdef _act(self, long action, now, long c)
    cpdef _nothing(self, now, long c)
    cpdef _appear(self, now, long c)
    cpdef _suspect(self, now, long c)
    cpdef _confirm(self, now, long c)
    cpdef _forget(self, now, long c)
    cpdef _vanish(self, now, long c)
    cpdef _swapped(self, now, long c)
    cpdef _reestimate(self, now)

# the shared tuples a prober hands out (a C call each: a new prober, a tick)
cpdef tuple _signatures(code)
cpdef tuple _tick_timer(tick)

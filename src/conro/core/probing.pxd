# Cython declarations for probing.py (the optional compiled build, setup.py).  The .py
# file is the source and runs as it is on CPython and MicroPython; these only give the
# compiled module C types.  Connector masks and small counters are C longs; the silence
# limit and margins are C doubles (the same IEEE doubles as Python's floats); counts that
# could grow without bound (lost) and the times handed in stay Python objects (but the
# `now` of tick and of pulse, C doubles that are only compared and stored as doubles).
# The evidence times and the signatures heard are C arrays in the object (no array
# objects of their own: four allocations fewer per module, and C reads); they are not
# attributes from Python (a list copy would take writes silently): evidence() and
# signatures() read them.

cimport cython
from conro.core.params cimport LinkParams

cdef class Prober:
    cdef public LinkParams p
    cdef public long topo
    cdef public long suspect
    cdef double last_ev[8]
    cdef public double limit
    cdef public object prior
    cdef public object misses
    cdef public object lost
    cdef public double since
    cdef public double lossy_gap
    cdef public double fresh
    cdef public double any_comm
    cdef public tuple sigs
    cdef unsigned short heard[4]
    cdef public long swapped
    cdef public long ticks
    cdef public long alert
    cdef public long illegal
    cdef public long _ping
    cdef public long _cache_mask
    cdef public object _cache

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
    @cython.locals(before=cython.long, swapped=cython.long, c=cython.long)
    cpdef rest(self)
    cpdef check(self, now, long seen, out)
    @cython.locals(bit=cython.long, state=cython.long)
    cpdef _step(self, now, long c, long event, out)
    cpdef _reestimate(self, now)

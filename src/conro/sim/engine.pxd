# Cython declarations for engine.py (the optional compiled build, setup.py).  Entry times
# stay Python objects in the entries (a scenario's integer time stays an int in the entry
# and in the trace); the heap's keys are C arrays (typed views of its two arrays: a sift
# compares doubles and 64-bit integers in place); bucket and sequence numbers, positions
# and counts are C integers (64 bits: far beyond any run).

cimport cython

cdef class Engine:
    cdef public list cur
    cdef public object tk
    cdef public object sq
    cdef public long long n
    cdef double[:] _tk
    cdef long long[:] _sq
    cdef public dict far
    cdef public list later
    cdef public long long bucket
    cdef public double inv
    cdef public long long seq
    cdef public object now

    @cython.locals(k=cython.longlong)
    cpdef at(self, t, long kind, long i, a=*, b=*)
    @cython.locals(k=cython.longlong, base=cython.Py_ssize_t, m=cython.Py_ssize_t,
                   j=cython.Py_ssize_t, cur=list,
                   entries=list, tk="double[:]", sq="long long[:]")
    cpdef bint refill(self) except -1
    # `until` as a double: compared with the heap's keys as a C double (exact for any time
    # a run reaches, int or float), not boxed at every event.
    cpdef bint due(self, double until) except -1
    cdef bint _ready(self) except -1
    cpdef pop_due(self, double until)
    @cython.locals(cur=list, tk="double[:]", sq="long long[:]", n=cython.longlong)
    cdef _take(self)
    @cython.locals(cur=list, tk="double[:]", sq="long long[:]", pos=cython.longlong,
                   parent=cython.longlong, pt=cython.double)
    cdef _push(self, entry, double t, long long s)
    @cython.locals(cur=list, tk="double[:]", sq="long long[:]", n=cython.longlong,
                   t=cython.double, s=cython.longlong, child=cython.longlong,
                   right=cython.longlong, ct=cython.double, rt=cython.double,
                   lt=cython.double)
    cdef _down(self, long long pos)
    cdef _grow(self)

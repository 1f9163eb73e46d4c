# Cython declarations for engine.py (the optional compiled build, setup.py).  Times stay
# Python objects (a scenario's integer time stays an int in the entry and in the trace);
# bucket numbers and sequence numbers are C integers (64 bits: far beyond any run).

cimport cython

cdef class Engine:
    cdef public list cur
    cdef public dict far
    cdef public list later
    cdef public long long bucket
    cdef public double inv
    cdef public long long seq
    cdef public object now

    @cython.locals(k=cython.longlong)
    cpdef at(self, t, long kind, long i, a=*, b=*)
    @cython.locals(k=cython.longlong)
    cpdef bint refill(self)

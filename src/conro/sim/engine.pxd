# Cython declarations for engine.py (the optional compiled build, setup.py).  An entry's
# numbers are in C arrays (typed views of a Block's or the heap's arrays: a sift compares
# doubles and 64-bit integers in place, an entry is stored without a Python object of its
# own); a time that is not a float stays a Python object in `exact` (a scenario's integer
# time stays an int in the trace); bucket and sequence numbers, positions and counts are
# C integers (64 bits: far beyond any run; kinds and modules 32).

cimport cython

cdef Py_ssize_t _more(Py_ssize_t room)

cdef class Block:
    cdef public object tk
    cdef public object sq
    cdef public object kd
    cdef public object mi
    cdef public list a
    cdef public list b
    cdef public long long n
    cdef public bint keys
    cdef double[::1] _tk
    cdef long long[::1] _sq
    cdef int[::1] _kd
    cdef int[::1] _mi

    cdef _views(self)
    @cython.locals(n=cython.longlong)
    cdef add(self, double t, long long s, int kind, int i, a, b)
    @cython.locals(m=cython.Py_ssize_t)
    cdef grow(self)

cdef class Engine:
    cdef public list cur
    cdef public object hk
    cdef public object hs
    cdef public object hx
    cdef public long long n
    cdef double[::1] _hk
    cdef long long[::1] _hs
    cdef int[::1] _hx
    cdef public Block slots
    cdef public object free
    cdef public long long nfree
    cdef int[::1] _free
    cdef public dict exact
    cdef public dict far
    cdef public list later
    cdef public long long bucket
    cdef public double inv
    cdef public long long seq
    cdef public object now
    cdef public long kind
    cdef public long mod
    cdef public object a
    cdef public object b
    cdef public long long last

    cdef _heap_views(self)
    @cython.locals(k=cython.longlong, block=Block, tt=cython.double)
    cpdef at(self, t, long kind, long i, a=*, b=*)
    @cython.locals(k=cython.longlong, base=cython.Py_ssize_t, m=cython.Py_ssize_t,
                   j=cython.Py_ssize_t, e=cython.Py_ssize_t, entries=Block,
                   hk="double[::1]", hs="long long[::1]", hx="int[::1]", tk="double[::1]",
                   sq="long long[::1]", kd="int[::1]", mi="int[::1]", ea=list, eb=list)
    cpdef bint refill(self) except -1
    # `until` as a double: compared with the heap's keys as a C double (exact for any time
    # a run reaches, int or float), not boxed at every event.
    cpdef bint due(self, double until) except -1
    cdef bint _ready(self) except -1
    cpdef bint next_due(self, double until) except -1
    @cython.locals(slots=Block, x=cython.long)
    cdef long _slot(self, long kind, long i, a, b) except -1
    # (the sifts index the engine's own views: a view in a local is an atomic count taken
    # and dropped at every call, a few times an event)
    @cython.locals(x=cython.long, s=cython.longlong, n=cython.longlong, slots=Block)
    cdef _take(self)
    @cython.locals(pos=cython.longlong, parent=cython.longlong, pt=cython.double)
    cdef _push(self, double t, long long s, long x)
    @cython.locals(n=cython.longlong, t=cython.double, s=cython.longlong, x=cython.long,
                   child=cython.longlong, right=cython.longlong, ct=cython.double,
                   rt=cython.double, lt=cython.double)
    cdef _down(self, long long pos)
    @cython.locals(m=cython.Py_ssize_t)
    cdef _grow(self)

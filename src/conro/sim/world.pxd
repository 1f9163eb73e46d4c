# Cython declarations for world.py (the optional compiled build, setup.py): World as an
# extension type, whose attributes are C fields (the loop and the fold's functions read
# them at every event: a dict lookup each on a Python class), its hot methods called
# directly, and C types for the locals of the loop and of the fold's functions.  The
# physics host subclasses World in Python, as before.  Times stay Python objects in the
# loop (a scenario's integer time stays an int in the trace); the fold's tick schedule is
# C doubles (the same IEEE doubles as Python's floats); module, connector and port numbers
# and the counters are C integers (64 bits: far beyond any run); the per-module arrays
# stay objects (they grow when a module is added during a run), and the loop reads those
# of numbers through C views of them, let go while a module is added (World._views).  Only
# the loop takes a view into a local: the small functions it calls at every event index
# the World's own (a view in a local is an atomic count taken and dropped at each call).

cimport cython
from conro.core.controller cimport Controller
from conro.core.params cimport LinkParams
from conro.core.probing cimport Prober
from conro.core.rng cimport derive_seed
from conro.sim.engine cimport Engine
from conro.sim.observer cimport Observer

# The kinds of event and the action codes, compared at every event: C constants (they are
# not module attributes in this build; nothing outside the module reads them).
cdef long EV_TIMER, EV_LINE, EV_FRAME, EV_BOOT, EV_WORLD, EV_DOCK, EV_SENSE
cdef long _TIMER, _LINE, _PROBE, _SEND, _NOTE, _JOINT, _DOCK, _UNDOCK, _SENSE
cdef long TICK

cdef class World:
    cdef public LinkParams p
    cdef public object rules
    cdef public object seed
    cdef public Engine engine
    cdef public Observer obs
    cdef public object rng
    cdef public object loss
    cdef public list names
    cdef public dict index
    cdef public list ctl
    cdef public object rate
    cdef public object peer
    cdef public bytearray out_level
    cdef public bytearray alive
    cdef public bytearray present
    cdef public long long frames_sent
    cdef public dict frames_by_kind
    cdef public dict bytes_by_kind
    cdef public object sent_by
    cdef public object before_change
    cdef public long long frames_lost
    cdef public long long pulses_lost
    cdef public list _edges
    cdef public bint _draining
    cdef public long long _events
    cdef public long long _pulses
    cdef public bint fold
    cdef public bytearray folded
    cdef public object fnext
    cdef public object flast
    cdef public object fstep
    cdef public bytearray fpeers
    cdef public bytearray pulsed
    cdef public long long nfolded
    cdef public long long folds
    cdef public long long unfolds
    cdef public object _synced
    cdef public object boot_spread
    cdef public object body
    # C views of rate, peer, fnext, flast and fstep (World._views)
    cdef double[::1] _rate
    cdef int[::1] _peer
    cdef double[::1] _fnext
    cdef double[::1] _flast
    cdef double[::1] _fstep

    # building: a module and a link at a time (100,000 of each for a big robot)
    cpdef long _new_module(self, name, t, start=*) except -1
    cpdef long _port(self, name, long c) except -1
    @cython.locals(pa=cython.long, pb=cython.long, src=cython.long, dst=cython.long)
    cpdef _attach(self, a, ca, b, cb, how=*)
    @cython.locals(eng=Engine, op=cython.long, port=cython.long, q=cython.long)
    cpdef _do(self, long i, t, acts)
    @cython.locals(q=cython.long, j=cython.long, k=cython.Py_ssize_t, cj=Controller,
                   edges=list)
    cpdef _drain(self, t)
    @cython.locals(q=cython.long, kind=cython.long)
    cpdef _send(self, long i, t, long c, frame)
    @cython.locals(alive=bytearray, base=cython.long, c=cython.long, q=cython.long,
                   j=cython.long, cj=Controller)
    cpdef _pulse(self, long i, t, long mask, sigs)

@cython.locals(eng=Engine, ci=Controller, cj=Controller, ctl=list, alive=bytearray,
               pulsed=bytearray, fold=bint, n=cython.long,
               npulse=cython.long, kind=cython.long, i=cython.long, c=cython.long,
               q=cython.long, j=cython.long, base=cython.long, mask=cython.long,
               op=cython.long, tt=cython.double, act=tuple, sigs=tuple, rate="double[::1]",
               peer="int[::1]")
cpdef long _loop(World world, until) except? -1

@cython.locals(pr=Prober, alive=bytearray, folded=bytearray, pulsed=bytearray,
               live=cython.long, n=cython.long, c=cython.long, q=cython.long, k=cython.long)
cpdef bint _fold_tick(World world, long i, Controller ci, t, step) except -1

@cython.locals(nxt=cython.double, step=cython.double, last=cython.double, n=cython.long)
cdef double _advance(World world, long k, double t) except? -1.0

@cython.locals(alive=bytearray, c=cython.long, q=cython.long, j=cython.long, cj=Controller)
cdef _spread(World world, long k, double last)

cdef _unfold(World world, long k, double t)

cdef _unfold_port(World world, long port, double t)

@cython.locals(folded=bytearray, c=cython.long, q=cython.long, cj=Controller)
cdef _prepare(World world, long j, double t)

@cython.locals(c=cython.long, q=cython.long)
cdef _unfold_unpulsed(World world, long i, double t, long mask)

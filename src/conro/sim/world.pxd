# Cython declarations for world.py (the optional compiled build, setup.py): C types for
# the locals of the loop and of the fold's functions.  World stays a Python class (the
# physics host subclasses it and the tests set its class attributes).  Times stay Python
# objects in the loop (a scenario's integer time stays an int in the trace); the fold's
# tick schedule is C doubles (the same IEEE doubles as Python's floats); module,
# connector and port numbers are C longs; the per-module arrays stay objects (they grow
# when a module is added during a run, which a buffer view held on them would forbid).

cimport cython
from conro.core.controller cimport Controller
from conro.core.probing cimport Prober
from conro.sim.engine cimport Engine

@cython.locals(eng=Engine, ci=Controller, cj=Controller, cur=list, ctl=list, alive=bytearray,
               pulsed=bytearray, fold=bint, n=cython.long,
               npulse=cython.long, kind=cython.long, i=cython.long, c=cython.long,
               q=cython.long, j=cython.long, base=cython.long, mask=cython.long)
cpdef long _loop(world, until) except? -1

@cython.locals(pr=Prober, alive=bytearray, folded=bytearray, pulsed=bytearray,
               live=cython.long, n=cython.long, c=cython.long, q=cython.long, k=cython.long)
cpdef bint _fold_tick(world, long i, Controller ci, t, step) except -1

@cython.locals(nxt=cython.double, step=cython.double, last=cython.double, n=cython.long)
cdef double _advance(world, long k, double t) except? -1.0

@cython.locals(alive=bytearray, c=cython.long, q=cython.long, j=cython.long)
cdef _spread(world, long k, double last)

cdef _unfold(world, long k, double t)

cdef _unfold_port(world, long port, double t)

@cython.locals(folded=bytearray, c=cython.long, q=cython.long)
cdef _prepare(world, long j, double t)

@cython.locals(c=cython.long, q=cython.long)
cdef _unfold_unpulsed(world, long i, double t, long mask)

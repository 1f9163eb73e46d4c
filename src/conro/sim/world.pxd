# Cython declarations for world.py (the optional compiled build, setup.py): C types for
# the locals of the loop.  World stays a Python class (the physics host subclasses it and
# the tests set its class attributes).  Times stay Python objects (a scenario's integer
# time stays an int in the trace); module, connector and port numbers are C longs; the
# per-module arrays stay objects (they grow when a module is added during a run, which a
# buffer view held on them would forbid).

cimport cython
from conro.core.controller cimport Controller
from conro.sim.engine cimport Engine

@cython.locals(eng=Engine, ci=Controller, cj=Controller, cur=list, ctl=list, alive=bytearray, n=cython.long,
               npulse=cython.long, kind=cython.long, i=cython.long, c=cython.long,
               q=cython.long, j=cython.long, base=cython.long)
cpdef long _loop(world, until) except? -1

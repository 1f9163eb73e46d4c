# Cython declarations for rng.py (the optional compiled build, setup.py).  The .py file is
# the source and runs as it is on CPython and MicroPython; this only does the hash that
# seeds every module's generator in C integers (the world seeds one generator a module:
# 2 µs each in Python integers), and makes the generator an extension type whose state is
# a C integer (else a Python int object of its own beside each generator: 31 bytes a
# module), stepped in C.  A 32-bit value times a 32-bit constant, or shifted left by 13,
# fits in 64 bits, so the products, shifts and masks are the same numbers as Python's.

cimport cython

cdef unsigned long long MASK32

cdef unsigned long long _mix(unsigned long long x)
cpdef _mix32(x)
cpdef derive_seed(run_seed, index)

cdef class Rng:
    cdef public unsigned long long state

    @cython.locals(x=cython.ulonglong)
    cpdef next32(self)
    cpdef uniform(self)

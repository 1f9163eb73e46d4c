# Cython declarations for rng.py (the optional compiled build, setup.py).  The .py file is
# the source and runs as it is on CPython and MicroPython; this only does the hash that
# seeds every module's generator in C integers (the world seeds one generator a module:
# 2 µs each in Python integers).  A 32-bit value times a 32-bit constant fits in 64 bits,
# so the products and masks are the same numbers as Python's.

cdef unsigned long long MASK32

cdef unsigned long long _mix(unsigned long long x)
cpdef _mix32(x)
cpdef derive_seed(run_seed, index)

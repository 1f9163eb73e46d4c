# Cython declarations for registry.py (the optional compiled build, setup.py).  The .py
# file is the source and runs as it is on CPython and MicroPython; this only makes the
# timer keys' arithmetic C functions that the link layer and the controller call directly
# (a Python call each otherwise, several a handshake).  Tokens, slots and keys are small
# non-negative numbers (a token is 16 bits, a slot 4): C longs hold them exactly.

cpdef long timer_key(long token, long slot)
cpdef long key_slot(long key)
cpdef long key_token(long key)
cpdef long next_token(long token)

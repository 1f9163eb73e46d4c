# Cython declarations for messages.py (the optional compiled build, setup.py).  The .py
# file is the source and runs as it is on CPython and MicroPython; this only makes the
# payloads' codecs C functions that the controller and the negotiation call directly (a
# Python call each otherwise, one or two a frame).  Their insides are struct's, as before.

cpdef _shared(long slot, value)
cpdef bytes encode_explore(task, key, info)
cpdef decode_explore(b)
cpdef bytes encode_echo(key, info, counts, flags, role)
cpdef decode_echo(b)
cpdef bytes encode_start(task, key, info, total, depth, gait, role, axial, lead)
cpdef decode_start(b)
cpdef bytes encode_sync(key)
cpdef decode_sync(b)
cpdef stamp(payload, age)

# Cython declarations for wire.py (the optional compiled build, setup.py).  The .py file
# is the source and runs as it is on CPython and MicroPython; this only gives the CRC's
# loop C types: the frame and the table are read through byte views (bytes or bytearray
# alike), the running CRC and the index are C integers.

cimport cython

@cython.locals(crc=cython.long, i=cython.Py_ssize_t, table="const unsigned char[:]")
cpdef long crc8(const unsigned char[:] data, Py_ssize_t end) except? -1

@cython.locals(n=cython.Py_ssize_t, frame=bytearray)
cpdef bytes encode_frame(kind, seq, payload=*, fresh=*, sig=*)

@cython.locals(n=cython.Py_ssize_t, h=cython.long)
cpdef decode_frame(data)

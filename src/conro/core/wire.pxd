# Cython declarations for wire.py (the optional compiled build, setup.py).  The .py file
# is the source and runs as it is on CPython and MicroPython; this only gives the CRC's
# loop C types: the frame (bytes) and the table are read in place, the running CRC and the
# index are C integers.  (A byte view of any buffer, as before, was made and checked at
# every call: some 3,000 instructions a frame, ten times the CRC's own.)

cimport cython

cpdef long crc8(data, Py_ssize_t end) except? -1
@cython.locals(i=cython.Py_ssize_t, table=bytes)
cpdef long _crc8(bytes data, Py_ssize_t end, long crc) except? -1

@cython.locals(n=cython.Py_ssize_t, h=cython.long, hi=cython.long, lo=cython.long,
               table=bytes, crc=cython.long)
cpdef bytes encode_frame(kind, seq, payload=*, fresh=*, sig=*)

@cython.locals(frame=bytes, n=cython.Py_ssize_t, h=cython.long)
cpdef decode_frame(data)

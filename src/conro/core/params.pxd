# Cython declarations for params.py (the optional compiled build, setup.py).  The .py file
# is the source and runs as it is on CPython and MicroPython; this only makes the
# parameters an extension type, whose fields the link layer, the prober and the host read
# directly (a slot descriptor's lookup each on a Python class) at every handshake and
# frame.  The fields stay Python objects: a scenario's integer baud stays an int.

cdef class LinkParams:
    cdef public object baud
    cdef public object t1
    cdef public object t2
    cdef public object t3
    cdef public object probe_period
    cdef public object loss
    cdef public object drift_ppm
    cdef public object pulse_fraction
    cdef public object suspicion
    cdef public object max_misses
    cdef public object lossy_gap
    cdef public object fresh_margin
    cdef public object forget_after
    cdef public object settle_ticks
    cdef public object max_tries
    cdef public object sync_period
    cdef public object max_lead
    cdef public object step_timeout
    cdef public object guide_timeout
    cdef public object dock_strength
    cdef public object steer_gain
    cdef public object guide_patience
    cdef public object tick
    cdef public object bit

    cpdef frame_time(self, nbytes)

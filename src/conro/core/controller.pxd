# Cython declarations for controller.py (the optional compiled build, setup.py).  The .py
# file is the source and runs as it is on CPython and MicroPython; this only makes the
# controller an extension type whose attributes are C fields, and lets it call its prober
# and its own methods directly.  The prober, the link and the negotiation are typed (tests
# give the layers around them stand-ins).  Its numbers are narrow C fields after the
# objects (144 bytes instead of 168 a module): the joints' steps (clamp_step's ints), the
# frame counts (32 bits: over four billion frames a module), whether it is posed.

from conro.core.params cimport LinkParams
from conro.core.rng cimport Rng
from conro.core.link cimport Link
from conro.core.messages cimport decode_echo, decode_explore, decode_start, decode_sync, stamp
from conro.core.negotiation cimport Negotiation
from conro.core.probing cimport Prober
from conro.core.registry cimport key_slot, key_token

cdef class Controller:
    cdef public LinkParams p
    cdef public Rng rng
    cdef public Link link
    cdef public Prober prober
    cdef public Negotiation neg
    cdef public object rules
    cdef public object runner
    cdef public object plan
    cdef public object pending
    cdef public object _out
    # (the numbers after the objects, narrower: joint steps, frame counts and a flag)
    cdef public int pitch
    cdef public int yaw
    cdef public unsigned int sent
    cdef public unsigned int received
    cdef public unsigned int bad_frames
    cdef public bint posed

    cpdef start(self, now)
    cpdef on_tick(self, now)
    cpdef on_probe(self, double now, long c, sig)
    cpdef on_timer(self, now, key)
    cpdef bint timer_armed(self, key) except -1
    cpdef on_line(self, now, c, level)
    cpdef on_frame(self, now, c, data)
    cpdef _tick_changed(self, now, seen, acts)
    cpdef Link _link(self)
    cpdef Negotiation _neg(self)
    cpdef link_signed(self, c, sig)
    cpdef link_evidence(self, now, c)
    cpdef link_delivered(self, now, c, kind)
    cpdef link_received(self, now, c, kind, payload)
    cpdef link_stamp(self, now, kind, payload, transit)
    cpdef link_absent(self, now, c)
    cpdef send_message(self, now, c, kind, payload, out)
    # what the negotiation calls back (directly: negotiation.pxd types its controller)
    cpdef hop_time(self, payload_bytes)
    cpdef behaviour_start(self, now, neg, out)
    cpdef behaviour_resync(self, now, start, out)
    cpdef behaviour_stop(self)

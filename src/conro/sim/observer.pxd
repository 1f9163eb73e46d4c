# Cython declarations for observer.py (the optional compiled build, setup.py): the
# observer as an extension type whose attributes are C fields, and its entry points from
# the world C methods, so that the world's loop notes what a controller noted without a
# method looked up by name, and the note reads its dicts and lists without an attribute
# lookup each (several a note, a few notes a module).  The records' columns stay the same
# Python objects.

cpdef _share_key(detail)

cdef class Observer:
    cdef public bint frames
    cdef public bint joints
    cdef public object keep
    cdef public object _t
    cdef public object _i
    cdef public object _what
    cdef public list _detail
    cdef public list _new_t
    cdef public list _new_i
    cdef public list _new_what
    cdef public list _kinds
    cdef public dict _code
    cdef public dict _shared
    cdef public dict last
    cdef public dict counts
    cdef public object _start_t
    cdef public object _start_b
    cdef public dict retried
    cdef public object names

    cpdef note(self, t, long i, what, detail)
    cpdef frame_sent(self, t, long i, long c, data)
    cpdef frame_lost(self, t, long i, long c)
    cpdef frame_arrived(self, t, long i, long c, data)
    cpdef joint(self, t, long i, joint, step)
    cpdef _keep(self, t, long i, what, detail)
    cpdef _settle(self)
    cpdef _started(self, long i, t, index)

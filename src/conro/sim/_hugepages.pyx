# cython: language_level=3
"""The object allocator's arenas on transparent huge pages (compiled build, Linux): see
hugepages.py, which is what to import.

CPython's small-object allocator takes its memory from the system an arena (1 MiB) at a
time, by mmap, on 4 KiB pages.  A big robot's state is a few objects a module scattered
over those arenas (1.5 GB at 1,000,000 modules), and every event touches a module's
objects anywhere in them: most first touches miss the TLB too.  From install() on, the
arenas are cut from regions of REGION bytes aligned to a huge page (2 MiB), on ordinary
pages still: an arena pymalloc gives back is emptied (MADV_DONTNEED: its memory goes back
to the system, as pymalloc's munmap would) and kept for its next one.  huge() then turns
them to huge pages: every region advised MADV_HUGEPAGE, what is in use collapsed into
huge pages at once (MADV_COLLAPSE, Linux 6.1 and later), and from then on arenas given
back are kept whole (emptying half a huge page would split it).  The two steps because
the objects that matter (a big robot's world) are made after the scenario is read, in the
arenas its reading left: so the allocator must be ours from the start, and the pages
made huge once the robot's size is known.  An arena pymalloc gives back that is not ours
(allocated before install) goes back to the allocator it came from."""

cdef extern from "sys/mman.h":
    void* mmap(void* addr, size_t length, int prot, int flags, int fd, long offset) nogil
    int munmap(void* addr, size_t length) nogil
    int madvise(void* addr, size_t length, int advice) nogil
    int PROT_READ, PROT_WRITE, MAP_PRIVATE, MAP_ANONYMOUS, MADV_HUGEPAGE, MADV_DONTNEED
    void* MAP_FAILED

cdef extern from "Python.h":
    ctypedef void* (*arena_alloc_t)(void* ctx, size_t size) noexcept nogil
    ctypedef void (*arena_free_t)(void* ctx, void* ptr, size_t size) noexcept nogil
    ctypedef struct PyObjectArenaAllocator:
        void* ctx
        arena_alloc_t alloc
        arena_free_t free
    void PyObject_GetArenaAllocator(PyObjectArenaAllocator* allocator)
    void PyObject_SetArenaAllocator(PyObjectArenaAllocator* allocator)

cdef enum:
    HUGE = 2 << 20  # a huge page
    REGION = 64 << 20  # the memory asked of the system at a time: 32 huge pages
    MAX_REGIONS = 4096  # 256 GiB of arenas; beyond, the usual allocator's
    MADV_COLLAPSE = 25  # (Linux 6.1; older C headers do not name it)

cdef PyObjectArenaAllocator _old  # the allocator before install: foreign arenas, fallback
cdef size_t _size = 0  # the arenas' size (pymalloc asks for one size only)
cdef char* _next = NULL  # the current region's first arena not yet handed out
cdef char* _end = NULL
cdef void* _freed = NULL  # arenas of ours pymalloc gave back: a list through their first word
cdef char* _regions[MAX_REGIONS]
cdef int _nregions = 0
cdef bint _installed = False
cdef bint _huge = False  # huge() was called


cdef char* _region() noexcept nogil:
    """A new region, aligned to a huge page (and advised to be backed by huge pages once
    huge() was called); NULL if the system has none to give."""
    cdef char* raw = <char*>mmap(NULL, REGION + HUGE, PROT_READ | PROT_WRITE,
                                 MAP_PRIVATE | MAP_ANONYMOUS, -1, 0)
    if <void*>raw == MAP_FAILED:
        return NULL
    cdef size_t head = (HUGE - (<size_t>raw) % HUGE) % HUGE
    if head:
        munmap(raw, head)
    munmap(raw + head + REGION, HUGE - head)
    raw += head
    if _huge:
        madvise(raw, REGION, MADV_HUGEPAGE)  # (advice: without it, arenas work as before)
    return raw


cdef void* _alloc(void* ctx, size_t size) noexcept nogil:
    global _size, _next, _end, _freed, _nregions
    cdef void* p
    cdef char* region
    if _size == 0:
        _size = size
    if size != _size or REGION % size != 0:
        return _old.alloc(_old.ctx, size)
    if _freed != NULL:
        p = _freed
        _freed = (<void**>p)[0]
        return p
    if _next == _end:
        if _nregions == MAX_REGIONS:
            return _old.alloc(_old.ctx, size)
        region = _region()
        if region == NULL:
            return _old.alloc(_old.ctx, size)
        _regions[_nregions] = region
        _nregions += 1
        _next = region
        _end = region + REGION
    p = _next
    _next += size
    return p


cdef bint _ours(char* p) noexcept nogil:
    cdef int k
    for k in range(_nregions):
        if _regions[k] <= p < _regions[k] + REGION:
            return True
    return False


cdef void _free(void* ctx, void* ptr, size_t size) noexcept nogil:
    global _freed
    if size == _size and _ours(<char*>ptr):
        if not _huge:
            madvise(ptr, size, MADV_DONTNEED)  # its memory back to the system
        (<void**>ptr)[0] = _freed
        _freed = ptr
    else:
        _old.free(_old.ctx, ptr, size)


def install():
    """Cut pymalloc's arenas from regions of ours from now on (on ordinary pages until
    huge()); False if already so."""
    global _installed
    cdef PyObjectArenaAllocator mine
    if _installed:
        return False
    PyObject_GetArenaAllocator(&_old)
    mine.ctx = NULL
    mine.alloc = _alloc
    mine.free = _free
    PyObject_SetArenaAllocator(&mine)
    _installed = True
    return True


def huge():
    """Huge pages for the arenas from now on, and for those in use now (collapsed):
    how many bytes were collapsed (0 where the kernel cannot), or -1 if already done or
    not installed."""
    global _huge
    cdef int k
    cdef size_t used
    cdef long collapsed = 0
    if _huge or not _installed:
        return -1
    _huge = True
    for k in range(_nregions):
        used = REGION if k < _nregions - 1 else <size_t>(_next - _regions[k])
        madvise(_regions[k], REGION, MADV_HUGEPAGE)
        used = (used + HUGE - 1) // HUGE * HUGE
        if used and madvise(_regions[k], used, MADV_COLLAPSE) == 0:
            collapsed += used
    return collapsed


def installed():
    """Whether install() was done in this process."""
    return _installed


def huge_pages():
    """Whether huge() was done in this process."""
    return _huge


def stats():
    """(regions mapped, arenas of theirs in use, arenas given back and kept for reuse,
    arena size)."""
    cdef long cut = 0
    cdef void* p = _freed
    cdef long kept = 0
    while p != NULL:
        kept += 1
        p = (<void**>p)[0]
    if _size:
        cut = (_nregions * (REGION // _size)) - (<long>(_end - _next) // <long>_size)
    return (_nregions, cut - kept, kept, _size)

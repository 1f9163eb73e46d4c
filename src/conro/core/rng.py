"""A tiny seeded random generator that gives the same numbers on CPython and MicroPython.

xorshift32 (Marsaglia 2003) on integers masked to 32 bits: no floats in the state, no
platform word size, no library.  The simulator seeds every module's generator from the
scenario seed with `derive_seed`, so one seed gives one run, bit for bit.  The controller
uses it only to break symmetry (SPEC section 6).
"""

MASK32 = 0xFFFFFFFF


def _mix32(x):
    # One round of a 32-bit integer hash (lowbias32) so that nearby seeds diverge at once.
    return _mix(x & MASK32)


def _mix(x):
    # _mix32 of x, already 32 bits (C integers in the compiled build: rng.pxd)
    x ^= x >> 16
    x = (x * 0x7FEB352D) & MASK32
    x ^= x >> 15
    x = (x * 0x846CA68B) & MASK32
    x ^= x >> 16
    return x


def derive_seed(run_seed, index):
    """Seed of module number `index` in a run seeded with `run_seed` (host-side helper)."""
    return _mix32(_mix32(run_seed & MASK32) ^ _mix32((index + 0x9E3779B9) & MASK32))


class Rng:
    __slots__ = ("state",)

    def __init__(self, seed=0):
        s = _mix32(seed)
        self.state = s if s else 0x6D2B79F5  # xorshift must never hold 0

    def next32(self):
        x = self.state
        x ^= (x << 13) & MASK32
        x ^= x >> 17
        x ^= (x << 5) & MASK32
        self.state = x
        return x

    def uniform(self):
        """Float in [0, 1) with 32 bits of resolution."""
        return self.next32() / 4294967296.0

"""A context manager that pauses the cyclic garbage collector during bulk building.

Building a million-module configuration allocates millions of small acyclic tuples and
lists; each allocation burst triggers a GC pass that rescans everything built so far,
which makes the build superlinear in practice.  Nothing built here forms cycles, so
pausing the collector loses nothing.
"""

import gc
from collections.abc import Iterator
from contextlib import contextmanager


@contextmanager
def gc_paused() -> Iterator[None]:
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()

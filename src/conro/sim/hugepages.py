"""Huge pages for the Python objects of a big run (`conro run` on a big robot; compiled
build, Linux).

A big robot is a few Python objects a module (its controller, prober, link and
negotiation), and an event touches the objects of its module wherever they lie: at a
million modules that is 1.5 GB of them on 4 KiB pages, and most first touches miss the
processor's TLB as well as its caches.  install() makes CPython's small-object allocator
take its arenas from memory the kernel backs with transparent huge pages (2 MiB), so
that a TLB entry covers 512 times as much of it.  What runs is unchanged: the same
objects, the same bytes out; only where the allocator's memory comes from.

Measured (docs/performance.md, section 14): the event loop 9 to 15 % faster at 1,000,000
modules, about 5 % at 300,000, nothing measurable at 100,000, where the pages cost 1 to
4 MiB of resident memory (the newest arena's pages are resident whole).  So `conro run`
installs it for robots of BIG modules or more (install_for), after reading the scenario
and before building the world, whose objects are the ones that count.  A program of its
own may call install() (or install_for) too.  It does nothing (False) where it cannot
help or is not wanted:

* `CONRO_HUGEPAGES=0` in the environment (and `CONRO_HUGEPAGES=1` installs it whatever
  the robot's size);
* the kernel has no transparent huge pages, or they are set to `never`
  (/sys/kernel/mm/transparent_hugepage/enabled);
* the pure-Python build, or a system without the extension (_hugepages.pyx).

The cost: an arena the allocator gives back stays mapped for its next one, instead of
being returned to the system (a run's peak memory is the same; a long-lived process's
memory no longer shrinks after a big run)."""

import os

THP = "/sys/kernel/mm/transparent_hugepage/enabled"

# The robot size from which `conro run` puts its objects on huge pages (above).
BIG = 250_000


def thp_mode(path: str = THP) -> str:
    """The kernel's transparent huge page setting (`always`, `madvise` or `never`), or ''
    where there is none."""
    try:
        with open(path) as f:
            text = f.read()
    except OSError:
        return ""
    start, end = text.find("["), text.find("]")
    return text[start + 1 : end] if 0 <= start < end else ""


def install() -> bool:
    """Arenas on huge pages from now on, if they can be had (above); whether it was done
    by this call."""
    if os.environ.get("CONRO_HUGEPAGES", "") == "0":
        return False
    if thp_mode() not in ("always", "madvise"):
        return False
    try:
        from conro.sim import _hugepages  # type: ignore[attr-defined]
    except ImportError:
        return False
    return bool(_hugepages.install())


def install_for(modules: int) -> bool:
    """install() for a robot of `modules` modules: if it has BIG or more, or
    `CONRO_HUGEPAGES=1` asks for it."""
    if modules < BIG and os.environ.get("CONRO_HUGEPAGES", "") != "1":
        return False
    return install()


def installed() -> bool:
    """Whether this process's arenas come from huge-page regions."""
    try:
        from conro.sim import _hugepages  # type: ignore[attr-defined]
    except ImportError:
        return False
    return bool(_hugepages.installed())

"""Huge pages for the Python objects of a big run (the `conro` command; compiled build,
Linux).

A big robot is a few Python objects a module (its controller, prober, link and
negotiation), and an event touches the objects of its module wherever they lie: at a
million modules that is 1.5 GB of them on 4 KiB pages, and most first touches miss the
processor's TLB as well as its caches.  install() makes CPython's small-object allocator
take its arenas from memory the kernel backs with transparent huge pages (2 MiB), so
that a TLB entry covers 512 times as much of it (docs/performance.md, section 15).  What
runs is unchanged: the same objects, the same bytes out; only where the allocator's
memory comes from.

It is the `conro` command's (cli.main.entry), installed before anything is loaded; a
program of its own may call install() first thing too.  It does nothing (False) where it
cannot help or is not wanted:

* `CONRO_HUGEPAGES=0` in the environment;
* the kernel has no transparent huge pages, or they are set to `never`
  (/sys/kernel/mm/transparent_hugepage/enabled);
* the pure-Python build, or a system without the extension (_hugepages.pyx).

The cost: an arena the allocator gives back stays mapped for its next one, instead of
being returned to the system (a run's peak memory is the same; a long-lived process's
memory no longer shrinks after a big run)."""

import os

THP = "/sys/kernel/mm/transparent_hugepage/enabled"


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


def installed() -> bool:
    """Whether this process's arenas come from huge-page regions."""
    try:
        from conro.sim import _hugepages  # type: ignore[attr-defined]
    except ImportError:
        return False
    return bool(_hugepages.installed())

"""Huge pages for the Python objects of a big run (`conro run` on a big robot; compiled
build, Linux).

A big robot is a few Python objects a module (its controller, prober, link and
negotiation), and an event touches the objects of its module wherever they lie: at a
million modules that is 1.5 GB of them on 4 KiB pages, and most first touches miss the
processor's TLB as well as its caches.  With huge pages (transparent huge pages, 2 MiB)
under CPython's small-object allocator, a TLB entry covers 512 times as much of them.
What runs is unchanged: the same objects, the same bytes out; only where the allocator's
memory comes from and how the kernel maps it.

Measured (docs/performance.md, section 14): the event loop 8 to 12 % faster at 1,000,000
modules (as shipped, in paired runs), about 5 % at 300,000, nothing measurable at
100,000, where they cost 1 to 4 MiB of resident memory (the newest arena's huge page is
resident whole).  They pay only if they are there before the scenario is read: a big
robot's world is made in the arenas its reading left.  So `conro run` decides twice:

* install_for_file(path), before reading the scenario: a file of BIG_FILE bytes or more
  is a big robot's (every module and link spelled out: 3.3 MB of YAML at 100,000
  modules), so huge pages from now on;
* install_for(modules), once it is read: a robot of BIG modules or more (one the file
  makes from a few words) gets them too, the arenas in use collapsed into huge pages at
  once (MADV_COLLAPSE, Linux 6.1 and later), which gains less.

install() is the first step of both (the allocator's arenas cut from regions of its own,
on ordinary pages) and huge() in _hugepages the second; a program of its own may call
install_for.  With huge pages, an arena the allocator gives back stays whole for its next
one (returning half a huge page would split it), so a process's memory no longer shrinks
after a big run.  Nothing is done (False) where it cannot help or is not wanted:

* `CONRO_HUGEPAGES=0` in the environment (and `CONRO_HUGEPAGES=1` puts any robot on huge
  pages);
* the kernel has no transparent huge pages, or they are set to `never`
  (/sys/kernel/mm/transparent_hugepage/enabled);
* the pure-Python build, or a system without the extension (_hugepages.pyx)."""

import os

THP = "/sys/kernel/mm/transparent_hugepage/enabled"

# The robot, and the scenario file, from which `conro run` puts its objects on huge pages
# (above): 250,000 modules spelled out are about 8.5 MB of YAML.
BIG = 250_000
BIG_FILE = 8_000_000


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


def _native():  # type: ignore[no-untyped-def]
    try:
        from conro.sim import _hugepages  # type: ignore[attr-defined]
    except ImportError:
        return None
    return _hugepages


def install() -> bool:
    """The allocator's arenas ours from now on (on ordinary pages until huge()), if huge
    pages can be had (above); whether it was done by this call."""
    if os.environ.get("CONRO_HUGEPAGES", "") == "0":
        return False
    if thp_mode() not in ("always", "madvise"):
        return False
    native = _native()
    return native is not None and bool(native.install())


def install_for_file(path: str | os.PathLike[str]) -> bool:
    """Huge pages from now on if the scenario file at `path` is a big robot's (BIG_FILE
    bytes or more), or `CONRO_HUGEPAGES=1` asks for them.  Whether they are on now."""
    try:
        size = os.path.getsize(path)
    except OSError:  # (a shipped scenario's name, or no file: install_for decides)
        size = 0
    return _on(size >= BIG_FILE)


def install_for(modules: int) -> bool:
    """Huge pages from now on, the arenas in use collapsed into them, for a robot of
    `modules` modules: if it has BIG or more, or `CONRO_HUGEPAGES=1` asks for them.
    Whether they are on now."""
    return _on(modules >= BIG)


def _on(big: bool) -> bool:
    """install_for*'s decision: install() and huge() if `big` or forced.  Whether huge
    pages are on now (installed() here means huge() was done; the extension's own
    installed() only that its allocator is in place)."""
    if not big and os.environ.get("CONRO_HUGEPAGES", "") != "1":
        return installed()
    install()
    native = _native()
    if native is None or not native.installed():
        return False
    native.huge()
    return True


def installed() -> bool:
    """Whether this process's arenas are on huge pages."""
    native = _native()
    return native is not None and bool(native.huge_pages())

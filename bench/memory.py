"""Benchmark: a module's live memory, by what holds it (issue: performance).

bench/scale.py's random tree (seed 1) of `--size` modules with the `move` task at t = 2
(until 10) is loaded, and its world built and run under tracemalloc: the bytes per module
still allocated after building the world and after the run (what the loaded scenario
holds is not counted: it was allocated before), and, for one module that took part in the
negotiation, the size of each object the module's state is made of (`sys.getsizeof`: the
object itself; what its fields point to is listed on its own line).  The peak resident size
of a whole `conro run` is bench/scale.py's.

    python bench/memory.py                  # 20,000 modules (half a minute)
    python bench/memory.py --size 100000
"""

import argparse
import gc
import sys
import tempfile
import tracemalloc
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from scale import write_scenario  # noqa: E402


def parts(ctl):
    """(what, bytes) of the objects one module's controller state is made of."""
    pr, link, neg = ctl.prober, ctl.link, ctl.neg
    rows = [
        ("controller", sys.getsizeof(ctl)),
        ("its generator", sys.getsizeof(ctl.rng)),
        ("prober", sys.getsizeof(pr)),
        (
            "the prober's signatures (4 ints in a tuple shared by every module of its code)",
            sys.getsizeof(pr.sigs) + sum(sys.getsizeof(s) for s in pr.sigs),
        ),
    ]
    if link is not None:
        rows += [("link", sys.getsizeof(link)), ("the link's bytearray", sys.getsizeof(link.b))]
    if neg is not None:
        rows += [
            ("negotiation", sys.getsizeof(neg)),
            ("its remote bytearray", sys.getsizeof(neg.remote)),
        ]
    return rows


def observed(obs):
    """Bytes of the observer's records and start times (Observer.nbytes)."""
    return obs.nbytes()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=20000)
    args = ap.parse_args()
    import conro
    from conro.scenario import load_scenario, run_scenario

    n = args.size
    with tempfile.TemporaryDirectory() as folder:
        loaded = load_scenario(write_scenario(folder, n, 2.0, 10.0, "yaml"))
    gc.collect()
    tracemalloc.start()
    before = tracemalloc.get_traced_memory()[0]
    marks = []  # the traced bytes once the world is built: run_scenario's setup hook

    def built_world(world):
        marks.append(tracemalloc.get_traced_memory()[0])

    world = run_scenario(loaded, setup=built_world).world
    after = tracemalloc.get_traced_memory()[0]
    tracemalloc.stop()
    built = marks[0]
    print(f"{n:,} modules, task at 2 ({conro.build()}): live bytes per module")
    print(f"  made with the world  {(built - before) / n:8.0f}")
    print(f"  made during the run  {(after - built) / n:8.0f}")
    print(f"  in all               {(after - before) / n:8.0f}")
    print(f"  of it, the observer's  {observed(world.obs) / n:6.0f}  (records kept, start times)")
    print("one module's objects (bytes each):")
    for what, size in parts(world.ctl[n // 2]):
        print(f"  {what:45s} {size:5d}")


if __name__ == "__main__":
    main()

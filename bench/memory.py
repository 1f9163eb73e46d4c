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
    python bench/memory.py --stages --size 100000   # resident size at each stage
    python bench/memory.py --owners                 # what holds the memory, by owner

With `--stages`, the same scenario file is run by `conro run FILE --out RESULT` in a fresh
process instead, and the process's resident size (VmRSS) and its peak so far (VmHWM,
/proc/self/status) are printed at each stage: the imports done, the scenario loaded, the
world built, the run over, the outputs (summary, result file) written.

With `--owners`, the run's objects once it is over are walked from each of their owners
(the controllers, the observer, the loaded scenario, the rest of the world), each object
counted once, for the first owner that reaches it (`sys.getsizeof`, referents by
`gc.get_referents`; classes, modules and functions are not counted), then from each
attribute of the controllers and of their parts, summed over the modules.
"""

import argparse
import gc
import subprocess
import sys
import tempfile
import tracemalloc
import types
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
            "its 4 signatures (a tuple shared by its code)",
            sys.getsizeof(pr.sigs) + sum(sys.getsizeof(s) for s in pr.sigs),
        ),
    ]
    # (the link's bytes and the negotiation's remote are objects of their own in pure
    # Python only: C arrays in the object in the compiled build, and no attribute)
    if link is not None:
        rows.append(("link", sys.getsizeof(link)))
        if hasattr(link, "b"):
            rows.append(("the link's bytearray", sys.getsizeof(link.b)))
    if neg is not None:
        rows.append(("negotiation", sys.getsizeof(neg)))
        if hasattr(neg, "remote"):
            rows.append(("its remote bytearray", sys.getsizeof(neg.remote)))
    return rows


def observed(obs):
    """Bytes of the observer's records and start times (Observer.nbytes)."""
    return obs.nbytes()


# The child of --stages: `conro run` with the CLI's own steps wrapped to report.
STAGES = """
import sys
def rss(stage):
    got = dict(line.split(":", 1) for line in open("/proc/self/status"))
    now, peak = (int(got[k].split()[0]) / 1024 for k in ("VmRSS", "VmHWM"))
    print(f"  {stage:24s} {now:7.0f} MiB  (peak {peak:5.0f})", file=sys.stderr)
import conro.cli.run as cli
from conro.cli.main import main
rss("imports")
load, run = cli.load_scenario, cli.run_scenario
def loaded(path):
    got = load(path)
    rss("scenario loaded")
    return got
def ran(source, **kw):
    got = run(source, setup=lambda world: rss("world built"), **kw)
    rss("run over")
    return got
cli.load_scenario, cli.run_scenario = loaded, ran
code = main(["run", sys.argv[1], "--out", sys.argv[2]])
rss("outputs written")
sys.exit(code)
"""


def stages(n):
    """Resident size of a `conro run` of the n-module tree at each of its stages."""
    with tempfile.TemporaryDirectory() as folder:
        path = write_scenario(folder, n, 2.0, 10.0, "yaml")
        result = Path(folder) / "result.json"
        done = subprocess.run(
            [sys.executable, "-c", STAGES, str(path), str(result)],
            capture_output=True,
            text=True,
            check=True,
        )
    print(f"{n:,} modules, task at 2, conro run: resident size at each stage")
    print(done.stderr, end="")


_SHARED_KINDS = (
    type,
    types.ModuleType,
    types.FunctionType,
    types.BuiltinFunctionType,
    types.CodeType,
    types.MethodType,
)


def reach(obj, seen):
    """Bytes of obj and of what it reaches that `seen` does not hold yet (added to it)."""
    total = 0
    todo = [obj]
    while todo:
        x = todo.pop()
        if id(x) in seen or isinstance(x, _SHARED_KINDS):
            continue
        seen.add(id(x))
        total += sys.getsizeof(x)
        todo.extend(gc.get_referents(x))
    return total


def fields(obj):
    """The attribute names of obj's class (its __slots__, or its instance dict)."""
    names = [a for cls in type(obj).__mro__ for a in getattr(cls, "__slots__", ())]
    return names or list(vars(obj))


def owners(n):
    """Bytes a module held by each owner of the run's objects, and by each controller
    attribute (a part's own attributes below it), once the run is over."""
    from conro.scenario import load_scenario, run_scenario

    with tempfile.TemporaryDirectory() as folder:
        loaded = load_scenario(write_scenario(folder, n, 2.0, 10.0, "yaml"))
    world = run_scenario(loaded).world
    gc.collect()
    seen = {id(world)}
    print(f"{n:,} modules, task at 2, the run over: bytes a module, by owner")
    for what, obj in (
        ("the controllers and what they hold", world.ctl),
        ("the observer", world.obs),
        ("the loaded scenario", loaded),
        (
            "the rest of the world (its arrays, index, body, queue)",
            [getattr(world, a) for a in dir(world) if not a.startswith("__")],
        ),
    ):
        print(f"  {what:56s} {reach(obj, seen) / n:8.1f}")
    print("the controllers, by attribute (a part's attributes below it):")
    parts = ("Prober", "Link", "Negotiation", "Rng")
    sizes = {}
    seen = set()
    for ctl in world.ctl:
        seen.add(id(ctl))
        sizes["controller"] = sizes.get("controller", 0) + sys.getsizeof(ctl)
        for a in fields(ctl):
            v = getattr(ctl, a, None)
            if type(v).__name__ in parts:
                seen.add(id(v))
                sizes[a] = sizes.get(a, 0) + sys.getsizeof(v)
                for b in fields(v):
                    field = getattr(v, b, None)
                    if sys.getrefcount(field) <= 2:  # made by reading it: a C field's value
                        continue
                    sizes[a + "." + b] = sizes.get(a + "." + b, 0) + reach(field, seen)
            else:
                sizes[a] = sizes.get(a, 0) + reach(v, seen)
    for what, size in sorted(sizes.items(), key=lambda kv: -kv[1]):
        if size >= n:  # a byte a module or more
            print(f"  {what:30s} {size / n:8.1f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=20000)
    ap.add_argument("--stages", action="store_true", help="resident size at each stage")
    ap.add_argument("--owners", action="store_true", help="what holds the memory, by owner")
    args = ap.parse_args()
    if args.stages:
        stages(args.size)
        return
    if args.owners:
        owners(args.size)
        return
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
    after, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    built = marks[0]
    print(f"{n:,} modules, task at 2 ({conro.build()}): live bytes per module")
    print(f"  made with the world  {(built - before) / n:8.0f}")
    print(f"  made during the run  {(after - built) / n:8.0f}")
    print(f"  in all               {(after - before) / n:8.0f}")
    print(f"  at the run's peak    {(peak - before) / n:8.0f}")
    print(f"  of it, the observer's  {observed(world.obs) / n:6.0f}  (records kept, start times)")
    print("one module's objects (bytes each):")
    for what, size in parts(world.ctl[n // 2]):
        print(f"  {what:45s} {size:5d}")


if __name__ == "__main__":
    main()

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

With `--stages`, the same scenario file is run by `conro run FILE --out RESULT` in a fresh
process instead, and the process's resident size (VmRSS) and its peak so far (VmHWM,
/proc/self/status) are printed at each stage: the imports done, the scenario loaded, the
world built, the run over, the outputs (summary, result file) written.
"""

import argparse
import gc
import subprocess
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


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=20000)
    ap.add_argument("--stages", action="store_true", help="resident size at each stage")
    args = ap.parse_args()
    if args.stages:
        stages(args.size)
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

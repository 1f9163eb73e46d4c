"""Benchmark: N modules probing for 60 simulated seconds (issue: foundation).

For `snake:N` and a random tree of N modules, N = 100 .. 100,000: wall time, simulated
module-seconds per wall second, events per wall second (heap events plus probing pulses
delivered) and peak memory per module (tracemalloc, measured on a separate build so that
it does not slow the timed run).

    python bench/probing.py                 # the full table (several minutes)
    python bench/probing.py --sizes 100 1000 --seconds 10
"""

import argparse
import gc
import time
import tracemalloc

from conro.core.params import LinkParams
from conro.model import configuration
from conro.model.random_shapes import random_tree
from conro.sim.build import make_world


def build(shape, n):
    return configuration(f"snake:{n}") if shape == "snake" else random_tree(n, 1)


def peak_bytes_per_module(cfg, n):
    gc.collect()
    tracemalloc.start()
    world = make_world(cfg, params=LinkParams(), seed=1)
    world.run(2.0)  # every module booted, every timer in the heap
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    del world
    return peak / n


def timed(cfg, n, seconds):
    world = make_world(cfg, params=LinkParams(), seed=1)
    gc.collect()
    gc.disable()  # the run allocates almost nothing long-lived
    t0 = time.perf_counter()
    world.run(seconds)
    wall = time.perf_counter() - t0
    gc.enable()
    wrong = sum(1 for i in range(n) if world.ctl[i].topology != world.true_topology(world.names[i]))
    return wall, world.events, world.pulses, wrong


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[100, 1000, 10000, 100000])
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--shapes", nargs="+", default=["snake", "tree"])
    args = ap.parse_args()
    head = (
        f"{'shape':<6} {'N':>8} {'wall s':>8} {'mod-s/wall-s':>13} {'events/s':>11} "
        f"{'heap ev':>10} {'pulses':>11} {'B/module':>9} {'wrong':>6}"
    )
    print(f"probing for {args.seconds:g} simulated seconds (probe period 0.5 s)")
    print(head)
    print("-" * len(head))
    for shape in args.shapes:
        for n in args.sizes:
            cfg = build(shape, n)
            mem = peak_bytes_per_module(cfg, n)
            wall, events, pulses, wrong = timed(cfg, n, args.seconds)
            print(
                f"{shape:<6} {n:>8} {wall:>8.2f} {n * args.seconds / wall:>13,.0f} "
                f"{(events + pulses) / wall:>11,.0f} {events:>10,} {pulses:>11,} "
                f"{mem:>9,.0f} {wrong:>6}",
                flush=True,
            )


if __name__ == "__main__":
    main()

"""Benchmark: the simulator's event queue alone, a calendar queue against one binary heap.

N entries are queued, nine in ten coming back every 0.4 s (a probing tick, with a clock
drift of up to 100 ppm) and one in ten every 50 ms (a handshake timer); each entry popped
is queued again one period later, as the world's loop does with its ticks.  CPU µs per
pop and push, through `sim.engine.Engine` with the world's buckets (1/32 of the tick) and
with one bucket (a plain binary heap, the world's queue before), both by the same calls.

    python bench/queue.py                       # 10,000, 100,000 and 1,000,000 entries
    python bench/queue.py --sizes 100000 --events 2000000
"""

import argparse
import random
import time

from conro.sim.engine import Engine

TICK = 0.4


def one(n, events, width, seed=1):
    rng = random.Random(seed)
    eng = Engine(width)
    period = []
    for i in range(n):
        p = TICK * (1 + rng.uniform(-1e-4, 1e-4)) if i % 10 else 0.05
        period.append(p)
        eng.at(rng.uniform(0.0, TICK), 0, i)
    pop, at = eng.pop, eng.at
    t0 = time.process_time()
    for _ in range(events):
        t, _, kind, i, a, b = pop()
        at(t + period[i], kind, i, a, b)
    return 1e6 * (time.process_time() - t0) / events


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10000, 100000, 1000000])
    ap.add_argument("--events", type=int, default=3000000)
    args = ap.parse_args()
    print(f"{'entries':>9} {'one heap µs':>11} {'calendar µs':>11} {'ratio':>6}")
    for n in args.sizes:
        heap = one(n, args.events, float("inf"))
        cal = one(n, args.events, TICK / 32)
        print(f"{n:>9,} {heap:>11.3f} {cal:>11.3f} {cal / heap:>6.2f}", flush=True)


if __name__ == "__main__":
    main()

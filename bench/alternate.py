"""Benchmark: two or more builds of conro on the same `conro run`, in alternation.

On a shared or virtual machine the speed drifts from hour to hour, so a before and an
after are only comparable when they run one after the other, several times.  Each build
is a folder that holds a `conro` package (a checkout's `src`, or a copy of one, with or
without its compiled modules), put first on `PYTHONPATH` for its runs; `-` is the conro
installed in this interpreter.  The scenario is bench/scale.py's random tree (seed 1) of
`--size` modules with the `move` task at `--at` (until `--at` + 8, or 12 at power-up).
Every run is the CLI in a fresh process; its CPU seconds (user + system) are printed,
with the median and the least of each build, and whether all runs wrote the same result.

    python bench/alternate.py --size 100000 --reps 3 /tmp/before/src src
"""

import argparse
import hashlib
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from scale import write_scenario  # noqa: E402

RUN = "import sys; from conro.cli.main import entry; sys.exit(entry(sys.argv[1:]))"


def run(build, scenario, result):
    """CPU seconds of one `conro run` with `build` first on the path, and its result's hash."""
    env = dict(os.environ)
    if build != "-":
        env["PYTHONPATH"] = os.path.abspath(build)
    cmd = [sys.executable, "-c", RUN, "run", str(scenario), "--out", str(result)]
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"{build}: conro run failed: {proc.stderr.read().decode()[-300:]}")
    return usage.ru_utime + usage.ru_stime, hashlib.sha256(result.read_bytes()).hexdigest()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("builds", nargs="+", help="folders holding a conro package, or -")
    ap.add_argument("--size", type=int, default=10000)
    ap.add_argument("--at", type=float, default=2.0)
    ap.add_argument("--reps", type=int, default=3)
    args = ap.parse_args()
    until = args.at + 8 if args.at else 12.0
    times = {b: [] for b in args.builds}
    hashes = set()
    with tempfile.TemporaryDirectory() as tmp:
        scenario = write_scenario(tmp, args.size, args.at, until, "yaml")
        result = Path(tmp) / "result.json"
        for _ in range(args.reps):
            for b in args.builds:
                cpu, digest = run(b, scenario, result)
                times[b].append(cpu)
                hashes.add(digest)
                print(f"{b}: {cpu:.2f} s", flush=True)
    print(f"{args.size:,} modules, task at {args.at:g}; CPU s of the whole process")
    for b, v in times.items():
        runs = " ".join(f"{x:.2f}" for x in v)
        print(f"{b:40s} median {statistics.median(v):7.2f}  least {min(v):7.2f}  ({runs})")
    print("results: the same bytes" if len(hashes) == 1 else "results: DIFFER")


if __name__ == "__main__":
    main()

"""Benchmark: `conro run` on random trees of 10,000 to 1,000,000 modules (issue: performance).

For each size, a random tree (`conro.model.random_shapes.random_tree`, seed 1) is written
out as an explicit scenario file (every module and link, as a user's big robot would be)
in a temporary folder, and the CLI runs it in a fresh process, twice: with a `move` task
at m1 at power-up (t = 0, until 12) and once probing has settled (t = 2, until 10).

Columns: modules; the task's time; the whole process's wall time (interpreter start-up,
reading and checking the file, the run, the summary and the result file) and its CPU time
(user + system: on a shared machine wall time counts the other processes too); of it, in
CPU seconds of the process, the scenario's loading (`load s`: parse and validate), the
set-up (`build s`: the world, its modules and links) and the event loop (`loop s`: from
the built world to the end of its last event, as VisibleSim's "event loop" is counted in
the issue); heap events plus probing pulses delivered, per CPU second of the loop; frames
sent (`messages`: the result file's total) and CPU µs of the loop per message; peak
resident memory of the whole process (`getrusage` of the child, `ru_maxrss`) per module;
and whether the robot agreed on one gait (`ok`), and when (`agreed`: the simulated time
the last module agreed).  The last lines compare the loop's cost per message at the
largest size with the smallest.

This machine's speed drifts by as much as twice over minutes, more than a 10,000-module
run lasts (and that run the most: docs/performance.md section 14): `--reps K` runs every
row K times, the sizes in turn, and adds each row's medians (the growth line then compares
the medians, and each rep's two runs).

The child is `conro.cli.main.entry(["run", FILE, "--out", RESULT])`, the `conro run`
command itself; this script only wraps its `load_scenario`, `run_scenario`, the world's
building and the epochs' summary to time them, and reads the world's event counters.

    python bench/scale.py                       # 10,000 and 100,000 modules (minutes)
    python bench/scale.py --sizes 10000         # a quick one
    python bench/scale.py --million             # and 1,000,000 (long, several GB)
    python bench/scale.py --reps 3              # each row three times, and the medians
    python bench/scale.py --format json         # the scenario files as .json
    python bench/scale.py --profile prof/       # each run under cProfile, and its breakdown
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

# (task time, until): the two runs
RUNS = ((0.0, 12.0), (2.0, 10.0))


def write_scenario(folder, n, at, until, fmt, seed=1):
    """An explicit scenario of a random tree of n modules, `move` at m1 at time `at`."""
    from conro.model.random_shapes import random_tree

    cfg = random_tree(n, seed)
    doc = {
        "name": f"tree-{n}",
        "seed": seed,
        "robot": {
            "modules": list(cfg.modules),
            "links": [str(link) for link in cfg.links],
        },
        "until": until,
        "events": [{"at": at, "task": {"module": "m1", "name": "move"}}],
    }
    path = Path(folder) / f"tree-{n}-at-{at:g}.{fmt}"
    if fmt == "json":
        path.write_text(json.dumps(doc))
    else:
        import yaml

        dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
        path.write_text(yaml.dump(doc, Dumper=dumper, sort_keys=False))
    return path


def apart(code, *args):
    """`python -c code args...` in a process of its own, its standard output: a child's
    peak resident size counts its parent's at the fork, and this process's would stay
    that of the biggest tree it wrote or the biggest result it read."""
    out = subprocess.run(
        [sys.executable, "-c", code, *map(str, args)], capture_output=True, text=True
    )
    if out.returncode != 0:
        raise RuntimeError(out.stderr.strip()[-300:])
    return out.stdout


def write_apart(folder, n, at, until, fmt):
    """write_scenario, apart."""
    code = (
        "import sys; sys.path.insert(0, sys.argv[1]); from scale import write_scenario; "
        "print(write_scenario(sys.argv[2], int(sys.argv[3]), float(sys.argv[4]), "
        "float(sys.argv[5]), sys.argv[6]))"
    )
    here = Path(__file__).resolve().parent
    return Path(apart(code, here, folder, n, repr(at), repr(until), fmt).strip())


def child(scenario, result, stats, profile=None):
    """In the child process: `conro run SCENARIO --out RESULT`, timed from inside (and
    under cProfile into the file `profile`, if given)."""
    import resource

    import conro.cli.run as cli_run
    import conro.scenario.run as scenario_run
    from conro.cli.main import entry as conro_main
    from conro.scenario.epochs import EpochLog

    times = {}
    load, run = cli_run.load_scenario, cli_run.run_scenario
    build, finish = scenario_run._world, EpochLog.finish

    def timed_load(*a, **k):
        t0 = time.process_time()
        out = load(*a, **k)
        times["load"] = time.process_time() - t0
        times["rss_after_load_kib"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        return out

    def timed_build(*a, **k):
        # the set-up: the world, its modules and links, before the first event
        t0 = time.process_time()
        out = build(*a, **k)
        times["built_at"] = time.process_time()
        times["build"] = times["built_at"] - t0
        return out

    def timed_finish(self, *a, **k):
        # the event loop is over (the run's steps and the fold's sync): what follows is
        # the epochs' summary and the result
        times.setdefault("loop_end", time.process_time())
        return finish(self, *a, **k)

    def timed_run(*a, **k):
        t0, c0 = time.perf_counter(), time.process_time()
        out = run(*a, **k)
        times["run_wall"] = time.perf_counter() - t0
        times["run"] = time.process_time() - c0
        times["loop"] = times["loop_end"] - times["built_at"]
        times["events"] = out.world.events + out.world.pulses
        times["heap_events"] = out.world.events
        times["pulses"] = out.world.pulses
        return out

    cli_run.load_scenario, cli_run.run_scenario = timed_load, timed_run
    scenario_run._world, EpochLog.finish = timed_build, timed_finish
    argv = ["run", scenario, "--out", result]
    if profile:
        import cProfile

        prof = cProfile.Profile()
        code = prof.runcall(conro_main, argv)
        prof.dump_stats(profile)
    else:
        code = conro_main(argv)
    Path(stats).write_text(json.dumps({"code": code, **times}))
    return code


def summary_of(result):
    """The result file's message count and its components' agreement, read apart: and
    only those parts passed back (a million-module component's member list, parsed here,
    would leave this process hundreds of MB big, which the next child's peak resident
    size counts: Linux carries the high-water mark over the exec)."""
    code = (
        "import json, sys; r = json.load(open(sys.argv[1])); "
        "print(json.dumps({'messages': r['messages']['total'], "
        "'components': [{'converged_at': c['converged_at'], 'gait': c['gait']} "
        "for e in r['epochs'] for c in e['components']]}))"
    )
    return json.loads(apart(code, result))


def one(path, n, at, profile=None):
    """Run the CLI on one scenario file in a fresh process; a dict of figures."""
    folder = path.parent
    result, stats = folder / "result.json", folder / "stats.json"
    cmd = [sys.executable, __file__, "--child", str(path), str(result), str(stats)]
    if profile:
        cmd += ["--profile", str(profile)]
    t0 = time.perf_counter()
    # stderr to a file: a pipe nobody reads while we wait would stall a chatty child
    with open(folder / "stderr.txt", "wb") as log:
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=log)
        _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    err = (folder / "stderr.txt").read_text(errors="replace")
    if proc.returncode != 0:
        raise RuntimeError(f"exit {proc.returncode}: {err.strip()[-300:]}")
    s = json.loads(stats.read_text())
    r = summary_of(result)
    comps = r["components"]
    ok = len(comps) == 1 and comps[0]["converged_at"] is not None and comps[0]["gait"]
    return {
        "n": n,
        "at": at,
        "wall": wall,
        "cpu": usage.ru_utime + usage.ru_stime,
        "load": s["load"],
        "build": s["build"],
        "loop": s["loop"],
        "run": s["run"],
        "run_wall": s["run_wall"],
        "events": s["events"],
        "heap_events": s["heap_events"],
        "pulses": s["pulses"],
        "rss_after_load_kib": s["rss_after_load_kib"],
        "rss_kib": usage.ru_maxrss,
        "messages": r["messages"],
        "kib_per_module": usage.ru_maxrss / n,  # ru_maxrss is in KiB on Linux
        "ok": bool(ok),
        "agreed_at": comps[0]["converged_at"] if ok else None,
    }


# Where the time goes: each function's own time (tottime), summed by the file it is in.
GROUPS = (
    ("core: probing", ("conro/core/probing.py",)),
    ("core: link (handshake, frames)", ("conro/core/link.py", "conro/core/wire.py")),
    ("core: negotiation", ("conro/core/negotiation.py",)),
    ("core: controller dispatch", ("conro/core/controller.py",)),
    ("core: the rest", ("conro/core/",)),
    ("sim: world loop and actions", ("conro/sim/world.py", "conro/sim/engine.py")),
    ("sim: observer", ("conro/sim/observer.py",)),
    ("sim: build", ("conro/sim/",)),
    ("heapq push/pop", ("_heapq.heappush", "_heapq.heappop")),
    ("scenario: YAML/JSON parse", ("yaml/", "_yaml", "json/", "_json")),
    (
        "scenario: validate",
        ("pydantic", "conro/scenario/", "conro/model/", "conro/rules/"),
    ),
    ("result, epochs, summary", ("conro/present/", "conro/cli/", "rich/")),
)


def group_of(func):
    filename, _, name = func
    where = f"{filename}:{name}"
    for label, keys in GROUPS:
        if any(k in where for k in keys):
            return label
    return "other (builtins, interpreter start-up, imports)"


def where_the_time_goes(prof, r):
    """Print the profile's own time by group, and its top functions."""
    import pstats

    st = pstats.Stats(str(prof))
    total = st.total_tt
    by = {}
    calls = {}
    for func, (_, nc, tt, _, _) in st.stats.items():
        g = group_of(func)
        by[g] = by.get(g, 0.0) + tt
        calls[g] = calls.get(g, 0) + nc
    print(f"  profile {prof.name}: {total:.1f} s under cProfile; own time by group:")
    for g, tt in sorted(by.items(), key=lambda kv: -kv[1]):
        print(f"    {g:<48} {tt:>7.2f} s {100 * tt / total:>5.1f} % {calls[g]:>12,} calls")
    print(
        f"    events per message {r['events'] / max(1, r['messages']):.1f} "
        f"(heap events {r['heap_events']:,}, pulses {r['pulses']:,})"
    )
    for f, (_, nc, tt, _, _) in sorted(st.stats.items()):
        if f[2] in ("<built-in method _heapq.heappop>", "<built-in method _heapq.heappush>"):
            print(f"    {f[2][17:-1]}: {nc:,} calls, {tt:.2f} s, {1e6 * tt / nc:.2f} µs a call")
    print("  top functions by own time:")
    st.sort_stats("tottime").print_stats(12)


def row_text(r, until):
    """One row of the table (a run, or the medians of several)."""
    return (
        f"{r['n']:>9,} {r['at']:>7g} {until:>5g} {r['wall']:>8.1f} {r['cpu']:>8.1f} "
        f"{r['load']:>7.2f} {r['build']:>7.2f} {r['loop']:>8.1f} {r['events']:>11,} "
        f"{r['events'] / r['loop']:>9,.0f} "
        f"{r['messages']:>10,} {1e6 * per_message(r):>7.1f} "
        f"{r['kib_per_module']:>10.2f} {r['agreed_at'] or float('nan'):>6.2f} "
        f"{'yes' if r['ok'] else 'NO':>3}"
    )


def median_row(rows):
    """The runs of one size and task time as one row: each figure's median."""
    from statistics import median

    out = dict(rows[0])
    out.pop("rep", None)  # (the rep a run was: not a median's)
    for key in ("wall", "cpu", "load", "build", "loop", "run", "run_wall", "kib_per_module"):
        out[key] = median(r[key] for r in rows)
    out["ok"] = all(r["ok"] for r in rows)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10000, 100000])
    ap.add_argument("--million", action="store_true", help="also 1,000,000 modules (long)")
    ap.add_argument("--format", choices=("yaml", "json"), default="yaml")
    ap.add_argument("--at", type=float, nargs="+", help="only these task times (0, 2)")
    ap.add_argument(
        "--reps",
        type=int,
        default=1,
        help="run each row this many times, the sizes in turn, and add their medians",
    )
    ap.add_argument("--json", action="store_true", help="also print each row as JSON")
    ap.add_argument(
        "--profile",
        metavar="DIR",
        help="run each child under cProfile: DIR/tree-N-at-T.prof, and where the time goes",
    )
    ap.add_argument("--child", nargs=3, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        raise SystemExit(child(*args.child, profile=args.profile))
    sizes = args.sizes + ([1000000] if args.million else [])
    runs = [(at, until) for at, until in RUNS if args.at is None or at in args.at]
    load1 = os.getloadavg()[0]
    print(f"conro run on random trees ({args.format} scenario files); load average {load1:.2f}")
    head = (
        f"{'modules':>9} {'task at':>7} {'until':>5} {'wall s':>8} {'cpu s':>8} {'load s':>7} "
        f"{'build s':>7} {'loop s':>8} {'events':>11} {'events/s':>9} {'messages':>10} "
        f"{'µs/msg':>7} {'KiB/module':>10} {'agreed':>6} {'ok':>3}"
    )
    print(head)
    print("-" * len(head))
    done = {}  # (n, at) -> the rows of its runs
    with tempfile.TemporaryDirectory(prefix="conro-scale-") as tmp:
        files = {}
        # The sizes in turn, rep after rep: this machine's speed drifts over minutes, and
        # a row's median then comes from the same stretch of time as the others'.
        for rep in range(args.reps):
            for n in sizes:
                for at, until in runs:
                    if (n, at) not in files:
                        folder = Path(tmp) / f"tree-{n}-at-{at:g}"
                        folder.mkdir()
                        files[n, at] = write_apart(folder, n, at, until, args.format)
                    prof = None
                    if args.profile:
                        Path(args.profile).mkdir(parents=True, exist_ok=True)
                        name = f"tree-{n}-at-{at:g}" + (f"-{rep + 1}" if args.reps > 1 else "")
                        prof = Path(args.profile).resolve() / f"{name}.prof"
                    try:
                        r = one(files[n, at], n, at, prof)
                    except RuntimeError as e:
                        print(f"{n:>9} {at:>7g} {until:>5g} failed: {e}", flush=True)
                        continue
                    r["rep"] = rep
                    done.setdefault((n, at), []).append(r)
                    print(row_text(r, until), flush=True)
                    if args.json:
                        print(json.dumps(r), flush=True)
                    if prof:
                        where_the_time_goes(prof, r)
    if args.reps > 1 and done:
        print(f"medians of {args.reps} runs each:")
        for n in sizes:
            for at, until in runs:
                if (n, at) in done:
                    m = median_row(done[n, at])
                    print(row_text(m, until), flush=True)
                    if args.json:
                        print(json.dumps({"median_of": len(done[n, at]), **m}), flush=True)
    growth(done, sizes, runs)
    print(f"load average at the end {os.getloadavg()[0]:.2f} (2 cores; over 1: shared)")


def growth(done, sizes, runs):
    """The loop's cost per message at the largest size against the smallest: the medians',
    and with several reps each rep's own (its two runs made one after the other, where
    the medians may pair runs of different moments), which shows how far the machine's
    drift moves the figure."""
    small, big = min(sizes), max(sizes)
    for at, _ in runs:
        if small == big or (small, at) not in done or (big, at) not in done:
            continue
        a, b = median_row(done[small, at]), median_row(done[big, at])
        per_a, per_b = per_message(a), per_message(b)
        line = (
            f"task at {at:g}: the loop's µs a message {1e6 * per_b:.1f} at {big:,} modules, "
            f"{1e6 * per_a:.1f} at {small:,}: {per_b / per_a:.2f} times"
        )
        bigs = {r["rep"]: r for r in done[big, at]}
        pairs = [(r, bigs[r["rep"]]) for r in done[small, at] if r["rep"] in bigs]
        if len(pairs) > 1:
            each = ", ".join(f"{per_message(y) / per_message(x):.2f}" for x, y in pairs)
            line += f" (rep by rep: {each})"
        print(line)


def per_message(r):
    """A run's loop CPU seconds per message."""
    return r["loop"] / max(1, r["messages"])


if __name__ == "__main__":
    main()

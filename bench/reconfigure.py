"""Benchmark: self-reconfiguration carried out by the modules, in the simulator and in MuJoCo.

For each case the robot is given `reconfigure` with a goal (`to:`, planned when the
scenario loads) at t = 1 s and `then: move`.  Over many seeds (each a different scenario
seed: boot times, clock drifts, the docking receivers' noise and loss draws; in physics
also every servo's zero off by up to `--jitter` degrees, drawn per seed, as in hand-built
modules, so that every pose the plan commands comes out wrong) it prints: success (the
last epoch's links are the goal's and its component runs the goal's gait), simulated
seconds from the task to the new gait's agreement, the run's messages in all (the
negotiations', the plan's and the gait's SYNC), and in physics the real-time factor during
the reconfiguration (from the task to the plan's end).

Targets (issue 10): >= 95 % success in physics; >= 10x real time during reconfiguration
for 10 modules; the planner answers in <= 2 s for 10 modules (bench/plan.py).

    python bench/reconfigure.py [--seeds 50] [--hosts sim,physics] [--cases loop8,...]
"""

import argparse
import statistics
import time

from rich.console import Console
from rich.table import Table

from conro.model import configuration
from conro.scenario import run_scenario

T7 = {  # scenarios/snake-to-t.yaml's T: m7 with the legs m1 and m2, the tail m3-m6
    "modules": [f"m{i}" for i in range(1, 8)],
    "links": ["m3.f-m4.b", "m4.f-m5.b", "m5.f-m6.b", "m6.f-m7.b", "m7.l-m1.b", "m7.r-m2.b"],
}
# name: (robot, goal, origin, the goal's gait, until)
CASES = {
    "loop8": ("snake:8", "loop:8", "m1", "rolling", 40.0),
    "loop10": ("snake:10", "loop:10", "m1", "rolling", 40.0),
    "open8": ("loop:8", "snake:8", "m1", "caterpillar", 25.0),
    "t7": ("snake:7", T7, "m4", "butterfly", 40.0),
}
TASK_AT = 1.0


def scenario(case, seed):
    robot, goal, origin, _, until = CASES[case]
    task = {"module": origin, "name": "reconfigure", "to": goal, "then": "move"}
    return {
        "name": f"bench-{case}",
        "seed": seed,
        "robot": robot,
        "until": until,
        "events": [{"at": TASK_AT, "task": task}],
    }


def one(case, seed, physics, jitter):
    robot, goal, origin, gait, until = CASES[case]
    setup = None
    if physics:
        from conro.physics.perturb import servo_zero_errors

        def setup(world):
            servo_zero_errors(world, seed, jitter)

    marks = [(0.0, time.perf_counter())]  # (simulated time, wall clock) as the run goes

    def progress(t, until):
        marks.append((t, time.perf_counter()))

    result = run_scenario(scenario(case, seed), physics=physics, setup=setup, progress=progress)
    wall = marks[-1][1] - marks[0][1]
    done = [r["t"] for r in result.world.obs.dicts() if r["ev"] in ("plan_done", "plan_failed")]
    d = result.to_dict()
    last = d["epochs"][-1]
    want = configuration(goal).links
    comps = last["components"]
    ok = sorted(last["links"]) == sorted(want) and len(comps) == 1 and comps[0]["gait"] == gait
    agreed = None
    for ep in d["epochs"]:
        for comp in ep["components"]:
            if (
                sorted(ep["links"]) == sorted(want)
                and comp["gait"] == gait
                and comp["converged_at"] is not None
            ):
                agreed = comp["converged_at"]
                break
        if agreed is not None:
            break
    return {
        "ok": ok,
        "time": None if agreed is None else agreed - TASK_AT,
        "messages": d["messages"]["total"],
        "rtf": window_rtf(marks, TASK_AT, done[0] if done else until),
        "wall": wall,
    }


def window_rtf(marks, start, end):
    """Simulated seconds per wall second between simulated times start and end (the
    reconfiguration), from the run's progress marks (1/200 of the run apart)."""
    first = max((m for m in marks if m[0] <= start), default=marks[0])
    last = min((m for m in marks if m[0] >= end), default=marks[-1])
    return (last[0] - first[0]) / max(last[1] - first[1], 1e-9)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=50)
    ap.add_argument("--hosts", default="sim,physics")
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--jitter", type=float, default=3.0, help="servo zero error, degrees")
    args = ap.parse_args()
    console = Console(width=130)
    table = Table(title=f"self-reconfiguration, {args.seeds} seeds (one core of this machine)")
    for col in ("case", "host", "success", "to new gait (s)", "messages", "real time ×"):
        table.add_column(col, justify="left" if col in ("case", "host") else "right")
    for case in args.cases.split(","):
        robot, goal, *_ = CASES[case]
        label = f"{robot} → {goal if isinstance(goal, str) else 'T (m7, legs m1, m2)'}"
        for host in args.hosts.split(","):
            runs = [one(case, s, host == "physics", args.jitter) for s in range(args.seeds)]
            good = [r for r in runs if r["ok"]]
            times = [r["time"] for r in good if r["time"] is not None]
            msgs = [r["messages"] for r in runs]
            rtf = [r["rtf"] for r in runs]
            table.add_row(
                label,
                host,
                f"{len(good)}/{len(runs)} ({100 * len(good) / len(runs):.0f} %)",
                f"{statistics.mean(times):.1f} (max {max(times):.1f})" if times else "-",
                f"{statistics.mean(msgs):.0f}",
                f"{statistics.median(rtf):.0f}" if host == "physics" else "-",
            )
            console.print(f"{label} {host}: {len(good)}/{len(runs)}", style="dim")
    console.print(table)
    console.print(
        "targets: >= 95 % success in physics; >= 10x real time during reconfiguration for 10 "
        "modules (real time x: median over the seeds, from the task to the plan's end)"
    )


if __name__ == "__main__":
    main()

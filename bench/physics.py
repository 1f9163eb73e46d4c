"""Benchmark: the MuJoCo backend's speed, and how fast the gaits really move.

1. Real-time factor (simulated seconds per wall second, one core) for snake:10, quadruped,
   hexapod and snake:100 walking, with every controller, probing and the link layer
   running: the whole physics host, not MuJoCo alone.  Target: >= 20x for snake:10.
2. Caterpillar speed (cm/min, centre of mass, from the moment the gait runs) for snakes
   of 2..10 modules under three settings: the default parameters; the hardware-like set
   (conro.physics.model.HARDWARE), under which the CONRO hardware's 30 cm/min for a
   10-module caterpillar is the reference; and the hardware-like set with the tuned gait
   (src/conro/data/caterpillar-tuned.yaml).

    python bench/physics.py
    python bench/physics.py --seconds 30 --timestep 0.002
"""

import argparse
import time
from importlib import resources

from rich.console import Console
from rich.table import Table

from conro.physics.model import DEFAULTS, HARDWARE
from conro.scenario import run_scenario

SETTLE = 6.0  # seconds before the gait is measured: negotiation, then the first cycle


def scenario(robot, head, until, physics, rules=None):
    sc = {
        "name": f"bench-{robot}",
        "robot": robot,
        "physics": physics,
        "until": until,
        "events": [{"at": 1.0, "task": {"module": head, "name": "move"}}],
    }
    if rules is not None:
        sc["rules"] = rules
    return sc


def measure(robot, head, until, physics, rules=None):
    """(wall seconds, gait, cm/min) of one run."""
    t0 = time.perf_counter()
    result = run_scenario(scenario(robot, head, until, physics, rules))
    wall = time.perf_counter() - t0
    (comp,) = result.to_dict()["epochs"][0]["components"]
    path = [p for p in comp["path"] if p[0] >= SETTLE]
    dx = ((path[-1][1] - path[0][1]) ** 2 + (path[-1][2] - path[0][2]) ** 2) ** 0.5
    speed = dx / (path[-1][0] - path[0][0]) * 6000.0
    if result.world.warnings():
        raise SystemExit(f"{robot}: MuJoCo warnings {result.world.warnings()}")
    return wall, comp["gait"], speed


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=60.0, help="simulated seconds per run")
    ap.add_argument("--timestep", type=float, default=DEFAULTS["timestep"])
    ap.add_argument("--skip-rtf", action="store_true")
    args = ap.parse_args()
    console = Console()
    base = {"timestep": args.timestep}
    if not args.skip_rtf:
        table = Table(title=f"real-time factor, timestep {args.timestep} s, {args.seconds:g} s")
        for col in ("robot", "modules", "gait", "wall (s)", "real-time factor", "cm/min"):
            table.add_column(col, justify="left" if col in ("robot", "gait") else "right")
        for robot, head, n in (
            ("snake:10", "m1", 10),
            ("quadruped", "s1", 6),
            ("hexapod", "s2", 9),
            ("snake:100", "m1", 100),
        ):
            wall, gait, speed = measure(robot, head, args.seconds, base)
            table.add_row(
                robot, str(n), gait, f"{wall:.2f}", f"{args.seconds / wall:.1f}x", f"{speed:.1f}"
            )
        console.print(table)
    tuned = str(resources.files("conro.data").joinpath("caterpillar-tuned.yaml"))
    table = Table(title=f"caterpillar speed (cm/min), timestep {args.timestep} s")
    for col in ("modules", "default", "hardware-like", "hardware-like + tuned gait"):
        table.add_column(col, justify="right")
    for n in range(2, 11):
        row = [str(n)]
        for physics, rules in (
            (base, None),
            (dict(base, **HARDWARE), None),
            (dict(base, **HARDWARE), tuned),
        ):
            _, _, speed = measure(f"snake:{n}", "m1", args.seconds, physics, rules)
            row.append(f"{speed:.1f}")
        table.add_row(*row)
    console.print(table)
    console.print("CONRO hardware, 10-module caterpillar: about 30 cm/min")


if __name__ == "__main__":
    main()

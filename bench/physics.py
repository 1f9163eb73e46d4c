"""Benchmark: the MuJoCo backend's speed, and how fast the gaits really move.

1. Real-time factor (simulated seconds per wall second, one core) for snake:10, quadruped,
   hexapod and snake:100 walking, with every controller, probing and the link layer
   running: the whole physics host, not MuJoCo alone.  Target: >= 20x for snake:10.
2. Caterpillar speed (cm/min, centre of mass, from the moment the gait runs) for snakes
   of 2..10 modules under the default (CONRO-like) parameters, where the paper's 30
   cm/min is the reference; under the `fast` preset; and the default with the tuned gait
   (src/conro/data/caterpillar-tuned.yaml).
3. Rolling: loops of 6, 8 and 10 stood on their side under `move`, per preset.
4. Ring closing: a snake of 6, 7, 8 and 10 is given `reconfigure` to its loop and carries
   out the planner's plan itself (every module bends its own yaw joint, then m1 guides
   its back connector in by its infrared readings and latches); when it docked and how
   many latches it took, or why not, per preset.
5. Servo torque: which closings the CONRO-like servos (0.3 N.m) cannot do and what
   torque does them (a snake of 10 flat, in its yaw joints; a snake of 8 standing, in its
   pitch joints, which then rolls).

    python bench/physics.py
    python bench/physics.py --seconds 30 --timestep 0.002
"""

import argparse
import time
from importlib import resources

from rich.console import Console
from rich.table import Table

from conro.physics.model import DEFAULTS, PRESETS
from conro.scenario import run_scenario

SETTLE = 10.0  # seconds before the gait is measured: negotiation, then the first cycle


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
    for col in ("modules", "default (conro)", "fast", "default + tuned gait"):
        table.add_column(col, justify="right")
    settings = ((base, None), (dict(base, preset="fast"), None), (base, tuned))
    for n in range(2, 11):
        row = [str(n)]
        for physics, rules in settings:
            _, _, speed = measure(f"snake:{n}", "m1", args.seconds, physics, rules)
            row.append(f"{speed:.1f}")
        table.add_row(*row)
    console.print(table)
    console.print("CONRO hardware (the paper): caterpillars average about 30 cm/min")

    table = Table(title="rolling speed (cm/min), loops stood on their side")
    table.add_column("modules", justify="right")
    for name in PRESETS:
        table.add_column(name, justify="right")
    for n in (6, 8, 10):
        row = [str(n)]
        for name in PRESETS:
            _, gait, speed = measure(f"loop:{n}", "m1", args.seconds, dict(base, preset=name))
            row.append(f"{speed:.1f}" if gait == "rolling" else gait)
        table.add_row(*row)
    console.print(table)

    table = Table(title="a snake closes itself into a ring: its own motion, m1's guided dock")
    table.add_column("modules", justify="right")
    for name in PRESETS:
        table.add_column(name, justify="right")
    for n in (6, 7, 8, 10):
        row = [str(n)]
        for name in PRESETS:
            row.append(closes(n, dict(base, preset=name)))
        table.add_row(*row)
    console.print(table)

    table = Table(title="servo torque: what the CONRO-like servos cannot do, and what can")
    for col in ("closing", "N·m", "outcome"):
        table.add_column(col)
    for torque in (0.3, 0.5):
        table.add_row(
            "snake:10, yaw (flat)", f"{torque:g}", closes(10, dict(base, servo_torque=torque))
        )
    for torque in (0.3, 0.5, 0.8):
        table.add_row(
            "snake:8, pitch (standing)", f"{torque:g}", stands(8, dict(base, servo_torque=torque))
        )
    console.print(table)


def stands(n, physics):
    """A snake of n closing itself with its pitch joints (a ring standing on its side),
    then `move`: the dock, and how far the ring rolls by t = 40 s."""
    bend = 360.0 / n
    poses = [{"path": ["f"] * k, "pose": {"pitch": bend, "yaw": 0}} for k in range(n)]
    dock = {
        "path": [],
        "connector": "b",
        "do": "dock",
        "to": {"path": ["f"] * (n - 1), "connector": "f"},
    }
    plan = [{"together": poses, "over": 4.0}, dock]
    task = {"module": "m1", "name": "reconfigure", "then": "move", "plan": plan}
    sc = {"name": "standing", "robot": f"snake:{n}", "physics": physics, "until": 40.0,
          "events": [{"at": 1.0, "task": task}]}  # fmt: skip
    result = run_scenario(sc, trace=True)
    if not any(r["ev"] == "plan_done" for r in result.world.obs.dicts()):
        return "no dock"
    (comp,) = result.to_dict()["epochs"][-1]["components"]
    return f"docked; {comp['gait']} {comp['displacement_m']:.2f} m"


def closes(n, physics):
    """How a snake of n fares given `reconfigure` to loop:n (planned at load)."""
    task = {"module": "m1", "name": "reconfigure", "to": f"loop:{n}", "then": "move"}
    sc = {"name": "closing", "robot": f"snake:{n}", "physics": physics, "until": 25.0,
          "events": [{"at": 1.0, "task": task}]}  # fmt: skip
    trace = list(run_scenario(sc, trace=True).world.obs.dicts())
    done = [r["t"] for r in trace if r["ev"] == "plan_done"]
    readings = [r["arg"][1] for r in trace if r["ev"] == "sensed"]
    seen = [x[0] for x in readings if x is not None]
    latches = sum(1 for r in trace if r["ev"] == "dock")
    if done:
        return f"docked at {done[0]:.1f} s ({latches} latch{'es' if latches > 1 else ''})"
    return "no dock: " + (f"sensed at most {max(seen)}/255" if seen else "nothing sensed")


if __name__ == "__main__":
    main()

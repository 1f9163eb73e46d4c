"""Benchmark: how long the planner takes (target: <= 2 s for 10 modules), and its plans.

python bench/plan.py
"""

import time

from rich.console import Console
from rich.table import Table

from conro.model import configuration
from conro.physics.model import ModuleModel
from conro.plan import plan

T7 = {
    "modules": [f"m{i}" for i in range(1, 8)],
    "links": ["m1.f-m2.b", "m2.f-m3.b", "m4.l-m1.b", "m4.r-m5.b", "m5.f-m6.b", "m6.f-m7.b"],
}
T7_JOINTS = {  # scenarios/snake-to-t.yaml's T, which joints alone reach
    "modules": [f"m{i}" for i in range(1, 8)],
    "links": ["m3.f-m4.b", "m4.f-m5.b", "m5.f-m6.b", "m6.f-m7.b", "m7.l-m1.b", "m7.r-m2.b"],
}
CASES = [
    ("snake:7", "T (m7, legs m1, m2)", T7_JOINTS, "m4"),
    ("snake:7", "T (arms of 3 on m4.l, m4.r)", T7, "m4"),
    ("snake:6", "loop:6", "loop:6", "m1"),
    ("snake:7", "loop:7", "loop:7", "m1"),
    ("snake:8", "loop:8", "loop:8", "m1"),
    ("snake:10", "loop:10", "loop:10", "m1"),
    ("loop:8", "snake:8", "snake:8", "m1"),
    ("snake:10", "loop:10 from m5", "loop:10", "m5"),
]


def main():
    console = Console()
    table = Table(title="the planner (one core of this 2-core machine; best of 3)")
    for col in ("robot", "goal", "origin", "steps", "kinds", "seconds"):
        table.add_column(col, justify="right" if col in ("steps", "seconds") else "left")
    mm = ModuleModel()
    for robot, label, goal, origin in CASES:
        best = None
        for _ in range(3):
            t0 = time.perf_counter()
            steps, _ = plan(configuration(robot), configuration(goal), origin, mm)
            wall = time.perf_counter() - t0
            best = wall if best is None else min(best, wall)
        kinds = " ".join(type(s).__name__.lower() for s in steps)
        table.add_row(robot, label, origin, str(len(steps)), kinds, f"{best:.3f}")
    console.print(table)
    console.print("target: <= 2 s for 10 modules")


if __name__ == "__main__":
    main()

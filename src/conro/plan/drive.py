"""Joints driven from outside the controllers, for benchmarks and tests: a joint motion of
a plan carried out by ramping the servo targets, and a dock tried where the modules are.

Until the controller carries plans with joint motions (the lead's work on the core), this
is how bench/physics.py and the tests show what the module's servos can do: for example,
that a snake drags itself over the floor into a ring and docks its own tail.
"""

import math
from collections.abc import Mapping, Sequence

from ..core.params import LinkParams
from ..core.ports import index
from ..core.rules import RuleTable
from ..model.configuration import Configuration
from ..physics.model import ModuleModel
from ..physics.world import PhysicsWorld
from ..sim.build import link_ports
from .search import plan
from .steps import Dock, Motion


def drive(
    world: PhysicsWorld, goal: Mapping[str, Sequence[float]], start: float, over: float
) -> None:
    """From `start` on, ramp the servo targets of `goal` {module: (pitch, yaw) radians}
    linearly over `over` seconds, and ignore the controllers' own joint commands."""
    world.body.external_joints = True
    begin: dict[tuple[int, int], float] = {}

    def ramp(w: PhysicsWorld) -> None:
        if w.t_phys < start:
            return
        f = min(1.0, (w.t_phys - start) / over)
        for name, angles in goal.items():
            k = w.slot[w.index[name]]
            for j, a in enumerate(angles):
                begin.setdefault((k, j), w.target[2 * k + j])
                w.target[2 * k + j] = begin[(k, j)] + f * (a - begin[(k, j)])

    world.on_step.append(ramp)


def planned_loop(
    robot: Configuration,
    goal: Configuration,
    origin: str,
    mm: ModuleModel,
    params: LinkParams,
    rules: RuleTable,
    settle: float = 2.0,
    start: float = 1.0,
) -> tuple[PhysicsWorld, float, bool]:
    """Carry out a plan of one joint motion and one dock (a loop closure) in physics.

    Returns (world, gap before the dock in metres, docked)."""
    (motion, dock), _ = plan(robot, goal, origin, mm)
    assert isinstance(motion, Motion) and isinstance(dock, Dock)  # as the plan goes
    world = PhysicsWorld(
        robot.modules, [link_ports(x) for x in robot.iter_links()], params, rules=rules, model=mm
    )
    angles = {p.actor: (math.radians(p.pitch), math.radians(p.yaw)) for p in motion.poses}
    drive(world, angles, start, motion.over)
    world.run(start + motion.over + settle)
    i, c = world.index[dock.actor], index(dock.connector)
    j, cj = world.index[dock.to.module], index(dock.to.connector)
    here, there = world.body.connector(i, c), world.body.connector(j, cj)
    gap = math.dist(here[0], there[0])
    world._dock(i, world.t_phys, c, True)  # the host's DOCK: the capture rule decides
    return world, gap, world.peer[i * 4 + c] == j * 4 + cj


__all__ = ["drive", "planned_loop"]

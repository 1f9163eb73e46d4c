"""Plan steps as the host side knows them: what the loader makes of a scenario's plan,
what the planner emits, what `conro plan` prints (docs/scenarios.md, "Reconfiguration
plans").

Every step is routed from the plan's origin (the module given the task) by `path`, the
connector hops taken on the robot as it is when the step leaves.  `actor` is the module
the path reaches and `to` the intended partner of a dock or an approach (names for the
observer and for checking: a controller never sees them).  Angles in degrees from
straight, times in seconds.
"""

from typing import Any, NamedTuple

Path = tuple[str, ...]  # connector letters, hop by hop


class Target(NamedTuple):
    module: str
    connector: str  # a letter
    path: Path = ()  # hops from the origin on the robot as the task found it


class Undock(NamedTuple):
    path: Path
    connector: str
    actor: str = ""


class Dock(NamedTuple):
    path: Path
    connector: str
    to: Target
    actor: str = ""


class Approach(NamedTuple):
    """The actor's piece (separate from the partner's) moves itself to the partner."""

    path: Path
    connector: str
    to: Target
    actor: str = ""


class Pose(NamedTuple):
    path: Path
    pitch: float
    yaw: float
    actor: str = ""


class Motion(NamedTuple):
    """One or more modules move their joints at once, over `over` seconds."""

    poses: tuple[Pose, ...]
    over: float


Step = Undock | Dock | Approach | Motion


def step_dict(step: Step) -> dict[str, Any]:
    """The scenario-file form of a step (what the schema reads back)."""
    path = list(step.path) if not isinstance(step, Motion) else None
    if isinstance(step, Undock):
        return {"path": path, "connector": step.connector, "do": "undock"}
    if isinstance(step, (Dock, Approach)):
        do = "dock" if isinstance(step, Dock) else "approach"
        to = {"path": list(step.to.path), "connector": step.to.connector}
        return {"path": path, "connector": step.connector, "do": do, "to": to}
    if isinstance(step, Motion):
        poses = [
            {"path": list(p.path), "pose": {"pitch": p.pitch, "yaw": p.yaw}} for p in step.poses
        ]
        if len(poses) == 1:
            return {**poses[0], "over": step.over}
        return {"together": poses, "over": step.over}
    raise TypeError(f"not a plan step: {step!r}")


def describe(step: Step) -> str:
    """A few words on a step, by module names (for comments and summaries)."""
    if isinstance(step, Undock):
        return f"{step.actor} undocks {step.actor}.{step.connector}"
    if isinstance(step, Dock):
        return f"{step.actor}.{step.connector} docks to {step.to.module}.{step.to.connector}"
    if isinstance(step, Approach):
        return (
            f"{step.actor}'s piece approaches {step.to.module}.{step.to.connector}"
            f" and docks {step.actor}.{step.connector} to it"
        )
    if isinstance(step, Motion):
        moved = ", ".join(f"{p.actor} {p.pitch:+g}/{p.yaw:+g}" for p in step.poses)
        return f"joints (pitch/yaw) over {step.over:g} s: {moved}"
    raise TypeError(f"not a plan step: {step!r}")


__all__ = [
    "Approach",
    "Dock",
    "Motion",
    "Path",
    "Pose",
    "Step",
    "Target",
    "Undock",
    "describe",
    "step_dict",
]

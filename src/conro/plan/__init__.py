"""Reconfiguration planning, on the host side (the controller never plans): given a robot
and a goal configuration over the same modules, the undocks, joint motions, docks and
docking approaches that reach it under CONRO's kinematics.

`steps` is the plan's step form, `search` the planner, `ik` closes loops, `approach`
judges docking approaches, `check` replays a hand-written plan, `emit` writes YAML.
Layer: above conro.kinematics and conro.physics.model, below conro.scenario.
"""

from typing import TYPE_CHECKING, Any

__all__ = ["PlanError", "plan"]

if TYPE_CHECKING:
    from .search import PlanError, plan


def __getattr__(name: str) -> Any:
    """`plan` and `PlanError`, from the planner when first asked for: a scenario's plan
    steps (steps.py) load without the planner's geometry (numpy)."""
    if name in __all__:
        from . import search

        return getattr(search, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

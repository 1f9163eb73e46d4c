"""What a job keeps of its run (SPEC section 13), and the job-level figures of summaries.

A results line holds, per component of the last epoch, the figures the SPEC names; the
summaries and plots need one number per job, so `scalars` folds the components: the robot
has converged when its last component has, messages add up, speeds and distances average.
"""

from collections.abc import Iterable
from typing import Any

from ..scenario import Result
from .schema import Line

# Per component of the last epoch, in this order; speed only where physics ran.
COMPONENT = (
    "modules",
    "task",
    "gait",
    "converged_at",
    "messages",
    "displacement_m",
    "speed_cm_per_min",
)

# One number per job, for summary.csv, the tables and the plots.
SCALARS = ("converged_at", "agreed", "messages", "displacement_m", "speed_cm_per_min")

SHORT = {  # column heads of tables
    "converged_at": "converged at (s)",
    "agreed": "agreed",
    "messages": "messages",
    "displacement_m": "moved (m)",
    "speed_cm_per_min": "cm/min",
}

UNITS = {
    "converged_at": "converged at (simulated s)",
    "agreed": "components agreed (fraction)",
    "messages": "messages in the last epoch",
    "displacement_m": "displacement (m)",
    "speed_cm_per_min": "speed (cm/min)",
}


def reduce(result: Result) -> dict[str, Any]:
    """The figures of a finished run (a scenario Result) for its results line."""
    d = result.to_dict()
    last = d["epochs"][-1]
    comps = [{k: c[k] for k in COMPONENT if k in c} for c in last["components"]]
    checks = d["expect"]
    return {
        "scenario": d["scenario"],
        "messages": d["messages"],
        "components": comps,
        "expect_ok": all(c["ok"] for c in checks) if checks else None,
    }


def _mean(values: Iterable[float | None]) -> float | None:
    given = [v for v in values if v is not None]
    return sum(given) / len(given) if given else None


def scalars(line: Line) -> dict[str, Any]:
    """{figure: number or None} of one job (None for a failed job)."""
    if not line.get("ok"):
        return dict.fromkeys(SCALARS)
    comps = line["components"]
    times = [c["converged_at"] for c in comps]
    return {
        "converged_at": None if not comps or None in times else max(times),
        "agreed": sum(c["gait"] is not None for c in comps) / len(comps) if comps else None,
        "messages": sum(c["messages"] for c in comps),
        "displacement_m": _mean(c["displacement_m"] for c in comps),
        "speed_cm_per_min": _mean(c.get("speed_cm_per_min") for c in comps),
    }

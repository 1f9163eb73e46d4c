"""A run told in words: expectations and what was found instead, the steps of a plan."""

import re
from collections.abc import Iterable
from typing import Any

from .names import module_list, natural

_NUMBERED = re.compile(r"(\D*)(\d+)")


def modules(names: Iterable[str], most: int = 12) -> str:
    """'m1–m7' for a run of numbers, else the names: 'L1 R1 s1', or 'm1 … m40 (40)'."""
    names = natural(names)
    parts = [_NUMBERED.fullmatch(n) for n in names]
    matched = [p for p in parts if p is not None]
    if len(names) >= 3 and len(matched) == len(parts) and len({p.group(1) for p in matched}) == 1:
        numbers = [int(p.group(2)) for p in matched]
        if numbers == list(range(numbers[0], numbers[0] + len(numbers))):
            return f"{names[0]}–{names[-1]}"
    return module_list(names, most)


def _doing(gait: str | None, task: str | None) -> str:
    if gait is None:
        return "not agreed on anything" if task is None else f"still agreeing on {task}"
    return gait if task in (None, "move") else f"{task} ({gait})"


def expectation(check: dict[str, Any]) -> str:
    """'expected m1–m7 to be one component doing butterfly at 35 s; found m1–m4
    (caterpillar) and m5–m7 (hold)'."""
    want = []
    if check.get("gait"):
        want.append(f"doing {check['gait']}")
    if check.get("task"):
        want.append(f"with task {check['task']}")
    text = (
        f"expected {modules(check['component'])} to be one component "
        f"{' '.join(want)} at {check['at']:g} s".replace("  ", " ")
    )
    if check["ok"]:
        return text
    seen = check.get("seen") or []
    if not seen:
        return text + "; found none of these modules alive"
    found = [f"{modules(c['modules'])} ({_doing(c['gait'], c['task'])})" for c in seen]
    missing = set(check["component"]) - {m for c in seen for m in c["modules"]}
    if missing:
        found.append(f"{modules(missing)} not alive")
    return (
        text
        + "; found "
        + (", ".join(found[:-1]) + " and " if len(found) > 1 else "")
        + (found[-1])
    )


_STEP = {"dock": "docks", "undock": "undocks"}


def plans(trace: Iterable[dict[str, Any]]) -> list[str]:
    """One line per plan in a trace (dicts as in --trace): given, each step, the end."""
    out: list[dict[str, Any]] = []
    for r in trace:
        ev = r["ev"]
        if ev == "plan":
            out.append({"head": f"{r['m']} was given a plan of {r['arg']} steps at {r['t']:g} s",
                        "steps": [], "end": None, "t": None})  # fmt: skip
        elif not out:
            continue
        elif ev in _STEP and (out[-1]["t"] is None or r["t"] <= out[-1]["t"] + 1e-6):
            failed = "FAILED (nothing within reach)" if ev == "dock" else "FAILED"
            mark = "ok" if r["ok"] else failed
            out[-1]["steps"].append(f"{r['t']:.2f} s {r['m']} {_STEP[ev]} {r['c']}: {mark}")
        elif ev in ("plan_done", "plan_failed"):
            out[-1]["t"] = r["t"]
            out[-1]["end"] = (
                f"done at {r['t']:.2f} s"
                if ev == "plan_done"
                else f"FAILED at step {r['arg']} ({r['t']:.2f} s), then the task after it"
            )
    return ["; ".join([p["head"], *p["steps"], p["end"] or "not finished"]) for p in out]

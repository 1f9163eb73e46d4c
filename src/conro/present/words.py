"""A run told in words: expectations and what was found instead, the steps of a plan."""

import re
from collections.abc import Iterable
from typing import Any, cast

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


_LETTER = "blrf"


class _Told:
    """One plan being told: its head, its steps in words, how it ended."""

    def __init__(self, r: dict[str, Any]) -> None:
        self.head = f"{r['m']} was given a plan of {r['arg']} steps at {r['t']:g} s"
        self.steps: list[str] = []
        self.end: str | None = None
        self.t: float | None = None  # when it ended
        self.moving: tuple[int, list[str], str] | None = None  # (step, modules, line)
        self.guide: dict[str, Any] | None = None  # the guided dock under way

    def motion(self, r: dict[str, Any]) -> None:
        """A module began its part of a motion: one line per motion, its modules grow."""
        step, over = r["arg"][0], r["arg"][3]
        if self.moving is None or self.moving[0] != step or self.steps[-1] != self.moving[2]:
            self.moving = (step, [], "")
            self.steps.append("")
        names = self.moving[1]
        names.append(r["m"])
        line = f"moves: {modules(names)} over {over:g} s"
        self.moving = (step, names, line)
        self.steps[-1] = line

    def guiding(self, r: dict[str, Any]) -> None:
        self.guide = {"m": r["m"], "c": _LETTER[r["arg"]], "t": r["t"], "readings": 0,
                      "nothing": 0, "latches": 0, "best": 0}  # fmt: skip

    def sensed(self, r: dict[str, Any]) -> None:
        g = self.guide
        if g is None or g["m"] != r["m"]:
            return
        g["readings"] += 1
        reading = r["arg"][1]
        if reading is None:
            g["nothing"] += 1
        else:
            g["best"] = max(g["best"], reading[0])

    def latch(self, r: dict[str, Any]) -> None:
        g = self.guide
        if g is not None and g["m"] == r["m"] and g["c"] == r["c"]:
            g["latches"] += 1
            if r["ok"]:
                self.steps.append(self._guided(r["t"], "docked"))
                self.guide = None
            return
        mark = "ok" if r["ok"] else "FAILED (nothing within reach)"
        self.steps.append(f"{r['t']:.2f} s {r['m']} docks {r['c']}: {mark}")

    def _guided(self, t: float, outcome: str) -> str:
        g = cast(dict[str, Any], self.guide)
        seen = g["readings"] - g["nothing"]
        return (
            f"{g['t']:.2f} s {g['m']} guides {g['c']} in: {g['readings']} readings "
            f"({seen} of a partner, the strongest {g['best']}/255), {g['latches']} "
            f"latch{'es' if g['latches'] != 1 else ''}; {outcome} at {t:.2f} s"
        )

    def undock(self, r: dict[str, Any]) -> None:
        mark = "ok" if r["ok"] else "FAILED (nothing to let go)"
        self.steps.append(f"{r['t']:.2f} s {r['m']} undocks {r['c']}: {mark}")

    def over(self, r: dict[str, Any]) -> None:
        self.t = r["t"]
        if r["ev"] == "plan_done":
            self.end = f"done at {r['t']:.2f} s"
            return
        if r["ev"] == "plan_superseded":
            self.end = f"given up at step {r['arg'] + 1} ({r['t']:.2f} s): another task won"
            return
        why = ""
        if self.guide is not None:
            g = self.guide
            self.steps.append(self._guided(r["t"], "given up"))
            why = (
                ": nothing sensed of a partner"
                if g["readings"] == g["nothing"]
                else ": the partner was sensed but the latch never caught"
            )
        self.end = f"FAILED at step {r['arg']} ({r['t']:.2f} s){why}, then the task after it"

    def line(self) -> str:
        return "; ".join([self.head, *self.steps, self.end or "not finished"])


# The kinds of record plans() reads: a caller may hand it only these (Observer.dicts).
PLAN_RECORDS = (
    "plan",
    "motion",
    "guiding",
    "sensed",
    "dock",
    "undock",
    "plan_done",
    "plan_failed",
    "plan_superseded",
)


def plans(trace: Iterable[dict[str, Any]]) -> list[str]:
    """One line per plan in a trace (dicts as in --trace): given, each step (motions, the
    guided docks with their readings and latches, undocks), how it ended and why.  The
    records of kinds not in PLAN_RECORDS are skipped: a caller may leave them out."""
    out: list[_Told] = []
    for r in trace:
        ev = r["ev"]
        if ev == "plan":
            out.append(_Told(r))
            continue
        if not out or (out[-1].t is not None and r["t"] > out[-1].t + 1e-6):
            continue
        told = out[-1]
        if ev == "motion":
            told.motion(r)
        elif ev == "guiding":
            told.guiding(r)
        elif ev == "sensed":
            told.sensed(r)
        elif ev == "dock":
            told.latch(r)
        elif ev == "undock":
            told.undock(r)
        elif ev in ("plan_done", "plan_failed", "plan_superseded"):
            told.over(r)
    return [p.line() for p in out]

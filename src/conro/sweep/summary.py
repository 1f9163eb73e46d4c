"""summary.csv (one row per job, the figures flattened) and the means over seeds.

A grid key named `seed` is the sweep's replicates: `means` groups the jobs by every other
param and gives each figure's mean, lowest and highest over the seeds.  Those groups are
what the tables (the command's closing table, docs/experiments.md) and the plots show.
"""

import csv
import io
import json
from collections.abc import Mapping, Sequence
from typing import Any

from .figures import COMPONENT, SCALARS, SHORT, scalars
from .load import Sweep, params_key
from .schema import CASE, Line, Params

Stats = tuple[float, float, float, int]  # (mean, lowest, highest, jobs with the figure)

SEED = "seed"
NAMES_SHOWN = 12  # a component's module names in the CSV, beyond that first … last (count)


def text(value: object) -> str:
    """A param value as one cell or label: scalars as they are, the rest as JSON."""
    if value is None:
        return ""
    if isinstance(value, str | int | float) and not isinstance(value, bool):
        return str(value)
    return json.dumps(value)


def _modules(names: Sequence[str]) -> str:
    if len(names) <= NAMES_SHOWN:
        return " ".join(names)
    return f"{names[0]} … {names[-1]} ({len(names)})"


def rows(
    sweep: Sweep, lines: Sequence[Line], timings: Mapping[str, Line] | None = None
) -> tuple[list[str], list[list[str]]]:
    """(header, rows) of summary.csv, for `lines` in the sweep's order."""
    timings = timings or {}
    kinds = sorted({k for ln in lines if ln.get("ok") for k in ln["messages"]["by_kind"]})
    width = max((len(ln["components"]) for ln in lines if ln.get("ok")), default=0)
    physics = any("speed_cm_per_min" in c for ln in lines if ln.get("ok") for c in ln["components"])
    per = ["size"] + [k for k in COMPONENT if k != "speed_cm_per_min" or physics]
    header = (
        list(sweep.param_keys)
        + ["ok", "error", *SCALARS, "messages_total"]
        + [f"messages.{k}" for k in kinds]
        + ["components", "expect_ok", "wall_s"]
        + [f"c{i + 1}.{k}" for i in range(width) for k in per]
    )
    out = []
    for ln in lines:
        row = [text(ln["params"].get(k)) for k in sweep.param_keys]
        row += ["true" if ln.get("ok") else "false", ln.get("error", "")]
        row += [text(v) for v in scalars(ln).values()]
        timing = timings.get(params_key(ln["params"]), {})
        if ln.get("ok"):
            by_kind = ln["messages"]["by_kind"]
            row += [str(ln["messages"]["total"])] + [str(by_kind.get(k, 0)) for k in kinds]
            expect = ln["expect_ok"]
            row += [str(len(ln["components"])), "" if expect is None else str(expect).lower()]
        else:
            row += [""] * (1 + len(kinds) + 2)
        row.append(text(timing.get("wall_s")))
        comps = ln.get("components", [])
        for i in range(width):
            c = comps[i] if i < len(comps) else None
            for k in per:
                if c is None:
                    row.append("")
                elif k == "size":
                    row.append(str(len(c["modules"])))
                elif k == "modules":
                    row.append(_modules(c["modules"]))
                else:
                    row.append(text(c.get(k)))
        out.append(row)
    return header, out


def csv_text(sweep: Sweep, lines: Sequence[Line], timings: Mapping[str, Line] | None = None) -> str:
    header, body = rows(sweep, lines, timings)
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(body)
    return buf.getvalue()


def group_keys(sweep: Sweep) -> list[str]:
    """The params that tell groups apart: all but the seed (when the grid has seeds), and
    where the cases are named, the name stands for the values the case sets."""
    named = sweep.case_keys[:1] == [CASE]
    return [
        k
        for k in sweep.param_keys
        if not (k == SEED and SEED in sweep.grid_keys)
        and not (named and k in sweep.case_keys and k != CASE)
    ]


def means(sweep: Sweep, lines: Sequence[Line]) -> list[dict[str, Any]]:
    """[{"group": {key: value}, "jobs": n, "failed": n, figure: stats}] in the sweep's
    order, where stats is (mean, lowest, highest, how many jobs had the figure) over the
    seeds of the group, or None when no job had it."""
    keys = group_keys(sweep)
    groups: dict[str, tuple[Params, list[Line]]] = {}
    for ln in lines:
        group = {k: ln["params"].get(k) for k in keys}
        groups.setdefault(params_key(group), (group, []))[1].append(ln)
    out = []
    for group, members in groups.values():
        entry: dict[str, Any] = {"group": group, "jobs": len(members)}
        entry["failed"] = sum(not ln.get("ok") for ln in members)
        values = [scalars(ln) for ln in members]
        for fig in SCALARS:
            got = [v[fig] for v in values if v[fig] is not None]
            entry[fig] = (sum(got) / len(got), min(got), max(got), len(got)) if got else None
        out.append(entry)
    return out


_DIGITS = {
    "converged_at": 2,
    "agreed": 2,
    "messages": 0,
    "displacement_m": 3,
    "speed_cm_per_min": 1,
}


def number(fig: str, value: float) -> str:
    digits = _DIGITS.get(fig, 3)
    return f"{value:.{digits}f}"


def stat_text(fig: str, stats: Stats | None, jobs: int) -> str:
    """'mean (lowest–highest)' of a group, with how many jobs had no value, or '-'."""
    if stats is None:
        return "-"
    mean, low, high, n = stats
    shown = number(fig, mean)
    if number(fig, low) != number(fig, high):
        shown += f" ({number(fig, low)}–{number(fig, high)})"
    if n < jobs:
        shown += f" [{jobs - n} none]"
    return shown


def means_table(sweep: Sweep, lines: Sequence[Line]) -> tuple[list[str], list[list[str]], int]:
    """(header, rows, numeric columns) of the means over seeds, as text: the table the
    command prints and the report shows."""
    groups = means(sweep, lines)
    figures = [f for f in SCALARS if any(g[f] is not None for g in groups)]
    if "speed_cm_per_min" in figures:  # the speed says it; summary.csv has the distance
        figures.remove("displacement_m")
    keys = group_keys(sweep)
    header = keys + ["jobs"] + [SHORT[f] for f in figures]
    rows = []
    for g in groups:
        jobs = f"{g['jobs']}" + (f" ({g['failed']} failed)" if g["failed"] else "")
        rows.append(
            [text(g["group"][k]) for k in keys]
            + [jobs]
            + [stat_text(f, g[f], g["jobs"]) for f in figures]
        )
    return header, rows, len(keys)


def failures(lines: Sequence[Line]) -> list[tuple[str, list[Line]]]:
    """[(error, [lines it failed])], each distinct error once, in the sweep's order."""
    by_error: dict[str, list[Line]] = {}
    for ln in lines:
        if not ln.get("ok"):
            by_error.setdefault(ln["error"], []).append(ln)
    return list(by_error.items())


def params_text(params: Params) -> str:
    return ", ".join(f"{k}={text(v)}" for k, v in params.items())

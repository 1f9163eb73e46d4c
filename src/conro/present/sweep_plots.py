"""Plots of a sweep: each figure against each grid key, mean and spread over the seeds.

One picture per (figure, key): the key's values along x, one line per combination of the
other params (a case, another grid key), the mean over seeds with markers, a band from the
lowest to the highest seed, and each seed as a faint dot.  Figures that are the same in
every job (every run agreed, say) are left out.  A key whose values are one
sized shape (`snake:1` … `snake:10`, `tree:10` … `tree:100000`) is plotted against the size,
on a log axis when it spans a hundredfold or more; other text values are categories.
"""

import io
import os
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from conro.sweep.figures import UNITS, scalars  # noqa: E402
from conro.sweep.load import Sweep  # noqa: E402
from conro.sweep.schema import Line, Params  # noqa: E402
from conro.sweep.store import write_atomic  # noqa: E402
from conro.sweep.summary import SEED, group_keys, text  # noqa: E402

_SIZED = re.compile(r"([a-z]+):([0-9]+)(?::[0-9]+)?")

# (x positions, tick labels or None, axis label suffix, log?)
Axis = tuple[Sequence[float], list[str] | None, str, bool]
Ticks = tuple[list[str] | None, Sequence[float], str, bool]  # the same, ticks first
Series = dict[str | None, list[tuple[float, dict[str, Any]]]]  # label -> [(x, figures)]


def _axis(values: Sequence[Any]) -> Axis:
    """(x positions, tick labels or None, axis label suffix, log?) for a key's values."""
    if all(isinstance(v, int | float) and not isinstance(v, bool) for v in values):
        xs = [float(v) for v in values]
        return xs, None, "", _wide(xs)
    shapes = [_SIZED.fullmatch(v) if isinstance(v, str) else None for v in values]
    found = [m for m in shapes if m is not None]
    if len(found) == len(shapes) and len({m.group(1) for m in found}) == 1:
        xs = [float(m.group(2)) for m in found]
        return xs, None, f" (modules of {found[0].group(1)}:N)", _wide(xs)
    return list(range(len(values))), [text(v) for v in values], "", False


def _wide(xs: Sequence[float]) -> bool:
    return min(xs) > 0 and max(xs) >= 100 * min(xs)


def _series_label(group: Params, key: str) -> str | None:
    others = {k: v for k, v in group.items() if k != key}
    if not others:
        return None
    if "case" in others and len(others) == 1:
        return text(others["case"])
    return ", ".join(f"{k}={text(v)}" for k, v in others.items())


def _save(fig: Figure, path: Path) -> None:
    png = io.BytesIO()
    try:
        fig.savefig(png, format="png", dpi=110)
    finally:
        plt.close(fig)
    write_atomic(path, png.getvalue())


def x_keys(sweep: Sweep, lines: Sequence[Line]) -> list[str]:
    """The grid keys (not the seed) that take more than one value; the case keys if none."""

    def varies(k: str) -> bool:
        return len({text(ln["params"].get(k)) for ln in lines}) > 1

    keys = [k for k in sweep.grid_keys if k != SEED and varies(k)]
    return keys or [k for k in sweep.case_keys if varies(k)]


def draw(folder: str | os.PathLike[str], sweep: Sweep, lines: Sequence[Line]) -> list[Path]:
    """Write folder/FIGURE-vs-KEY.png for every figure that varies; returns the paths."""
    folder = Path(folder)
    along = x_keys(sweep, lines)
    if along:
        folder.mkdir(parents=True, exist_ok=True)
    others = group_keys(sweep)
    values = [scalars(ln) for ln in lines]
    # a figure that is the same in every job (every run agreed, say) has nothing to show
    figures = [f for f in UNITS if len({v[f] for v in values if v[f] is not None}) > 1]
    failed = sum(not ln.get("ok") for ln in lines)
    paths = []
    for key in along:
        order = list(dict.fromkeys(text(ln["params"].get(key)) for ln in lines))
        raw = {text(ln["params"].get(key)): ln["params"].get(key) for ln in lines}
        xs, ticks, suffix, log = _axis([raw[o] for o in order])
        where = dict(zip(order, xs, strict=True))
        series: Series = {}  # label -> [(x, the figures of one job)]
        for ln, v in zip(lines, values, strict=True):
            group = {k: ln["params"].get(k) for k in others}
            label = _series_label(group, key)
            series.setdefault(label, []).append((where[text(ln["params"].get(key))], v))
        for fig_name in figures:
            paths.append(
                _one(folder, sweep, key, fig_name, series, (ticks, xs, suffix, log), failed)
            )
    return paths


def _one(
    folder: Path, sweep: Sweep, key: str, fig_name: str, series: Series, axis: Ticks, failed: int
) -> Path:
    ticks, xs, suffix, log = axis
    fig, ax = plt.subplots(figsize=(7, 4.2))
    missing = sum(v[fig_name] is None for points in series.values() for _, v in points) - failed
    for i, (label, points) in enumerate(series.items()):
        colour = f"C{i % 10}"
        by_x: dict[float, list[float]] = {}
        for x, v in points:
            if v[fig_name] is not None:
                by_x.setdefault(x, []).append(v[fig_name])
        if not by_x:
            continue
        at = sorted(by_x)
        mean = [sum(by_x[x]) / len(by_x[x]) for x in at]
        ax.fill_between(
            at, [min(by_x[x]) for x in at], [max(by_x[x]) for x in at], color=colour, alpha=0.18
        )
        ax.plot(at, mean, "o-", color=colour, label=label, markersize=4)
        dots = [(x, y) for x in at for y in by_x[x]]
        ax.plot(*zip(*dots, strict=True), ".", color=colour, alpha=0.35, markersize=3)
    if ticks is not None:
        ax.set_xticks(xs, ticks, rotation=30 if max(map(len, ticks)) > 6 else 0)
    if log:
        ax.set_xscale("log")
    ax.set_xlabel(key + suffix)
    ax.set_ylabel(UNITS[fig_name])
    ax.set_title(f"{sweep.name}: {UNITS[fig_name]} against {key}", fontsize=11)
    ax.grid(alpha=0.3)
    if any(label is not None for label in series):
        ax.legend(fontsize=8)
    note = "line: mean over seeds; band: lowest to highest"
    if failed:
        note += f"; {failed} failed jobs not shown"
    if missing:  # e.g. converged_at of a run that never converged
        note += f"; {missing} jobs without a value not shown"
    fig.text(0.99, 0.01, note, ha="right", fontsize=7)
    fig.tight_layout()
    path = folder / f"{fig_name}-vs-{key}.png"
    _save(fig, path)
    return path

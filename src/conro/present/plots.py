"""PNG pictures of a run (matplotlib, the `plots` extra): each epoch's robot, a timeline of
the epochs, and with physics the centre-of-mass paths.

The robot is drawn from above in CONRO geometry (layout.py): each module a pointed box
whose point is its front connector, coloured by the behaviour it runs, its name inside;
each piece captioned with its gait and an arrow when it moves (forward is to the right).
The figure grows with the robot, so that labels keep their size, up to a width past which
everything is scaled down.  Every text carries a gid, so that the tests can check that no
label overlaps another or leaves the picture.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any

from .colours import FAILED, behaviour_colour, dark, gait_colour
from .names import module_list
from .scene import Scene, scene

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from matplotlib.text import Text

    from ..scenario import Result


UNIT = 42.0  # points per grid unit (one module)
MIN_UNIT = 16.0  # smaller than this, module names are left out
MAX_WIDTH = 15.0  # inches
NAME_PT = 7.0
CAPTION_PT = 8.0
_BODY = ((-0.30, -0.20), (0.14, -0.20), (0.30, 0.0), (0.14, 0.20), (-0.30, 0.20))


def _plt() -> ModuleType:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _dict(result: Result | dict[str, Any]) -> dict[str, Any]:
    return result if isinstance(result, dict) else result.to_dict()


def _outline(x: float, y: float, heading: float) -> list[tuple[float, float]]:
    r = math.radians(heading)
    c, s = math.cos(r), math.sin(r)
    return [(x + px * c - py * s, y + px * s + py * c) for px, py in _BODY]


def _extent(sc: Scene, unit: float) -> tuple[float, float, float, float]:
    xs: list[float] = []
    ys: list[float] = []
    for piece, text in zip(sc.pieces, sc.captions, strict=True):
        x0, y0, x1, y1 = piece.box
        half = max(x1 - x0 + 1.0, len(text) * 0.62 * CAPTION_PT / unit + 0.3) / 2
        cx = (x0 + x1) / 2
        xs += [cx - half, cx + half]
        ys += [y0 - 0.6, y1 + 0.95]
    return min(xs), max(xs), min(ys), max(ys)


def epoch_figure(result: Result | dict[str, Any], n: int) -> Figure:
    """The figure of epoch n (1-based) of a result (a Result or its dict)."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch, Polygon, Rectangle

    plt = _plt()
    data = _dict(result)
    epoch = data["epochs"][n - 1]
    unit = UNIT
    sc = scene(epoch, unit, CAPTION_PT)
    x0, x1, y0, y1 = _extent(sc, unit)
    if (x1 - x0) * unit / 72 > MAX_WIDTH:  # scale down, captions take more units then
        unit = max(MIN_UNIT * 0.75, MAX_WIDTH * 72 / (x1 - x0))
        sc = scene(epoch, unit, CAPTION_PT)
        x0, x1, y0, y1 = _extent(sc, unit)
    names = unit >= MIN_UNIT
    w_in, h_in = (x1 - x0) * unit / 72, (y1 - y0) * unit / 72
    used = sorted(
        {sc.behaviour.get(m) for p in sc.pieces for m in p.modules if m not in sc.failed},
        key=lambda b: (b is None, b or ""),
    )
    handles: list[Artist] = [
        Patch(facecolor=behaviour_colour(b), edgecolor="black", label=b or "no behaviour")
        for b in used
    ]
    if sc.failed:
        handles.append(Patch(facecolor=FAILED, edgecolor="black", label="failed module"))
    handles.append(
        Line2D([], [], marker=">", ls="", color="black", label="pointed end: front connector f")
    )
    ncol = min(len(handles), max(1, int((max(w_in, 5.0) + 0.4) / 2.3)))
    legend_h = 0.28 * math.ceil(len(handles) / ncol) + 0.15
    fig_w, fig_h = max(w_in, 5.0) + 0.4, h_in + 0.5 + legend_h + 0.1
    fig = plt.figure(figsize=(fig_w, fig_h))
    ax = fig.add_axes(
        [(fig_w - w_in) / 2 / fig_w, (legend_h + 0.1) / fig_h, w_in / fig_w, h_in / fig_h]
    )
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.axis("off")
    for piece, text in zip(sc.pieces, sc.captions, strict=True):
        for a, b, _kind in piece.links:
            (xa, ya), (xb, yb) = piece.pos[a], piece.pos[b]
            through_failed = a in sc.failed or b in sc.failed
            ax.plot(
                [xa, xb],
                [ya, yb],
                ":" if through_failed else "-",
                color="#555555",
                lw=max(1.0, unit / 14),
                zorder=1,
                solid_capstyle="butt",
            )
        for cell, (x, y) in piece.pos.items():
            h = piece.heading[cell]
            if cell in piece.hidden:
                ax.add_patch(
                    Rectangle(
                        (x - 0.42, y - 0.2), 0.84, 0.4, fc="white", ec="#555555", ls="--", zorder=2
                    )
                )
                if names:
                    ax.text(
                        x, y, f"…{len(piece.hidden[cell])}…", ha="center", va="center",
                        fontsize=NAME_PT * unit / UNIT, zorder=3, gid=f"name:{cell}",
                    )  # fmt: skip
                continue
            fill = FAILED if cell in sc.failed else behaviour_colour(sc.behaviour.get(cell))
            ax.add_patch(
                Polygon(
                    _outline(x, y, h),
                    closed=True,
                    fc=fill,
                    ec="black",
                    lw=0.8,
                    zorder=2,
                    gid=f"module:{cell}",
                )  # fmt: skip
            )
            if names:
                r = math.radians(h)
                cx, cy = x - 0.08 * math.cos(r), y - 0.08 * math.sin(r)
                room = (0.44 if abs(math.cos(r)) > 0.7 else 0.40) * unit  # points across
                size = min(NAME_PT * unit / UNIT, room / (0.62 * len(cell)))
                ax.text(
                    cx, cy, cell, ha="center", va="center", fontsize=size, zorder=3,
                    color="white" if dark(fill) else "black", gid=f"name:{cell}",
                )  # fmt: skip
        bx0, _by0, bx1, by1 = piece.box
        ax.text(
            (bx0 + bx1) / 2, by1 + 0.45, text, ha="center", va="bottom", fontsize=CAPTION_PT,
            gid=f"caption:{piece.modules[0]}",
        )  # fmt: skip
    fig.text(
        0.5, 1 - 0.1 / fig_h, f"{data['scenario']}: epoch {n} of {len(data['epochs'])}, "
        f"{epoch['start']:g}–{epoch['end']:g} s", ha="center", va="top", fontsize=10,
        gid="title",
    )  # fmt: skip
    fig.legend(
        handles=handles, loc="lower center", ncol=ncol, fontsize=7.5, frameon=False,
        bbox_to_anchor=(0.5, 0.05 / fig_h), handlelength=1.4, columnspacing=1.2,
    )  # fmt: skip
    _fit_names(fig, ax, {c: h for p in sc.pieces for c, h in p.heading.items()})
    return fig


def _fit_names(fig: Figure, ax: Axes, heading: dict[str, float]) -> None:
    """Shrink a module's name until it fits inside the module (long names, small scale)."""
    renderer = fig.canvas.get_renderer()  # type: ignore[attr-defined]  # the Agg canvas has it
    bodies = {gid[7:]: p for p in ax.patches if (gid := p.get_gid() or "").startswith("module:")}
    for text in ax.texts:
        gid = text.get_gid() or ""
        body = bodies.get(gid[5:]) if gid.startswith("name:") else None
        if body is None:
            continue
        room = body.get_window_extent(renderer)
        r = math.radians(heading[gid[5:]])
        across = room.width * (0.62 if abs(math.cos(r)) > 0.7 else 0.82)  # the point is not room
        while text.get_window_extent(renderer).width > across and float(text.get_fontsize()) > 3.5:
            text.set_fontsize(float(text.get_fontsize()) * 0.92)


def draw_epochs(result: Result | dict[str, Any], outdir: str | os.PathLike[str]) -> list[Path]:
    """epoch-N.png for every epoch; returns the paths written."""
    plt = _plt()
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    paths = []
    for n in range(1, len(_dict(result)["epochs"]) + 1):
        fig = epoch_figure(result, n)
        path = outdir / f"epoch-{n}.png"
        fig.savefig(path, dpi=100)
        plt.close(fig)
        paths.append(path)
    return paths


def timeline_figure(result: Result | dict[str, Any]) -> Figure:
    """One bar per component and epoch, coloured by gait; a bar's label only where it fits."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    plt = _plt()
    data = _dict(result)
    rows: dict[str, int] = {}
    gaits: list[str | None] = []
    for epoch in data["epochs"]:
        for comp in epoch["components"]:
            rows.setdefault(module_list(comp["modules"], most=6), len(rows))
            if comp["gait"] not in gaits:
                gaits.append(comp["gait"])
    fig_h = 1.3 + 0.32 * len(rows) + 0.3 * math.ceil(len(gaits) / 4)
    fig, ax = plt.subplots(figsize=(9, fig_h))
    labels: list[tuple[Text, str, float]] = []
    for epoch in data["epochs"]:
        width = epoch["end"] - epoch["start"]
        for comp in epoch["components"]:
            y = rows[module_list(comp["modules"], most=6)]
            colour = gait_colour(comp["gait"])
            ax.barh(y, width, left=epoch["start"], color=colour, edgecolor="black", height=0.6)
            text = f"{comp['gait'] or 'no agreement'} · {comp['messages']} msgs"
            labels.append(
                (
                    ax.text(
                        epoch["start"] + width / 2,
                        y,
                        text,
                        ha="center",
                        va="center",
                        fontsize=7,
                        color="white" if dark(colour) else "black",
                        gid=f"bar:{epoch['start']:g}:{y}",
                    ),  # fmt: skip
                    comp["gait"] or "no agreement",
                    width,
                )
            )
            if comp["converged_at"] is not None:
                ax.plot([comp["converged_at"]] * 2, [y - 0.3, y + 0.3], "k:", lw=1)
    ax.set_yticks(list(rows.values()), list(rows.keys()), fontsize=7)
    ax.set_xlim(0, data["until"])
    ax.set_xlabel("simulated time (s)")
    ax.set_title(f"{data['scenario']}: epochs and the gait of each component", fontsize=9)
    ax.invert_yaxis()
    handles: list[Artist] = [
        Patch(facecolor=gait_colour(g), edgecolor="black", label=g or "no agreement") for g in gaits
    ]
    handles.append(Line2D([], [], ls=":", color="black", label="converged"))
    fig.legend(
        handles=handles, loc="lower center", ncol=min(len(handles), 5), fontsize=7,
        frameon=False,
    )  # fmt: skip
    fig.tight_layout(rect=(0, 0.3 * math.ceil(len(handles) / 5) / fig_h, 1, 1))
    # a bar too narrow for its label gets the gait alone, or nothing (the colour says it)
    renderer = fig.canvas.get_renderer()
    for label, short, width in labels:
        room = abs(ax.transData.transform((width, 0))[0] - ax.transData.transform((0, 0))[0])
        if label.get_window_extent(renderer).width > room - 4:
            label.set_text(short)
            if label.get_window_extent(renderer).width > room - 4:
                label.remove()
    return fig


def draw_timeline(result: Result | dict[str, Any], path: str | os.PathLike[str]) -> Path:
    plt = _plt()
    fig = timeline_figure(result)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return Path(path)


def draw_paths(result: Result | dict[str, Any], path: str | os.PathLike[str]) -> Path:
    """Top view of every component's centre-of-mass path, epoch by epoch (physics runs)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    colours = plt.get_cmap("tab10")
    k = 0
    for epoch in _dict(result)["epochs"]:
        for comp in epoch["components"]:
            pts = comp.get("path") or []
            if len(pts) < 2:
                continue
            xs = [p[1] for p in pts]
            ys = [p[2] for p in pts]
            colour = colours(k % 10)
            k += 1
            speed = comp.get("speed_cm_per_min")
            label = (
                f"{epoch['start']:g}–{epoch['end']:g} s, {module_list(comp['modules'], most=4)}: "
                f"{comp['gait'] or 'no agreement'}"
            )
            label += "" if speed is None else f", {speed:.0f} cm/min"
            ax.plot(xs, ys, color=colour, lw=1.8, label=label)
            ax.plot(xs[0], ys[0], "o", color=colour, ms=4)
            ax.annotate(
                "",
                (xs[-1], ys[-1]),
                (xs[-2], ys[-2]),
                arrowprops={"arrowstyle": "->", "color": colour},
            )
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    name = _dict(result)["scenario"]
    ax.set_title(f"{name}: centre-of-mass paths (dot: epoch start)", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return Path(path)

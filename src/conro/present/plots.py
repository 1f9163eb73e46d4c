"""PNG pictures of a run: each epoch's robot with its spanning tree and gait roles, and a
timeline of the epochs with each component's gait and messages.

The robot is drawn the way CONRO modules sit: a module's f connector continues its axis,
l and r turn left and right; a module hanging from a connector faces away from it.
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

GAIT_COLOURS = {
    None: "#bbbbbb",
    "hold": "#8c8c8c",
    "caterpillar": "#1f77b4",
    "rolling": "#17becf",
    "butterfly": "#ff7f0e",
    "four-legged-walk": "#2ca02c",
    "six-legged-walk": "#9467bd",
    "legged-walk": "#8c564b",
}
# unit vectors for a heading 0..3 (east, north, west, south)
_DIRS = ((1, 0), (0, 1), (-1, 0), (0, -1))
_TURN = {3: 0, 1: 1, 2: -1}  # f straight on, l to the left, r to the right


def layout(modules, links):
    """{module: (x, y)} laid out along the connectors, component by component."""
    at = {}  # module -> list of (connector on it, other module, other's connector)
    for male, c, female in links:
        at.setdefault(male, []).append((c, female, 0))
        at.setdefault(female, []).append((0, male, c))
    pos, heading = {}, {}
    x0 = 0.0
    for start in modules:
        if start in pos:
            continue
        pos[start], heading[start] = (x0, 0.0), 0
        stack = [start]
        while stack:
            m = stack.pop()
            for c, other, oc in at.get(m, ()):
                if other in pos:
                    continue
                if c == 0:  # `other` holds us by its connector oc: it sits behind us
                    h = heading[m]
                    d = _DIRS[(h + 2) % 4]
                    heading[other] = (h - _TURN[oc]) % 4
                else:
                    h = (heading[m] + _TURN[c]) % 4
                    d = _DIRS[h]
                    heading[other] = h
                x, y = pos[m]
                pos[other] = (x + d[0], y + d[1])
                stack.append(other)
        x0 = max(p[0] for p in pos.values()) + 3.0
    return pos


def draw_epochs(result, outdir):
    """epoch-N.png for every epoch; returns the paths written."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    paths = []
    for n, (epoch, (links, parents)) in enumerate(
        zip(result.epochs, result.drawings, strict=True), start=1
    ):
        modules = [m for comp in epoch["components"] for m in comp["modules"]]
        pos = layout(modules, links)
        gait_of, role_of = {}, {}
        for comp in epoch["components"]:
            for m in comp["modules"]:
                gait_of[m] = comp["gait"]
                role_of[m] = comp["behaviors"].get(m)
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for male, _c, female in links:
            if male in pos and female in pos:
                tree = parents.get(male) == female or parents.get(female) == male
                (x1, y1), (x2, y2) = pos[male], pos[female]
                ax.plot(
                    [x1, x2],
                    [y1, y2],
                    "-",
                    color="#333333" if tree else "#bbbbbb",
                    lw=3 if tree else 1.2,
                    zorder=1,
                )
        for m, (x, y) in pos.items():
            ax.scatter(
                [x],
                [y],
                s=500,
                color=GAIT_COLOURS.get(gait_of.get(m), "#d62728"),
                edgecolors="black",
                zorder=2,
            )
            ax.text(x, y, m, ha="center", va="center", fontsize=7, zorder=3)
            if role_of.get(m):
                ax.text(x, y - 0.38, role_of[m], ha="center", va="top", fontsize=6, zorder=3)
        gaits = sorted({str(g) for g in gait_of.values()})
        ax.set_title(
            f"{result.loaded.model.name}: epoch {n}, {epoch['start']:g}–{epoch['end']:g} s  "
            f"({', '.join(gaits)}; bold: spanning tree)",
            fontsize=9,
        )
        ax.set_aspect("equal")
        ax.axis("off")
        ax.margins(0.15)
        path = outdir / f"epoch-{n}.png"
        fig.tight_layout()
        fig.savefig(path, dpi=90)
        plt.close(fig)
        paths.append(path)
    return paths


def draw_timeline(result, path):
    """One bar per component and epoch, coloured by gait, labelled with its messages."""
    fig, ax = plt.subplots(figsize=(8, 3.2))
    rows = {}
    for epoch in result.epochs:
        for comp in epoch["components"]:
            key = (
                " ".join(comp["modules"])
                if len(comp["modules"]) <= 6
                else (f"{comp['modules'][0]}…{comp['modules'][-1]} ({len(comp['modules'])})")
            )
            y = rows.setdefault(key, len(rows))
            width = epoch["end"] - epoch["start"]
            ax.barh(
                y,
                width,
                left=epoch["start"],
                color=GAIT_COLOURS.get(comp["gait"], "#d62728"),
                edgecolor="black",
                height=0.6,
            )
            label = f"{comp['gait'] or 'no agreement'} · {comp['messages']} msgs"
            ax.text(epoch["start"] + width / 2, y, label, ha="center", va="center", fontsize=7)
            if comp["converged_at"] is not None:
                ax.plot([comp["converged_at"]] * 2, [y - 0.3, y + 0.3], "k:", lw=1)
    ax.set_yticks(list(rows.values()), list(rows.keys()), fontsize=7)
    ax.set_xlabel("simulated time (s); dotted: converged")
    ax.set_title(f"{result.loaded.model.name}: epochs", fontsize=9)
    ax.invert_yaxis()
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return Path(path)


def draw_paths(result, path):
    """Top view of every component's centre-of-mass path, epoch by epoch (physics runs)."""
    fig, ax = plt.subplots(figsize=(7, 4.5))
    colours = plt.get_cmap("tab10")
    k = 0
    for epoch in result.epochs:
        for comp in epoch["components"]:
            pts = comp.get("path") or []
            if len(pts) < 2:
                continue
            xs = [p[1] for p in pts]
            ys = [p[2] for p in pts]
            colour = colours(k % 10)
            k += 1
            mods = comp["modules"]
            who = " ".join(mods) if len(mods) <= 4 else f"{mods[0]}…{mods[-1]} ({len(mods)})"
            speed = comp.get("speed_cm_per_min")
            label = f"{epoch['start']:g}–{epoch['end']:g} s, {who}: {comp['gait'] or '-'}"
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
    ax.set_title(f"{result.loaded.model.name}: centre-of-mass paths (dot: epoch start)", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return Path(path)

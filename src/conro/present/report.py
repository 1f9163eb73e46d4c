"""`--report FILE.html`: one self-contained page about a run, with a replay.

Everything the page shows is computed here from the result file's dict and the trace's
records (as `--trace` writes them) and embedded as JSON; a small dependency-free script
(assets/report.js) draws it as SVG.  No network is needed to open the page: the script,
the style and the video (as a data: URL) are inside it.

The replay's data, per epoch: its robot laid out as in the epoch pictures (layout.py);
per module: what it does over time (a behaviour from the moment it starts, nothing while
its component agrees again after a change, failed, gone); and the frames sent, each from
a module to the one at the other end of its link.
"""

import base64
import html
import json
import os
from collections.abc import Iterable, Sequence
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .colours import (
    BEHAVIOUR_COLOURS,
    FAILED,
    GAIT_COLOURS,
    NO_AGREEMENT,
    NO_BEHAVIOUR,
    PIECES,
)
from .layout import Piece, parse_link
from .names import module_list, natural
from .scene import scene
from .words import expectation, plans

if TYPE_CHECKING:
    from ..scenario import Result

Record = dict[str, Any]  # one trace record, as --trace writes it

MAX_MESSAGES = 20000  # frames drawn in the replay; past that the page says how many more


def _pieces(epoch: dict[str, Any]) -> tuple[list[dict[str, Any]], list[str]]:
    sc = scene(epoch)
    out = []
    for piece, text in zip(sc.pieces, sc.captions, strict=True):
        cells = []
        for cell, (x, y) in piece.pos.items():
            hidden = piece.hidden.get(cell)
            cells.append(
                {
                    "id": hidden[0] if hidden else cell,
                    "x": round(x, 4),
                    "y": round(y, 4),
                    "h": round(piece.heading[cell], 2),
                    "more": len(hidden) if hidden else 0,
                }
            )
        links = [[_id(piece, a), _id(piece, b)] for a, b, _kind in piece.links]
        out.append({"cells": cells, "links": links, "caption": text, "ring": piece.ring})
    return out, natural(sc.failed)


def _id(piece: Piece, cell: str) -> str:
    hidden = piece.hidden.get(cell)
    return hidden[0] if hidden else cell


def _states(
    data: dict[str, Any], trace: Iterable[Record], behaviours: Sequence[str]
) -> dict[str, list[list[Any]]]:
    """{module: [[t, what], ...]}: what a module does from t on (a behaviour's name, null
    while it agrees, "failed", "gone")."""
    states: dict[str, list[list[Any]]] = {}
    for r in trace:
        m, ev = r["m"], r["ev"]
        if ev == "boot":
            states.setdefault(m, []).append([r["t"], None])
        elif ev == "behaviour":
            index, _phase, wait = r["arg"]
            states.setdefault(m, []).append([round(r["t"] + wait, 6), behaviours[index]])
        elif m == "" and ev in ("fail", "remove"):
            what = "failed" if ev == "fail" else "gone"
            states.setdefault(r["arg"], []).append([r["t"], what])
    # after a change, the modules of a component that changed agree again: nothing shown
    # until each starts its new behaviour
    before: dict[str, tuple[str, ...]] = {}
    for epoch in data["epochs"]:
        comp_of = {m: tuple(c["modules"]) for c in epoch["components"] for m in c["modules"]}
        for m, comp in comp_of.items():
            if m in before and before[m] != comp:
                states.setdefault(m, []).append([epoch["start"], None])
        before = comp_of
    for m in states:
        states[m].sort(key=lambda s: s[0])  # stable: a later record at one instant wins
    return states


def _messages(data: dict[str, Any], trace: Iterable[Record]) -> tuple[list[list[Any]], int]:
    """[[t, from, to], ...] of every frame sent, at most MAX_MESSAGES; and how many more."""
    ends: list[tuple[float, dict[tuple[str, str], str]]] = []
    for epoch in data["epochs"]:
        peer = {}
        for link in epoch["links"]:
            male, c, female = parse_link(link)
            peer[(male, c)] = female
            peer[(female, "b")] = male
        ends.append((epoch["end"], peer))
    out: list[list[Any]] = []
    more, k = 0, 0
    for r in trace:
        if r["ev"] != "frame_sent":
            continue
        while k < len(ends) - 1 and r["t"] >= ends[k][0]:
            k += 1
        other = ends[k][1].get((r["m"], r["c"]))
        if other is None:
            continue
        if len(out) < MAX_MESSAGES:
            out.append([round(r["t"], 6), r["m"], other])
        else:
            more += 1
    return out, more


def _summary(data: dict[str, Any]) -> list[dict[str, Any]]:
    rows = []
    for n, epoch in enumerate(data["epochs"], start=1):
        for comp in epoch["components"]:
            row: dict[str, Any] = {
                "epoch": n,
                "span": f"{epoch['start']:g}–{epoch['end']:g}",
                "modules": module_list(comp["modules"]),
                "task": comp["task"] or "–",
                "gait": comp["gait"] or "no agreement",
                "converged": "–" if comp["converged_at"] is None else f"{comp['converged_at']:.3f}",
                "messages": comp["messages"],
            }
            if "speed_cm_per_min" in comp:
                moved, speed = comp["displacement_m"], comp["speed_cm_per_min"]
                row["moved"] = "–" if moved is None else f"{moved:.3f}"
                row["speed"] = "–" if speed is None else f"{speed:.1f}"
            rows.append(row)
    return rows


def build(
    data: dict[str, Any],
    trace: Iterable[Record],
    behaviours: Sequence[str],
    source: str = "",
    video: str | os.PathLike[str] | None = None,
) -> dict[str, Any]:
    """The page's JSON: data is the result file's dict, trace the trace's records (dicts),
    behaviours the behaviour names by index (the rule table's), video a file or None."""
    trace = list(trace)
    epochs = []
    for epoch in data["epochs"]:
        pieces, failed = _pieces(epoch)
        epochs.append(
            {
                "start": epoch["start"],
                "end": epoch["end"],
                "pieces": pieces,
                "failed": failed,
                "components": [
                    {
                        "modules": comp["modules"],
                        "gait": comp["gait"],
                        "task": comp["task"],
                        "path": comp.get("path"),
                        "speed": comp.get("speed_cm_per_min"),
                    }
                    for comp in epoch["components"]
                ],
            }
        )
    messages, more = _messages(data, trace)
    page: dict[str, Any] = {
        "scenario": data["scenario"],
        "seed": data["seed"],
        "until": data["until"],
        "physics": "physics" in data,
        "source": source,
        "epochs": epochs,
        "summary": _summary(data),
        "states": _states(data, trace, behaviours),
        "messages": messages,
        "more_messages": more,
        "by_kind": data["messages"]["by_kind"],
        "total": data["messages"]["total"],
        "checks": [{"ok": c["ok"], "text": expectation(c)} for c in data["expect"]],
        "plans": plans(trace),
        "colours": {
            "behaviour": BEHAVIOUR_COLOURS,
            "gait": GAIT_COLOURS,
            "none": NO_BEHAVIOUR,
            "no_agreement": NO_AGREEMENT,
            "failed": FAILED,
            "pieces": list(PIECES),
        },
        "video": None,
    }
    if video is not None:
        video = Path(video)
        kind = "image/gif" if video.suffix.lower() == ".gif" else "video/mp4"
        page["video"] = {
            "kind": kind,
            "src": f"data:{kind};base64," + base64.b64encode(video.read_bytes()).decode(),
        }
    return page


def _asset(name: str) -> str:
    return resources.files("conro.present").joinpath("assets", name).read_text("utf-8")


def render(page: dict[str, Any]) -> str:
    """The HTML text of a page built by build()."""
    blob = json.dumps(page, separators=(",", ":")).replace("</", "<\\/")
    return (
        _asset("report.html")
        .replace("{{title}}", html.escape(f"conro: {page['scenario']}"))
        .replace("{{style}}", _asset("report.css"))
        .replace("{{data}}", blob)
        .replace("{{script}}", _asset("report.js"))
    )


def report(result: "Result", video: str | os.PathLike[str] | None = None) -> str:
    """The HTML of a run's report, from a scenario Result (run with trace=True for the
    messages; without, the replay has no messages)."""
    loaded = result.loaded
    if loaded.where != "<scenario>" and Path(loaded.where).exists():
        source = Path(loaded.where).read_text(encoding="utf-8")
    else:  # given as text or a dict: the scenario as it was read
        import yaml

        source = yaml.safe_dump(loaded.model.model_dump(exclude_defaults=True), sort_keys=False)
    names = [b[0] for b in loaded.rules.behaviours]
    page = build(result.to_dict(), result.world.obs.dicts(), names, source, video)
    return render(page)

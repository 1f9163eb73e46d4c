"""What one epoch of the result file shows: its robot laid out, each module's behaviour, the
failed modules, and a caption for each piece.  The epoch pictures and the report use it."""

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any, cast

from .layout import Piece, layout, parse_link
from .names import natural

MOTION = {"hold": False}  # gaits that do not move the robot (no "forward" arrow)


@dataclass
class Scene:
    pieces: list[Piece]  # placed
    behaviour: dict[str, str | None]  # module -> behaviour name, or None
    gait: dict[
        str, str | None
    ]  # module -> its component's gait (None: no agreement; failed: absent)
    failed: set[str]  # modules in the links that belong to no component (dead in place)
    captions: list[str]  # one per piece


def modules_of(epoch: dict[str, Any]) -> list[str]:
    names = {m for comp in epoch["components"] for m in comp["modules"]}
    for link in epoch.get("links", ()):
        male, _c, female = parse_link(link)
        names |= {male, female}
    return natural(names)


def caption(
    agreed: Iterable[tuple[str | None, str | None]], failed: int = 0, ring: bool = False
) -> str:
    """A piece's caption from its components' (task, gait): 'caterpillar →' (it moves to
    the right, where its front connectors face), 'reconfigure', 'no agreement'.  A ring
    rolls, but has no one forward."""
    words: list[str] = []
    moving = False
    for task, gait in agreed:
        if gait is None:
            word = "no agreement"
        elif task == "move":
            word = gait
            moving = moving or MOTION.get(gait, True)
        else:  # a component that agreed has its task
            word = cast(str, task)
        if word not in words:
            words.append(word)
    text = " + ".join(words) if words else "failed"
    if moving and not ring:
        text += " →"
    if failed:
        text += f" ({failed} failed)"
    return text


def label_width(text: str, points: float, unit: float) -> float:
    """Grid units that `text` needs at `points` (a generous estimate), `unit` pt per unit."""
    return len(text) * 0.62 * points / unit + 0.3


def scene(epoch: dict[str, Any], unit: float = 42.0, points: float = 8.0) -> Scene:
    behaviour: dict[str, str | None] = {}
    gait: dict[str, str | None] = {}
    agreed: dict[str, tuple[str | None, str | None]] = {}
    for comp in epoch["components"]:
        for m in comp["modules"]:
            behaviour[m] = comp["behaviors"].get(m)
            gait[m] = comp["gait"]
            agreed[m] = (comp["task"], comp["gait"])
    modules = modules_of(epoch)
    failed = {m for m in modules if m not in gait}

    def text(piece: Piece) -> str:
        pairs = [agreed[m] for m in piece.modules if m in agreed]
        return caption(pairs, sum(m in failed for m in piece.modules), piece.ring)

    pieces = layout(
        modules,
        epoch.get("links", ()),
        label_width=lambda p: label_width(text(p), points, unit),
    )
    return Scene(pieces, behaviour, gait, failed, [text(p) for p in pieces])

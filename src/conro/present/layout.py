"""Where to draw each module: the CONRO geometry seen from above, one grid unit per module.

A module's front connector (f) continues its axis and l and r leave it at right angles,
so a chain of axial links is a straight line, a leg leaves the spine sideways and a
T-shape is a T.  A component with a loop in it is drawn as a ring (its links closing
the loop are bent round the circle, as a real loop bends its joints), with whatever hangs
from the ring pointing outwards.  Every component is turned so that its forward
direction (where the front connectors of its spine, or of its chain, face) points to the
right, and the components are packed in rows.  A long straight run of modules is
summarised: its middle becomes one "…" cell, so a 1,000-module snake stays readable.

Pure geometry: no drawing library.  The epoch pictures (plots.py) and the HTML replay
(report.py) both draw from it.
"""

import math
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import cast

from ..model.graph import components, spanning_tree
from .names import natural, natural_key

_TURN = {"f": 0, "l": 90, "r": -90}  # a male connector's direction, from the heading
KEEP = 6  # modules kept at each end of a summarised run
LONG_RUN = 2 * KEEP + 3  # straight runs longer than this are summarised

Point = tuple[float, float]
LetterLink = tuple[str, str, str]  # (male module, male connector letter, female module)
Edge = tuple[str, str, str]  # (my connector, other cell, other's connector)
Adjacency = dict[str, list[Edge]]  # cell -> its edges
Parent = dict[str, tuple[str, str, str] | None]  # cell -> (parent, parent's c, my c)
Box = tuple[float, float, float, float]


def parse_link(text: str) -> LetterLink:
    """'m1.f-m2.b' -> ('m1', 'f', 'm2'): male module, male connector, female module."""
    a, b = text.split("-")
    (ma, ca), (mb, cb) = a.split("."), b.split(".")
    return (ma, ca, mb) if cb == "b" else (mb, cb, ma)


@dataclass
class Piece:
    """One component as drawn: cells (module name or a summary's key) with poses."""

    modules: list[str]  # the component's module names, in natural order
    pos: dict[str, Point] = field(default_factory=dict)  # cell -> (x, y)
    heading: dict[str, float] = field(default_factory=dict)  # cell -> degrees (0: right)
    # (cell, cell, kind): axial, lateral, ring
    links: list[tuple[str, str, str]] = field(default_factory=list)
    hidden: dict[str, list[str]] = field(default_factory=dict)  # summary cell -> its modules
    ring: bool = False
    forward: float | None = None  # degrees, or None where there is no one forward
    box: Box = (0.0, 0.0, 0.0, 0.0)  # x0, y0, x1, y1 of the cells' centres

    def shift(self, dx: float, dy: float) -> None:
        self.pos = {k: (x + dx, y + dy) for k, (x, y) in self.pos.items()}
        x0, y0, x1, y1 = self.box
        self.box = (x0 + dx, y0 + dy, x1 + dx, y1 + dy)


def _unit(deg: float) -> Point:
    r = math.radians(deg)
    return math.cos(r), math.sin(r)


def _adjacency(modules: Iterable[str], links: Iterable[LetterLink]) -> Adjacency:
    at: Adjacency = {m: [] for m in modules}  # module -> [(my c, other, other's c)]
    for male, c, female in links:
        if male in at and female in at:
            at[male].append((c, female, "b"))
            at[female].append(("b", male, c))
    for m in at:
        at[m].sort(key=lambda e: ("bflr".index(e[0]), natural_key(e[1])))
    return at


def _components(modules: Iterable[str], at: Adjacency) -> list[list[str]]:
    def neighbours(m: str) -> Iterator[str]:
        return (other for _c, other, _oc in at[m])

    return [natural(comp) for comp in components(natural(modules), neighbours)]


def _root(comp: Sequence[str], at: Adjacency) -> str:
    """A module whose back connector is free (the head of a chain), else the first."""
    for m in comp:
        if all(c != "b" for c, _o, _oc in at[m]):
            return m
    return comp[0]


def _tree(
    comp: Sequence[str], at: Adjacency, root: str
) -> tuple[Parent, list[str], list[tuple[str, str, str, str]]]:
    """Breadth-first spanning tree from root: ({module: (parent, parent's connector, my
    connector)}, the modules in order, the links outside the tree (module, c, other, oc))."""
    order, via = spanning_tree(root, lambda m: (((c, oc), other) for c, other, oc in at[m]))
    parent: Parent = {m: None if v is None else (v[0], *v[1]) for m, v in via.items()}
    used = {frozenset(((e[0], e[1]), (m, e[2]))) for m, e in parent.items() if e is not None}
    closing: list[tuple[str, str, str, str]] = []
    seen = set(used)
    for m in order:
        for c, other, oc in at[m]:
            key = frozenset(((m, c), (other, oc)))
            if key not in seen:
                seen.add(key)
                closing.append((m, c, other, oc))
    return parent, order, closing


def _place_child(x: float, y: float, h: float, c: str, oc: str) -> tuple[float, float, float]:
    """Pose of a module linked to connector c of a module at (x, y) facing h."""
    if c == "b":  # the other holds us by its connector oc: it sits behind us
        dx, dy = _unit(h + 180)
        return x + dx, y + dy, (h - _TURN[oc]) % 360
    hh = (h + _TURN[c]) % 360
    dx, dy = _unit(hh)
    return x + dx, y + dy, hh


def _grid(
    piece: Piece,
    order: Iterable[str],
    parent: Parent,
    root: str,
    start: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> None:
    piece.pos[root] = start[:2]
    piece.heading[root] = start[2]
    for m in order:
        if m == root or m in piece.pos:
            continue
        # m hangs from connector pc of p by its own connector c (only the root has no parent)
        p, pc, c = cast(tuple[str, str, str], parent[m])
        x, y = piece.pos[p]
        nx, ny, nh = _place_child(x, y, piece.heading[p], pc, c)
        piece.pos[m] = (nx, ny)
        piece.heading[m] = nh


def _cycle(parent: Parent, a: str, b: str) -> list[str]:
    """Modules on the tree path from a to b (the loop the link a-b closes), in order."""

    def up(m: str) -> list[str]:
        path = [m]
        while (above := parent[m]) is not None:
            m = above[0]
            path.append(m)
        return path

    pa, pb = up(a), up(b)
    common = next(m for m in pa if m in set(pb))
    return pa[: pa.index(common) + 1] + pb[: pb.index(common)][::-1]


def _ring(piece: Piece, comp: Sequence[str], at: Adjacency, cycle: list[str]) -> list[str]:
    """The loop's modules on a circle, in the direction their links run (b to male)."""
    on = set(cycle)
    # order the cycle so that each module's back connector faces its predecessor
    succ: dict[str, tuple[str, str]] = {}
    for m in cycle:
        for c, other, _oc in at[m]:
            if c != "b" and other in on:
                succ[m] = (other, c)
    start = min(cycle, key=natural_key)
    ordered: list[str] = []
    m = start
    while m not in ordered:
        ordered.append(m)
        if m not in succ:
            break
        m = succ[m][0]
    if len(ordered) != len(cycle):  # not a directed loop (cannot happen): keep tree order
        ordered = cycle
    n = len(ordered)
    turns = sum(_TURN[succ[m][1]] for m in ordered if m in succ)
    sense = -1 if turns < 0 else 1  # a loop turning right runs clockwise
    radius = max(0.75, n / (2 * math.pi))
    radial: dict[str, float] = {}
    for k, m in enumerate(ordered):
        angle = 90 + sense * 360 * k / n  # the first module at the top, then round
        x, y = _unit(angle)
        piece.pos[m] = (radius * x, radius * y)
        c = succ[m][1] if m in succ else "f"
        # the connector to the next module points along the circle
        piece.heading[m] = (angle + sense * 90 - _TURN[c]) % 360
        radial[m] = angle
    # what hangs from the ring points outwards, each branch a straight continuation
    frontier: list[str] = []
    for m in ordered:
        branches = [(c, o, oc) for c, o, oc in at[m] if o not in on]
        for k, (_c, o, oc) in enumerate(branches):
            spread = (k - (len(branches) - 1) / 2) * 40
            direction = radial[m] + spread
            dx, dy = _unit(direction)
            x, y = piece.pos[m]
            piece.pos[o] = (x + dx, y + dy)
            # the branch's first module faces away from the ring if it hangs by its back
            piece.heading[o] = direction if oc == "b" else (direction + 180 - _TURN[oc]) % 360
            frontier.append(o)
    # the rest of each branch in CONRO geometry from its first module
    for first in frontier:
        stack = [first]
        while stack:
            m = stack.pop()
            for c, o, oc in at[m]:
                if o in piece.pos:
                    continue
                x, y = piece.pos[m]
                nx, ny, nh = _place_child(x, y, piece.heading[m], c, oc)
                piece.pos[o] = (nx, ny)
                piece.heading[o] = nh
                stack.append(o)
    return ordered


def _forward(comp: Sequence[str], at: Adjacency, heading: dict[str, float], root: str) -> float:
    """Where the component's front connectors face: its spine's, else its chain's."""
    spine = [m for m in comp if {"l", "r"} <= {c for c, _o, _oc in at[m]}]
    return heading[spine[0] if spine else root]


def _rotate(piece: Piece, deg: float) -> None:
    r = math.radians(deg)
    cos, sin = round(math.cos(r), 12), round(math.sin(r), 12)
    piece.pos = {k: (x * cos - y * sin, x * sin + y * cos) for k, (x, y) in piece.pos.items()}
    piece.heading = {k: (h + deg) % 360 for k, h in piece.heading.items()}


def _runs(comp: Sequence[str], at: Adjacency) -> list[list[str]]:
    """Maximal straight runs (each inner module linked by b and f only), long ones only."""
    straight = {m for m in comp if sorted(c for c, _o, _oc in at[m]) == ["b", "f"]}
    nxt: dict[str, str] = {}
    for m in comp:
        for c, o, oc in at[m]:
            if c == "f" and oc == "b":
                nxt[m] = o
    prev = {o: m for m, o in nxt.items()}
    runs = []
    for m in comp:
        if m in straight and prev.get(m) not in straight:
            run = [m]
            while nxt.get(run[-1]) in straight and nxt[run[-1]] not in run:
                run.append(nxt[run[-1]])
            if len(run) > LONG_RUN:
                runs.append(run)
    return runs


def _summarise(comp: list[str], at: Adjacency) -> tuple[list[str], dict[str, list[str]]]:
    """Replace the middle of every long straight run by one summary cell."""
    hidden: dict[str, list[str]] = {}
    for run in _runs(comp, at):
        middle = run[KEEP:-KEEP]
        key = f"…{len(middle)}…{middle[0]}"
        hidden[key] = middle
        first, last = middle[0], middle[-1]
        before = next(o for c, o, _ in at[first] if c == "b")
        after = next(o for c, o, _ in at[last] if c == "f")
        gone = set(middle)
        for m in gone:
            del at[m]
        at[before] = [e if e[1] != first else ("f", key, "b") for e in at[before]]
        at[after] = [e if e[1] != last else ("b", key, "f") for e in at[after]]
        at[key] = [("b", before, "f"), ("f", after, "b")]
        comp = [m for m in comp if m not in gone] + [key]
    return comp, hidden


def _piece(comp: list[str], at: Adjacency) -> Piece:
    cells, hidden = _summarise(comp, at)
    piece = Piece(modules=comp, hidden=hidden)
    root = _root(cells, at)
    parent, order, closing = _tree(cells, at, root)
    done: set[frozenset[str]] = set()
    if closing:
        m, c, other, oc = closing[0]
        cycle = _ring(piece, cells, at, _cycle(parent, m, other))
        piece.ring = True
        for k, m in enumerate(cycle):
            nxt = cycle[(k + 1) % len(cycle)]
            piece.links.append((m, nxt, "ring"))
            done.add(frozenset((m, nxt)))
    else:
        _grid(piece, order, parent, root)
        piece.forward = 0.0
        turn = -_forward(cells, at, piece.heading, root)
        _rotate(piece, turn)
    for m in cells:
        for c, o, _oc in at[m]:
            if c == "b":
                continue
            if frozenset((m, o)) not in done:
                done.add(frozenset((m, o)))
                piece.links.append((m, o, "axial" if c == "f" else "lateral"))
    xs = [x for x, _ in piece.pos.values()]
    ys = [y for _, y in piece.pos.values()]
    piece.box = (min(xs), min(ys), max(xs), max(ys))
    return piece


def layout(
    modules: Sequence[str],
    links: Iterable[str | tuple[str, int | str, str]],
    aspect: float = 1.6,
    gap: tuple[float, float] = (1.2, 0.5),
    label_height: float = 0.9,
    label_width: Callable[[Piece], float] | None = None,
) -> list[Piece]:
    """The pieces of a robot (modules; links as text or (male, c, female)), each placed.

    Pieces are packed left to right in rows about `aspect` times wider than tall, in the
    natural order of their first modules, `gap` grid units apart (across, down), with `label_height`
    units left free above each for its caption; label_width(piece) gives the width its
    caption needs (in grid units), so that captions never run into each other.
    """
    parsed = [parse_link(x) if isinstance(x, str) else _letters(x) for x in links]
    at = _adjacency(modules, parsed)
    pieces = [_piece(comp, at) for comp in _components(modules, at)]
    if not pieces:
        return []
    widths = []
    for p in pieces:
        x0, _y0, x1, _y1 = p.box
        need = label_width(p) if label_width else 0.0
        widths.append(max(x1 - x0 + 1.0, need))
    heights = [p.box[3] - p.box[1] + 1.0 + label_height for p in pieces]
    # the row width whose packing comes nearest to the aspect ratio asked for
    candidates = {max(widths)}
    for k in range(len(widths)):
        candidates.add(sum(widths[: k + 1]) + gap[0] * k)
    best = min(
        sorted(candidates),
        key=lambda w: abs(math.log(_ratio(_pack(widths, heights, w, gap)) / aspect)),
    )
    for p, (x, y), w in zip(pieces, _pack(widths, heights, best, gap)[0], widths, strict=True):
        x0, _y0, x1, y1 = p.box
        # the piece's top cell sits label_height below the top of its slot
        p.shift(x + (w - (x1 - x0 + 1.0)) / 2 + 0.5 - x0, y - label_height - 0.5 - y1)
    return pieces


def _pack(
    widths: Sequence[float], heights: Sequence[float], row_width: float, gap: tuple[float, float]
) -> tuple[list[Point], Point]:
    """Top-left corners of slots filled left to right in rows; and (width, height) in all."""
    corners: list[Point] = []
    x, y, row_h, right = 0.0, 0.0, 0.0, 0.0
    for w, h in zip(widths, heights, strict=True):
        if x > 0 and x + w > row_width + 1e-9:
            x, y, row_h = 0.0, y - row_h - gap[1], 0.0
        corners.append((x, y))
        right = max(right, x + w)
        x += w + gap[0]
        row_h = max(row_h, h)
    return corners, (right, -y + row_h)


def _ratio(packed: tuple[list[Point], Point]) -> float:
    width, height = packed[1]
    return width / height


def _letters(link: tuple[str, int | str, str]) -> LetterLink:
    male, c, female = link
    return (male, "blrf"[c] if isinstance(c, int) else c, female)

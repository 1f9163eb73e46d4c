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
from dataclasses import dataclass, field

from ..model.graph import components, spanning_tree
from .names import natural, natural_key

_TURN = {"f": 0, "l": 90, "r": -90}  # a male connector's direction, from the heading
KEEP = 6  # modules kept at each end of a summarised run
LONG_RUN = 2 * KEEP + 3  # straight runs longer than this are summarised


def parse_link(text):
    """'m1.f-m2.b' -> ('m1', 'f', 'm2'): male module, male connector, female module."""
    a, b = text.split("-")
    (ma, ca), (mb, cb) = a.split("."), b.split(".")
    return (ma, ca, mb) if cb == "b" else (mb, cb, ma)


@dataclass
class Piece:
    """One component as drawn: cells (module name or a summary's key) with poses."""

    modules: list  # the component's module names, in natural order
    pos: dict = field(default_factory=dict)  # cell -> (x, y)
    heading: dict = field(default_factory=dict)  # cell -> degrees (0: facing right)
    links: list = field(default_factory=list)  # (cell, cell, kind): axial, lateral, ring
    hidden: dict = field(default_factory=dict)  # summary cell -> the module names in it
    ring: bool = False
    forward: float | None = None  # degrees, or None where there is no one forward
    box: tuple = (0.0, 0.0, 0.0, 0.0)  # x0, y0, x1, y1 of the cells' centres

    def shift(self, dx, dy):
        self.pos = {k: (x + dx, y + dy) for k, (x, y) in self.pos.items()}
        x0, y0, x1, y1 = self.box
        self.box = (x0 + dx, y0 + dy, x1 + dx, y1 + dy)


def _unit(deg):
    r = math.radians(deg)
    return math.cos(r), math.sin(r)


def _adjacency(modules, links):
    at = {m: [] for m in modules}  # module -> [(my connector, other, other's connector)]
    for male, c, female in links:
        if male in at and female in at:
            at[male].append((c, female, "b"))
            at[female].append(("b", male, c))
    for m in at:
        at[m].sort(key=lambda e: ("bflr".index(e[0]), natural_key(e[1])))
    return at


def _components(modules, at):
    def neighbours(m):
        return (other for _c, other, _oc in at[m])

    return [natural(comp) for comp in components(natural(modules), neighbours)]


def _root(comp, at):
    """A module whose back connector is free (the head of a chain), else the first."""
    for m in comp:
        if all(c != "b" for c, _o, _oc in at[m]):
            return m
    return comp[0]


def _tree(comp, at, root):
    """Breadth-first spanning tree from root: ({module: (parent, parent's connector, my
    connector)}, the modules in order, the links outside the tree (module, c, other, oc))."""
    order, via = spanning_tree(root, lambda m: (((c, oc), other) for c, other, oc in at[m]))
    parent = {m: None if v is None else (v[0], *v[1]) for m, v in via.items()}
    used = {frozenset(((e[0], e[1]), (m, e[2]))) for m, e in parent.items() if e is not None}
    closing, seen = [], set(used)
    for m in order:
        for c, other, oc in at[m]:
            key = frozenset(((m, c), (other, oc)))
            if key not in seen:
                seen.add(key)
                closing.append((m, c, other, oc))
    return parent, order, closing


def _place_child(x, y, h, c, oc):
    """Pose of a module linked to connector c of a module at (x, y) facing h."""
    if c == "b":  # the other holds us by its connector oc: it sits behind us
        dx, dy = _unit(h + 180)
        return x + dx, y + dy, (h - _TURN[oc]) % 360
    hh = (h + _TURN[c]) % 360
    dx, dy = _unit(hh)
    return x + dx, y + dy, hh


def _grid(piece, order, parent, root, start=(0.0, 0.0, 0.0)):
    piece.pos[root] = start[:2]
    piece.heading[root] = start[2]
    for m in order:
        if m == root or m in piece.pos:
            continue
        p, pc, c = parent[m]  # m hangs from connector pc of p by its own connector c
        x, y = piece.pos[p]
        nx, ny, nh = _place_child(x, y, piece.heading[p], pc, c)
        piece.pos[m] = (nx, ny)
        piece.heading[m] = nh


def _cycle(parent, a, b):
    """Modules on the tree path from a to b (the loop the link a-b closes), in order."""

    def up(m):
        path = [m]
        while parent[m] is not None:
            m = parent[m][0]
            path.append(m)
        return path

    pa, pb = up(a), up(b)
    common = next(m for m in pa if m in set(pb))
    return pa[: pa.index(common) + 1] + pb[: pb.index(common)][::-1]


def _ring(piece, comp, at, cycle):
    """The loop's modules on a circle, in the direction their links run (b to male)."""
    on = set(cycle)
    # order the cycle so that each module's back connector faces its predecessor
    succ = {}
    for m in cycle:
        for c, other, _oc in at[m]:
            if c != "b" and other in on:
                succ[m] = (other, c)
    start = min(cycle, key=natural_key)
    ordered, m = [], start
    while m not in ordered:
        ordered.append(m)
        m = succ[m][0] if m in succ else None
        if m is None:
            break
    if len(ordered) != len(cycle):  # not a directed loop (cannot happen): keep tree order
        ordered = cycle
    n = len(ordered)
    turns = sum(_TURN[succ[m][1]] for m in ordered if m in succ)
    sense = -1 if turns < 0 else 1  # a loop turning right runs clockwise
    radius = max(0.75, n / (2 * math.pi))
    radial = {}
    for k, m in enumerate(ordered):
        angle = 90 + sense * 360 * k / n  # the first module at the top, then round
        x, y = _unit(angle)
        piece.pos[m] = (radius * x, radius * y)
        c = succ[m][1] if m in succ else "f"
        # the connector to the next module points along the circle
        piece.heading[m] = (angle + sense * 90 - _TURN[c]) % 360
        radial[m] = angle
    # what hangs from the ring points outwards, each branch a straight continuation
    frontier = []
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


def _forward(comp, at, heading, root):
    """Where the component's front connectors face: its spine's, else its chain's."""
    spine = [m for m in comp if {"l", "r"} <= {c for c, _o, _oc in at[m]}]
    return heading[spine[0] if spine else root]


def _rotate(piece, deg):
    r = math.radians(deg)
    cos, sin = round(math.cos(r), 12), round(math.sin(r), 12)
    piece.pos = {k: (x * cos - y * sin, x * sin + y * cos) for k, (x, y) in piece.pos.items()}
    piece.heading = {k: (h + deg) % 360 for k, h in piece.heading.items()}


def _runs(comp, at):
    """Maximal straight runs (each inner module linked by b and f only), long ones only."""
    straight = {m for m in comp if sorted(c for c, _o, _oc in at[m]) == ["b", "f"]}
    nxt = {}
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


def _summarise(comp, at):
    """Replace the middle of every long straight run by one summary cell."""
    hidden = {}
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


def _piece(comp, at):
    cells, hidden = _summarise(comp, at)
    piece = Piece(modules=comp, hidden=hidden)
    root = _root(cells, at)
    parent, order, closing = _tree(cells, at, root)
    done = set()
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


def layout(modules, links, aspect=1.6, gap=(1.2, 0.5), label_height=0.9, label_width=None):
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


def _pack(widths, heights, row_width, gap):
    """Top-left corners of slots filled left to right in rows; and (width, height) in all."""
    corners, x, y, row_h, right = [], 0.0, 0.0, 0.0, 0.0
    for w, h in zip(widths, heights, strict=True):
        if x > 0 and x + w > row_width + 1e-9:
            x, y, row_h = 0.0, y - row_h - gap[1], 0.0
        corners.append((x, y))
        right = max(right, x + w)
        x += w + gap[0]
        row_h = max(row_h, h)
    return corners, (right, -y + row_h)


def _ratio(packed):
    width, height = packed[1]
    return width / height


def _letters(link):
    male, c, female = link
    return (male, "blrf"[c] if isinstance(c, int) else c, female)

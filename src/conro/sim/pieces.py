"""The simulator's pieces: which modules hang together, and where each piece is anchored.

A piece is a connected set of modules with one anchor: a member whose back-half world
pose is fixed while the piece holds together; every other member's pose follows by
forward kinematics (kinematic.py) from the anchor over the links.  Pieces merge when a
link is made (the smaller one is absorbed, so that building a robot of n links costs
O(n log n)) and split when one is cut; a split keeps every module's world pose, each
part anchored at a module whose pose it keeps.  A loop's link cut leaves one piece, laid
out again over its remaining links: where the joints did not close the loop exactly, the
modules past the cut move by the closure error (a real loop would spring open by it).

A piece keeps its members and the number of its links, not the links: those are the
world's peer table's (`links`), so that geometry costs a few bytes per module.  Links are
(male module, male connector, female module) by module number, in module then connector
order (forward kinematics lays pieces out breadth first in that order).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from typing import TYPE_CHECKING, Any

from ..model.graph import spanning_tree

if TYPE_CHECKING:
    from ..kinematics.frames import Transform

Link = tuple[int, int, int]  # (male module, male connector, female module): numbers


class Piece:
    __slots__ = ("members", "nlinks", "anchor", "pose", "poses", "checked")

    def __init__(self, anchor: int, pose: Transform | None) -> None:
        self.members = [anchor]
        self.nlinks = 0
        self.anchor = anchor
        self.pose = pose  # the anchor's back frame; None: not placed yet (laid out flat)
        # kinematics.fk.Poses keyed by module number (fk takes any keys; its types say
        # names), while nothing has changed
        self.poses: Any = None
        self.checked = True  # are its joint motions checked for collisions (settle())

    def settle(self, limit: int) -> None:
        """After its members or links changed: checked if it is small and has no loop."""
        self.checked = len(self.members) <= limit and self.nlinks < len(self.members)
        self.poses = None


def links(members: Iterable[int], peer: Sequence[int]) -> list[Link]:
    """The links whose male end is one of `members` (all of a piece's, each once)."""
    out: list[Link] = []
    for m in sorted(members):
        for c in (1, 2, 3):
            q = peer[m * 4 + c]
            if q >= 0:
                out.append((m, c, q >> 2))
    return out


def adjacency(links: Iterable[Link]) -> dict[int, list[Link]]:
    """{module: its links}, in the order forward kinematics tries them."""
    adj: dict[int, list[Link]] = {}
    for link in links:
        adj.setdefault(link[0], []).append(link)
        adj.setdefault(link[2], []).append(link)
    return adj


def reach(start: int, adj: dict[int, list[Link]]) -> set[int]:
    """The modules joined to `start` over the links of `adj`."""
    seen = {start}
    stack = [start]
    while stack:
        here = stack.pop()
        for a, _, b in adj.get(here, ()):
            other = b if a == here else a
            if other not in seen:
                seen.add(other)
                stack.append(other)
    return seen


def tree_path(anchor: int, links: Iterable[Link], target: int) -> list[Link]:
    """The links from `anchor` to `target` on the spanning tree that forward kinematics
    uses over `links` (model.graph.spanning_tree over the same adjacency)."""
    adj = adjacency(links)

    def edges(here: int) -> Iterator[tuple[Link, int]]:
        return ((x, x[2] if x[0] == here else x[0]) for x in adj.get(here, ()))

    _, via = spanning_tree(anchor, edges)
    path: list[Link] = []
    up: tuple[int, Link] | None
    while (up := via[target]) is not None:
        target, link = up
        path.append(link)
    return path[::-1]


__all__ = ["Link", "Piece", "adjacency", "links", "reach", "tree_path"]

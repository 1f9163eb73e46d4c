"""The simulator's pieces: which modules hang together, and where each piece is anchored.

A piece is a connected set of modules with its links and one anchor: a member whose
back-half world pose is fixed while the piece holds together; every other member's pose
follows by forward kinematics (kinematic.py) from the anchor over the links.  Pieces
merge when a link is made (the smaller one is absorbed, so that building a robot of n
links costs O(n log n)) and split when one is cut; a split keeps every module's world
pose, each part anchored at a module whose pose it keeps.

Links are (male module, male connector, female module) by module number, in the order
they were made (forward kinematics lays pieces out breadth first in that order).
"""

from collections.abc import Iterator
from typing import Any

from ..kinematics.frames import Transform
from ..model.graph import spanning_tree

Link = tuple[int, int, int]  # (male module, male connector, female module): numbers


class Piece:
    __slots__ = ("members", "links", "anchor", "pose", "poses", "checked")

    def __init__(self, anchor: int, pose: Transform | None) -> None:
        self.members: set[int] = {anchor}
        self.links: dict[Link, None] = {}  # an ordered set
        self.anchor = anchor
        self.pose = pose  # the anchor's back frame; None: not placed yet (laid out flat)
        # kinematics.fk.Poses keyed by module number (fk takes any keys; its types say
        # names), while nothing has changed
        self.poses: Any = None
        self.checked = True  # are its joint motions checked for collisions (settle())

    def settle(self, limit: int) -> None:
        """After its members or links changed: checked if it is small and has no loop."""
        self.checked = len(self.members) <= limit and len(self.links) < len(self.members)
        self.poses = None

    def adjacency(self, without: Link | None = None) -> dict[int, list[Link]]:
        """{module: its links}, in the order forward kinematics tries them."""
        adj: dict[int, list[Link]] = {}
        for link in self.links:
            if link == without:
                continue
            adj.setdefault(link[0], []).append(link)
            adj.setdefault(link[2], []).append(link)
        return adj

    def tree_path(self, target: int) -> list[Link]:
        """The links from the anchor to `target` on the spanning tree forward kinematics
        uses (model.graph.spanning_tree over the same adjacency)."""
        adj = self.adjacency()

        def edges(here: int) -> Iterator[tuple[Link, int]]:
            return ((x, x[2] if x[0] == here else x[0]) for x in adj.get(here, ()))

        _, via = spanning_tree(self.anchor, edges)
        path: list[Link] = []
        up: tuple[int, Link] | None
        while (up := via[target]) is not None:
            target, link = up
            path.append(link)
        return path[::-1]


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


__all__ = ["Link", "Piece", "reach"]

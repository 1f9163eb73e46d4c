"""A piece as a spanning tree: who hangs on whom, and which halves each joint turns.

With the anchor's back half held fixed, turning a module's joints moves its front half
and what hangs on its male connectors (when it was reached through its back connector,
or is the anchor), or else its back half and what hangs on its back connector, the other
way round.  That is all the inverse kinematics needs for an exact Jacobian.
"""

from collections.abc import Iterable, Iterator

from ..core.ports import B
from ..kinematics.fk import Link
from ..model.graph import loops, spanning_tree

Half = tuple[str, str]  # (module, "back" | "front")


class Tree:
    def __init__(self, links: Iterable[Link], anchor: str) -> None:
        adj: dict[str, list[Link]] = {}
        for link in links:
            a, _, b = link
            adj.setdefault(a, []).append(link)
            adj.setdefault(b, []).append(link)

        def edges(here: str) -> Iterator[tuple[Link, str]]:
            return ((x, x[2] if x[0] == here else x[0]) for x in sorted(adj.get(here, ()), key=str))

        self.anchor = anchor
        # via: module -> (parent, link) it was reached by
        self.order, self.via = spanning_tree(anchor, edges)
        self.loops = loops(self.order, edges, self.via)
        self.modules = set(self.order)
        below = {m: {m} for m in self.order}
        for m in reversed(self.order[1:]):
            parent = self.via[m]
            assert parent is not None  # only the anchor has none
            below[parent[0]] |= below[m]
        self.turned: dict[str, tuple[float, set[Half]]] = {}  # module -> (sign, halves moved)
        for m in self.order:
            via = self.via[m]
            entered_by_back = via is None or via[1][2] == m
            halves: set[Half] = set()
            for child in self.order:
                cv = self.via[child]
                if cv is None or cv[0] != m:
                    continue
                at_back = cv[1][2] == m  # the child hangs on m's back connector
                if at_back != entered_by_back:
                    halves |= {(x, h) for x in below[child] for h in ("back", "front")}
            if entered_by_back:
                self.turned[m] = (1.0, halves | {(m, "front")})
            else:
                self.turned[m] = (-1.0, halves | {(m, "back")})


def half_of(link_end_connector: int) -> str:
    return "back" if link_end_connector == B else "front"


__all__ = ["Tree", "half_of"]

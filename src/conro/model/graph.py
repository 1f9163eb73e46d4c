"""The walks over a graph that the configuration, the hosts, the observer, the planner
and the pictures share: connected components (given a neighbours function), and the
breadth-first spanning tree every layout of a piece is built on (given its edges).

Iterative (a snake of a million modules is a path of a million), and a node is marked
when it is first reached, so that each node is visited once.
"""

from collections.abc import Callable, Container, Hashable, Iterable, Iterator, Mapping
from typing import TypeVar

N = TypeVar("N", bound=Hashable)  # a node
E = TypeVar("E", bound=Hashable)  # an edge


def components(nodes: Iterable[N], neighbours: Callable[[N], Iterable[N]]) -> Iterator[list[N]]:
    """Yield the connected components of the graph on `nodes` (in their order: each
    component starts at its first node) as lists in the order the walk reached them;
    neighbours(n) iterates over n's neighbours (a caller leaves out the ones it skips)."""
    seen: set[N] = set()
    for start in nodes:
        if start in seen:
            continue
        seen.add(start)
        comp: list[N] = []
        stack = [start]
        while stack:
            n = stack.pop()
            comp.append(n)
            for other in neighbours(n):
                if other not in seen:
                    seen.add(other)
                    stack.append(other)
        yield comp


def component(start: N, neighbours: Callable[[N], Iterable[N]]) -> set[N]:
    """The nodes connected to `start` (itself included), as a set."""
    return set(next(components((start,), neighbours)))


def spanning_tree(
    root: N, edges: Callable[[N], Iterable[tuple[E, N]]], known: Container[N] = ()
) -> tuple[list[N], dict[N, tuple[N, E] | None]]:
    """Breadth-first spanning tree from `root`: (order, via), `order` the nodes as they were
    reached and `via[n]` the (parent, edge) n was reached by (None for the root);
    edges(n) iterates over n's (edge, other end), in the order they are to be tried.
    Nodes in `known` count as reached already (an edge to one closes a loop)."""
    via: dict[N, tuple[N, E] | None] = {root: None}
    order = [root]
    for here in order:  # the list grows as it is read: a queue
        for edge, other in edges(here):
            if other not in via and other not in known:
                via[other] = (here, edge)
                order.append(other)
    return order, via


def loops(
    order: Iterable[N],
    edges: Callable[[N], Iterable[tuple[E, N]]],
    via: Mapping[N, tuple[N, E] | None],
) -> list[E]:
    """The edges outside the spanning tree (order, via), each once, in the order the walk
    met them; an edge must be the same value seen from either end (a link, say)."""
    done = {v[1] for v in via.values() if v is not None}
    out: list[E] = []
    for here in order:
        for edge, _ in edges(here):
            if edge not in done:
                done.add(edge)
                out.append(edge)
    return out


__all__ = ["component", "components", "loops", "spanning_tree"]

"""The one walk over a graph that the configuration, the simulator, the observer, the
planner and the pictures share: connected components, given a neighbours function.

Iterative (a snake of a million modules is a path of a million), and it marks a node
when it is first reached, so that each node is pushed once.
"""


def components(nodes, neighbours):
    """Yield the connected components of the graph on `nodes` (in their order: each
    component starts at its first node) as lists in the order the walk reached them;
    neighbours(n) iterates over n's neighbours (a caller leaves out the ones it skips)."""
    seen = set()
    for start in nodes:
        if start in seen:
            continue
        seen.add(start)
        comp, stack = [], [start]
        while stack:
            n = stack.pop()
            comp.append(n)
            for other in neighbours(n):
                if other not in seen:
                    seen.add(other)
                    stack.append(other)
        yield comp


def component(start, neighbours):
    """The nodes connected to `start` (itself included), as a set."""
    return set(next(components((start,), neighbours)))


__all__ = ["component", "components"]

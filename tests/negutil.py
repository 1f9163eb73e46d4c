"""Oracle checks of DISTINCT against the global view (networkx is the judge of trees)."""

import networkx as nx

from conro.core.negotiation import DONE
from conro.core.tasks import make_task
from conro.sim.build import make_world


def negotiate(robot, tasks, seed=0, until=None, settle=0.0, **kw):
    """Run `robot`; tasks are (time, module, task name, priority).  Returns the world."""
    world = make_world(robot, seed=seed, **kw)
    for t, name, task, prio in tasks:
        world.schedule(settle + t, "task", (name, make_task(task, prio)))
    last = max((t for t, *_ in tasks), default=0.0)
    world.run(until if until is not None else settle + last + 20.0)
    return world


def parent_of(world, name):
    """Name of the module at the other end of `name`'s parent connector, or None."""
    i = world.index[name]
    neg = world.ctl[i].neg
    if neg is None or neg.parent < 0:
        return None
    q = world.peer[i * 4 + neg.parent]
    return world.names[q >> 2] if q >= 0 else "<unlinked>"


def check_component(world, component, given):
    """Assert the SPEC section 6 agreement on one component; returns its root's name.

    given: (task code, priority) of every task handed to a module of the component.
    """
    negs = {n: world.controller(n).neg for n in component}
    if not given:
        assert all(g is None or not g.task for g in negs.values()), "a task from nowhere"
        return None
    best = max(p for _, p in given)
    allowed = {code for code, p in given if p == best}
    keys = {g.key for g in negs.values()}
    assert len(keys) == 1, f"{len(keys)} trees remain in {component}"
    for name, g in negs.items():
        assert g.state == DONE, f"{name} was not told of the end"
        assert g.task in allowed and g.key[0] == best
        assert g.total == len(component), f"{name} believes {g.total} modules"
    roots = [n for n, g in negs.items() if g.root]
    assert len(roots) == 1, f"roots {roots}"
    tree = nx.Graph()
    tree.add_nodes_from(component)
    for name in component:
        p = parent_of(world, name)
        if name == roots[0]:
            assert p is None
        else:
            assert p in negs, f"{name}'s parent {p} is outside its component"
            tree.add_edge(name, p)
    assert nx.is_tree(tree), "the parent links do not form a spanning tree"
    for name in component:
        assert negs[name].depth == nx.shortest_path_length(tree, roots[0], name)
    return roots[0]

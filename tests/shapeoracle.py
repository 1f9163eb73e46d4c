"""SPEC section 6's gait classes, computed from the whole configuration with networkx.

Written from the contract's words, independently of the controller's counting: the test
oracle for the gait verdict.
"""

import networkx as nx

AXIAL, LATERAL = "axial", "lateral"


def graph(cfg, modules=None):
    g = nx.MultiGraph()
    g.add_nodes_from(modules if modules is not None else cfg.modules)
    for link in cfg.link_objects():
        male, letter, female = link
        if g.has_node(male) and g.has_node(female):
            g.add_edge(male, female, kind=AXIAL if letter == "f" else LATERAL, male=male, c=letter)
    return g


def classify(cfg, component):
    """The gait SPEC section 6 fixes for `component` (a list of module names) of cfg."""
    g = graph(cfg, component)
    lateral = [(u, v, d) for u, v, d in g.edges(data=True) if d["kind"] == LATERAL]
    n = g.number_of_nodes()
    if not lateral:
        if n == 1 or nx.is_tree(nx.Graph(g)) and g.number_of_edges() == n - 1:
            return "caterpillar"  # a chain of axial links (every module has one f, one b)
        if g.number_of_edges() == n and all(d == 2 for _, d in g.degree()):
            return "rolling"
        return "hold"
    if g.number_of_edges() != n - 1 or not nx.is_connected(g):
        return "hold"
    linked = {m: {d["c"] for _, _, d in g.edges(m, data=True) if d["male"] == m} for m in g}
    spine = {m for m, cs in linked.items() if {"l", "r"} <= cs}
    # every lateral link leaves a module of S
    if not spine or any(d["male"] not in spine for _, _, d in lateral):
        return "hold"
    # S is a chain of axial links
    s = g.subgraph(spine)
    if any(d["kind"] != AXIAL for _, _, d in s.edges(data=True)) or not nx.is_connected(s):
        return "hold"
    # each lateral link starts a leg; other axial chains hang from the spine's ends
    rest = g.copy()
    rest.remove_nodes_from(spine)
    for part in nx.connected_components(rest):
        p = g.subgraph(part)
        if any(d["kind"] != AXIAL for _, _, d in p.edges(data=True)):
            return "hold"
        ties = [(u, v, d) for u, v, d in g.edges(part, data=True) if (u in spine) != (v in spine)]
        if len(ties) != 1:
            return "hold"
    return {1: "butterfly", 2: "four-legged-walk", 3: "six-legged-walk"}.get(
        len(spine), "legged-walk"
    )


def spine_with_legs(spines, legs, tail=0, neck=0):
    """A spine of `spines` modules, leg lengths legs[i] = (left, right), a tail and a neck."""
    modules, links = [], []
    for i in range(1, spines + 1):
        modules.append(f"s{i}")
        if i > 1:
            links.append(f"s{i - 1}.f-s{i}.b")
        for side, length in zip("lr", legs[i - 1], strict=True):
            prev = f"s{i}.{side}"
            for k in range(1, length + 1):
                name = f"{side.upper()}{i}x{k}"
                modules.append(name)
                links.append(f"{prev}-{name}.b")
                prev = f"{name}.f"
    prev = "s1.b"
    for k in range(1, tail + 1):
        modules.append(f"T{k}")
        links.append(f"T{k}.f-{prev}")
        prev = f"T{k}.b"
    prev = f"s{spines}.f"
    for k in range(1, neck + 1):
        modules.append(f"N{k}")
        links.append(f"{prev}-N{k}.b")
        prev = f"N{k}.f"
    return {"modules": modules, "links": links}

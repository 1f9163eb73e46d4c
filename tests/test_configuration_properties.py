"""Property tests: random configurations are valid, their components agree with
networkx (the oracle), and they round-trip through conro.configuration."""

import networkx as nx
from hypothesis import given, settings
from hypothesis import strategies as st

import conro
from conro.model.random_shapes import random_configuration


@st.composite
def random_robots(draw):
    n = draw(st.integers(1, 40))
    trees = draw(st.integers(1, n))
    extra = draw(st.integers(0, trees if n > 1 else 0))
    seed = draw(st.integers(0, 2**32))
    return random_configuration(n, seed, extra_links=extra, trees=trees)


def oracle_components(config):
    g = nx.MultiGraph()
    g.add_nodes_from(config.modules)
    for text in config.links:
        male, female = text.split("-")
        g.add_edge(male.split(".")[0], female.split(".")[0])
    return sorted(sorted(c) for c in nx.connected_components(g))


def check_rules(config):
    used = set()
    for text in config.links:
        male, female = (end.split(".") for end in text.split("-"))
        assert male[1] in "lrf" and female[1] == "b"  # written male end first
        assert male[0] != female[0]  # no self link
        assert male[0] in config and female[0] in config
        for port in (tuple(male), tuple(female)):
            assert port not in used  # each connector carries at most one link
            used.add(port)


@settings(max_examples=150, deadline=None)
@given(random_robots())
def test_random_configurations_are_valid(config):
    check_rules(config)
    assert config.links == sorted(config.links)
    assert config.modules == sorted(config.modules)


@settings(max_examples=150, deadline=None)
@given(random_robots())
def test_components_match_networkx(config):
    assert config.components() == oracle_components(config)


@settings(max_examples=150, deadline=None)
@given(random_robots(), st.randoms(use_true_random=False))
def test_round_trip_through_the_public_api(config, rnd):
    modules, links = config.modules, config.links
    rnd.shuffle(modules)
    rnd.shuffle(links)
    # write some links female end first: the order of the two ends is free
    links = ["-".join(reversed(t.split("-"))) if rnd.random() < 0.5 else t for t in links]
    again = conro.configuration({"modules": modules, "links": links})
    assert again == config
    assert (again.modules, again.links) == (config.modules, config.links)
    assert again.components() == config.components()


@settings(max_examples=100, deadline=None)
@given(random_robots(), st.data())
def test_removing_and_restoring_a_link(config, data):
    if not config.links:
        return
    link = data.draw(st.sampled_from(config.links))
    cut = config.without_link(link)
    assert link not in cut.links and len(cut.links) == len(config.links) - 1
    assert cut.components() == oracle_components(cut)
    assert cut.with_link(link) == config


@settings(max_examples=100, deadline=None)
@given(random_robots(), st.data())
def test_removing_a_module_drops_exactly_its_links(config, data):
    module = data.draw(st.sampled_from(config.modules))
    smaller = config.without_module(module)
    assert smaller.modules == [m for m in config.modules if m != module]
    assert smaller.links == [t for t in config.links if module not in _ends(t)]
    assert smaller.components() == oracle_components(smaller)


def _ends(text):
    return [end.split(".")[0] for end in text.split("-")]

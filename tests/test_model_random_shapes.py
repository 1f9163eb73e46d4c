"""The seeded random configuration generator."""

import time

import pytest

from conro.model.errors import ConfigurationError
from conro.model.random_shapes import random_configuration, random_links, random_tree


def test_random_tree_is_a_valid_tree():
    c = random_tree(50, 3)
    assert len(c) == 50 and len(c.links) == 49
    assert c.components() == [c.modules]
    assert c.free_connectors("m1")[0] == "b"  # the root keeps its back connector free


def test_same_seed_same_robot_other_seed_other_robot():
    assert random_tree(30, 1) == random_tree(30, 1)
    assert random_tree(30, 1) != random_tree(30, 2)
    assert random_configuration(30, 5, extra_links=3) == random_configuration(30, 5, extra_links=3)


def test_extra_links_close_loops_or_merge_trees():
    c = random_configuration(40, 11, extra_links=4)
    assert len(c.links) == 40 - 5 + 4  # 5 trees by default, then 4 extra links
    full = random_configuration(40, 11, extra_links=3, trees=3)
    # every back connector used: each component holds exactly one cycle
    assert all(full.link_at(m, "b") is not None for m in full.modules)
    assert len(full.links) == len(full)


def test_trees_option_gives_a_forest():
    c = random_configuration(20, 0, trees=4)
    assert len(c.components()) == 4 and len(c.links) == 16


@pytest.mark.parametrize(
    "kwargs, reason",
    [
        ({"n": 0}, "size"),
        ({"n": 5, "extra_links": 3, "trees": 2}, "extra_links"),
        ({"n": 5, "trees": 6}, "trees"),
        ({"n": 1, "extra_links": 1}, "at least 2 modules"),
    ],
)
def test_bad_arguments(kwargs, reason):
    with pytest.raises(ConfigurationError, match=reason):
        random_links(**kwargs)


def test_linear_time():
    # 200k modules in well under the time a quadratic generator would need.
    start = time.perf_counter()
    names, links = random_links(200_000, 1, extra_links=5)
    assert time.perf_counter() - start < 5.0
    assert len(names) == 200_000 and len(links) == 200_000 - 6 + 5

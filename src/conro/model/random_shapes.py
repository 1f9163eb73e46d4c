"""Seeded random CONRO configurations for tests and benchmarks.

Trees grow by the rule that makes every result valid by construction: a new module's
back connector docks onto a free male connector of a module already placed.  Free male
ports are kept in a list with swap-remove, so each step is O(1) and a million-module
robot takes seconds.  Extra links then join a still-free back connector (a tree root) to
a free male connector of another module, which closes loops or merges trees.
"""

import random

from conro.model._bulk import gc_paused
from conro.model.configuration import Configuration
from conro.model.errors import ConfigurationError
from conro.model.links import Link

_MALE_LETTERS = ("l", "r", "f")


def _rng(seed: int | random.Random) -> random.Random:
    # Accept a Random so callers (hypothesis, benchmarks) can thread one generator through.
    return seed if isinstance(seed, random.Random) else random.Random(seed)


def random_links(
    n: int,
    seed: int | random.Random = 0,
    extra_links: int = 0,
    trees: int | None = None,
    prefix: str = "m",
) -> tuple[list[str], list[Link]]:
    """(module names, Links) of a random valid configuration of `n` modules.

    The result is a forest of `trees` random trees (default: extra_links + 1, so at
    least one back connector stays free) plus `extra_links` links from free back
    connectors of tree roots to random free male connectors of other modules.
    Modules are named prefix1..prefixN.
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ConfigurationError(f"random configuration size {n!r} is not a whole number >= 1")
    if trees is None:
        trees = min(n, extra_links + 1)
    if not 1 <= trees <= n:
        raise ConfigurationError(f"trees={trees!r} must be between 1 and n={n}")
    if not 0 <= extra_links <= trees:
        # Each extra link uses the back connector of a root; only roots have it free.
        raise ConfigurationError(
            f"extra_links={extra_links!r} must be between 0 and the number of trees ({trees})"
        )
    if extra_links and n < 2:
        raise ConfigurationError("extra links need at least 2 modules (no self links)")
    rng = _rng(seed)
    random = rng.random  # int(random() * k) is a uniform index, and much faster than randrange
    new = tuple.__new__  # Link._trusted without the call overhead, for a million links
    names = [f"{prefix}{i}" for i in range(1, n + 1)]
    links: list[Link] = []
    # Free male ports, encoded as 3 * module index + (0, 1, 2) for (l, r, f).
    free: list[int] = []
    with gc_paused():
        for i in range(n):
            if i >= trees:
                k = int(random() * len(free))
                port = free[k]
                free[k] = free[-1]  # swap-remove: O(1)
                free.pop()
                links.append(new(Link, (names[port // 3], _MALE_LETTERS[port % 3], names[i])))
            free += (3 * i, 3 * i + 1, 3 * i + 2)
        for root in rng.sample(range(trees), extra_links):
            while True:
                # Reject the root's own ports: at most 3 of the >= 2n + 1 free ones.
                k = int(random() * len(free))
                if free[k] // 3 != root:
                    break
            port = free[k]
            free[k] = free[-1]
            free.pop()
            links.append(new(Link, (names[port // 3], _MALE_LETTERS[port % 3], names[root])))
    return names, links


def random_tree(n: int, rng_seed: int | random.Random = 0) -> Configuration:
    """A random tree-shaped Configuration of `n` modules m1..mN, rooted at m1."""
    names, links = random_links(n, rng_seed)
    return Configuration(names, links)


def random_configuration(
    n: int, seed: int | random.Random = 0, extra_links: int = 0, trees: int | None = None
) -> Configuration:
    """A random valid Configuration: `trees` random trees plus `extra_links` loop or
    merging links (see random_links)."""
    names, links = random_links(n, seed, extra_links, trees)
    return Configuration(names, links)

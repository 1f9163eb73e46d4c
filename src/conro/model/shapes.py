"""The named shapes of the product contract, with their exact module names.

A shape is given as text: "quadruped", or "snake:5" for the sized ones, or "tree:N:S" for
the random tree of N modules drawn with seed S ("tree:N" is seed 0; a scenario gives it
its own seed, see `seeded`).  SHAPES is the table that `conro shapes` prints, so the CLI
and the builders cannot disagree.
"""

import re
from collections.abc import Callable
from typing import Any

from conro.model.configuration import Configuration
from conro.model.errors import ConfigurationError
from conro.model.links import Link
from conro.model.random_shapes import random_links

Built = tuple[list[str], list[Link]]  # (module names, links)


def _snake(n: int) -> Built:
    names = [f"m{i}" for i in range(1, n + 1)]
    return names, [Link._trusted(names[i], "f", names[i + 1]) for i in range(n - 1)]


def _loop(n: int) -> Built:
    names, links = _snake(n)
    return names, links + [Link._trusted(names[-1], "f", names[0])]


def _legged(spine: int) -> Built:
    # Spine s1..sK joined front to back, with a left leg Li and a right leg Ri on each si.
    names: list[str] = []
    links: list[Link] = []
    for i in range(1, spine + 1):
        s, left, right = f"s{i}", f"L{i}", f"R{i}"
        names += [s, left, right]
        links += [Link._trusted(s, "l", left), Link._trusted(s, "r", right)]
        if i > 1:
            links.append(Link._trusted(f"s{i - 1}", "f", s))
    return names, links


class Shape:
    """One entry of the shape table."""

    __slots__ = (
        "name",
        "usage",
        "min_size",
        "seeded",
        "modules",
        "links",
        "description",
        "_build",
    )

    def __init__(
        self,
        name: str,
        usage: str,
        min_size: int | None,
        modules: str,
        links: str,
        description: str,
        build: Callable[..., Built],
        seeded: bool = False,
    ) -> None:
        self.name = name
        self.usage = usage  # how it is written: "snake:N", "quadruped" or "tree:N[:S]"
        self.min_size = min_size  # None for shapes that take no size
        self.seeded = seeded  # takes an optional seed after the size
        self.modules = modules  # module count, as text ("N" for sized shapes)
        self.links = links  # link count, as text
        self.description = description
        self._build = build

    def build(self, size: int | None = None, seed: int = 0) -> Configuration:
        if self.seeded:
            names, links = self._build(size, seed)
        else:
            names, links = self._build(size) if self.min_size is not None else self._build()
        return Configuration(names, links)


SHAPES = {
    "snake": Shape(
        name="snake",
        usage="snake:N",
        min_size=1,
        modules="N",
        links="N-1",
        description="chain m1..mN, m{i}.f-m{i+1}.b; m1 is the head",
        build=_snake,
    ),
    "quadruped": Shape(
        name="quadruped",
        usage="quadruped",
        min_size=None,
        modules="6",
        links="5",
        description="spine s1-s2, legs L1, R1 on s1 and L2, R2 on s2",
        build=lambda: _legged(2),
    ),
    "hexapod": Shape(
        name="hexapod",
        usage="hexapod",
        min_size=None,
        modules="9",
        links="8",
        description="spine s1-s2-s3, legs Li, Ri on each si",
        build=lambda: _legged(3),
    ),
    "tshape": Shape(
        name="tshape",
        usage="tshape",
        min_size=None,
        modules="3",
        links="2",
        description="s1 with L1 on its left and R1 on its right connector",
        build=lambda: (
            ["s1", "L1", "R1"],
            [Link._trusted("s1", "l", "L1"), Link._trusted("s1", "r", "R1")],
        ),
    ),
    "loop": Shape(
        name="loop",
        usage="loop:N",
        min_size=2,
        modules="N",
        links="N",
        description="ring m1..mN, m{i}.f-m{i+1}.b and mN.f-m1.b",
        build=_loop,
    ),
    "tree": Shape(
        name="tree",
        usage="tree:N[:S]",
        min_size=1,
        modules="N",
        links="N-1",
        description="random tree m1..mN drawn with seed S (a scenario's seed if no S); "
        "m1 is the root",
        build=random_links,
        seeded=True,
    ),
}

_USAGES = ", ".join(shape.usage for shape in SHAPES.values())


def _whole(spec: str, what: str, text: str, least: int) -> int:
    # Digits only: no signs, spaces or underscores that int() would quietly accept.
    if not re.fullmatch(r"[0-9]+", text):
        raise ConfigurationError(
            f"shape {spec!r}: {what} {text!r} is not a whole number >= {least}"
        )
    return int(text)


def parse_shape(spec: object) -> tuple[Shape, int | None, int | None]:
    """(Shape, size or None, seed or None) from text such as 'snake:5' or 'tree:100:3';
    ConfigurationError naming it."""
    if not isinstance(spec, str):
        raise ConfigurationError(f"shape {spec!r} is not a string (expected one of {_USAGES})")
    name, sep, size_text = spec.partition(":")
    shape = SHAPES.get(name)
    if shape is None:
        raise ConfigurationError(f"unknown shape {spec!r} (expected one of {_USAGES})")
    if shape.min_size is None:
        if sep:
            raise ConfigurationError(f"shape {spec!r} takes no size: write {shape.usage!r}")
        return shape, None, None
    if not sep:
        raise ConfigurationError(f"shape {spec!r} needs a size: write {shape.usage!r}")
    seed = None
    if shape.seeded:
        size_text, sep, seed_text = size_text.partition(":")
        if sep:
            seed = _whole(spec, "seed", seed_text, 0)
    size = _whole(spec, "size", size_text, shape.min_size)
    if size < shape.min_size:
        raise ConfigurationError(
            f"shape {spec!r}: size must be >= {shape.min_size} for {shape.usage}"
        )
    return shape, size, seed


def shape(spec: object) -> Configuration:
    """The Configuration of a shape given as text, e.g. shape('snake:5')."""
    s, size, seed = parse_shape(spec)
    return s.build(size, seed or 0)


def seeded(spec: Any, seed: int) -> Any:
    """A scenario's robot spec with its seed filled in: 'tree:N' becomes 'tree:N:seed', so
    that a sweep over seeds draws a new tree each time.  Anything else is returned as is."""
    if isinstance(spec, str):
        s = SHAPES.get(spec.partition(":")[0])
        if s is not None and s.seeded and spec.count(":") == 1:
            return f"{spec}:{seed}"
    return spec

"""Glue from the model (names, Link objects) to the world's port numbers."""

from collections.abc import Mapping
from typing import Any

from ..core.params import LinkParams
from ..core.ports import B, index
from ..core.rules import RuleTable
from ..model import Configuration, Link, configuration, parse_link
from ..rules import default_rules
from .observer import Observer
from .world import PortLink, World


def link_ports(link: str | Link) -> PortLink:
    """(male module, male connector, female module, back connector) of a link or its text."""
    link = parse_link(link)
    return (link[0], index(link[1]), link[2], B)


def make_world(
    robot: Configuration | str | Mapping[str, Any],
    params: LinkParams | None = None,
    seed: int = 0,
    observer: Observer | None = None,
    rules: RuleTable | None = None,
    **kw: Any,
) -> World:
    """A world hosting one controller per module of `robot` (a Configuration or a spec).

    rules: a RuleTable; default: the package's default decision rules.
    """
    cfg = robot if isinstance(robot, Configuration) else configuration(robot)
    links = (link_ports(link) for link in cfg.iter_links())
    if rules is None:
        rules = default_rules()
    return World(
        cfg.modules,
        links,
        params or LinkParams(),
        seed=seed,
        observer=observer,
        rules=rules,
        **kw,
    )


def schedule(world: World, t: float, what: str, arg: Any) -> None:
    """world.schedule with links given as text: attach/detach 'A.f-B.b', add (name, [links])."""
    if what in ("attach", "detach"):
        arg = link_ports(arg)
    elif what == "add":
        name, links = arg
        arg = (name, [link_ports(link) for link in links])
    world.schedule(t, what, arg)

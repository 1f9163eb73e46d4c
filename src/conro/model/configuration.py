"""Configurations: named modules and the links between them.

A Configuration is immutable and always valid: every constructor and every "with/without"
method checks the rules and raises ConfigurationError naming the offending item.  It is
the observer's global view; controllers never see it.

Storage is one 4-slot list per module (slot c holds the Link on connector number c, or
None).  That answers "what is on this connector" in O(1), detects a connector used twice
while building, and stays linear for million-module robots.  Slot lists are never
mutated once a Configuration is built, so derived configurations share the untouched
ones (copy-on-write).
"""

from collections.abc import Iterable, Iterator, Mapping
from typing import Any, NoReturn

from conro.core.ports import FEMALE, MALES, NAMES
from conro.model._bulk import gc_paused
from conro.model.connectors import check_letter
from conro.model.errors import ConfigurationError
from conro.model.graph import components
from conro.model.links import Link, parse_link
from conro.model.names import check_module_name

__all__ = ["Configuration", "ConfigurationError"]

_INDEX = {letter: i for i, letter in enumerate(NAMES)}

Slot = list[Link | None]  # a module's connectors by number: the Link on each, or None


class Configuration:
    """A valid set of named modules and links.

    `modules` and `links` are sorted lists (links as canonical text, male end first);
    `components()` gives the connected components.
    """

    __slots__ = ("_slots", "_nlinks", "_cache")

    def __init__(self, modules: Iterable[str] = (), links: Iterable[str | Link] = ()) -> None:
        if isinstance(modules, str):
            raise ConfigurationError(f"modules must be a list of names, not the string {modules!r}")
        if isinstance(links, str):
            raise ConfigurationError(f"links must be a list of links, not the string {links!r}")
        slots: dict[str, Slot] = {}
        self._slots = slots
        self._nlinks = 0
        self._cache: dict[str, Any] = {}
        # Each name once: a link parsed from its text gets its ends' names from the module
        # list, instead of two strings of its own.  (Not sys.intern: the interpreter's
        # table of interned strings never shrinks, 38 bytes a module of a big robot.)
        canon: dict[str, str] = {}
        with gc_paused():
            for name in modules:
                check_module_name(name)
                if name in slots:
                    raise ConfigurationError(f"duplicate module name {name!r}")
                slots[name] = [None, None, None, None]
                canon[name] = name
            attach = self._attach
            for item in links:
                link = item if type(item) is Link else parse_link(item)
                male, female = canon.get(link[0]), canon.get(link[2])
                if male is not None and female is not None:
                    link = Link._trusted(male, link[1], female)
                attach(link, item)

    @classmethod
    def _wrap(cls, slots: dict[str, Slot], nlinks: int) -> "Configuration":
        self = object.__new__(cls)
        self._slots = slots
        self._nlinks = nlinks
        self._cache = {}
        return self

    @classmethod
    def from_dict(cls, spec: Mapping[str, Any]) -> "Configuration":
        """From {"modules": [...], "links": [...]} ("links" may be left out)."""
        if not isinstance(spec, Mapping):
            raise ConfigurationError(
                f"a configuration is a dict with 'modules' and 'links', not {spec!r}"
            )
        for key in spec:
            if key not in ("modules", "links"):
                raise ConfigurationError(
                    f"unknown key {key!r} in configuration (expected 'modules' and 'links')"
                )
        if "modules" not in spec:
            raise ConfigurationError("configuration has no 'modules' list")
        modules, links = spec["modules"], spec.get("links", [])
        if not isinstance(modules, list | tuple):
            raise ConfigurationError(f"'modules' must be a list of names, not {modules!r}")
        if not isinstance(links, list | tuple):
            raise ConfigurationError(f"'links' must be a list of links, not {links!r}")
        return cls(modules, links)

    # -- building blocks ------------------------------------------------------------

    def _attach(self, link: Link, given: object = None) -> None:
        """Record `link` in the (still private, mutable) slot lists."""
        slots = self._slots
        male, c, female = link
        male_slot, female_slot = slots.get(male), slots.get(female)
        i = _INDEX[c]
        if male_slot is None or female_slot is None or male_slot[i] or female_slot[FEMALE]:
            self._refuse(link, given)
        male_slot[i] = link
        female_slot[FEMALE] = link
        self._nlinks += 1

    def _refuse(self, link: Link, given: object) -> NoReturn:
        """Raise the error that explains why `link` cannot be attached (the slow path)."""
        slots = self._slots
        given = str(link) if given is None else str(given)
        male, c, female = link
        for name in (male, female):
            if name not in slots:
                raise ConfigurationError(f"link {given!r} names unknown module {name!r}")
        for name, i in ((male, _INDEX[c]), (female, FEMALE)):
            old = slots[name][i]
            if old is not None:
                if old == link:
                    raise ConfigurationError(f"link {given!r} is given twice")
                raise ConfigurationError(
                    f"connector {name}.{NAMES[i]} is used by two links: {str(old)!r} and {given!r}"
                )
        raise AssertionError("_refuse called for an attachable link")

    def _check_module(self, name: str) -> Slot:
        if name not in self._slots:
            raise ConfigurationError(f"unknown module {name!r}")
        return self._slots[name]

    def _iter_links(self) -> Iterator[Link]:
        # Each link sits in exactly one male slot of its male module.
        for slot in self._slots.values():
            for i in MALES:
                if (link := slot[i]) is not None:
                    yield link

    # -- the public view: modules, links, components -------------------------------

    @property
    def modules(self) -> list[str]:
        """Sorted list of module names (a fresh list: callers may modify it)."""
        if "modules" not in self._cache:
            self._cache["modules"] = sorted(self._slots)
        return list(self._cache["modules"])

    @property
    def links(self) -> list[str]:
        """Sorted list of canonical link texts, male end first: 'm1.f-m2.b'."""
        if "links" not in self._cache:
            self._cache["links"] = sorted(str(link) for link in self._iter_links())
        return list(self._cache["links"])

    def components(self) -> list[list[str]]:
        """Connected components: a sorted list of sorted lists of module names."""
        slots = self._slots

        def neighbours(m: str) -> list[str]:
            return [link[2] if link[0] == m else link[0] for link in slots[m] if link is not None]

        return sorted(sorted(comp) for comp in components(slots, neighbours))

    # -- helpers for hosts and observers -------------------------------------------

    def iter_links(self) -> Iterator[Link]:
        """The Link objects, unsorted (in a fixed order): cheaper than link_objects()."""
        return self._iter_links()

    def link_objects(self) -> list[Link]:
        """The Link objects, in the order of `.links`."""
        return sorted(self._iter_links(), key=str)

    def neighbours(self, module: str) -> dict[str, tuple[str, str]]:
        """{connector letter: (other module, other connector letter)} for linked connectors."""
        result = {}
        for i, link in enumerate(self._check_module(module)):
            if link is not None:
                if i == FEMALE:
                    result[NAMES[i]] = (link[0], link[1])
                else:
                    result[NAMES[i]] = (link[2], NAMES[FEMALE])
        return result

    def link_at(self, module: str, connector: str) -> Link | None:
        """The Link on `module`'s connector (a letter), or None if it is free."""
        slot = self._check_module(module)
        return slot[_INDEX[check_letter(connector)]]

    def free_connectors(self, module: str) -> list[str]:
        """Letters of `module`'s connectors that carry no link, in b, l, r, f order."""
        return [NAMES[i] for i, link in enumerate(self._check_module(module)) if link is None]

    def component_of(self, module: str) -> list[str]:
        """Sorted names of the modules connected to `module` (itself included)."""
        self._check_module(module)
        for comp in self.components():
            if module in comp:
                return comp
        raise AssertionError("unreachable")

    def has_link(self, link: str | Link) -> bool:
        link = parse_link(link)
        slot = self._slots.get(link[0])
        return slot is not None and slot[_INDEX[link[1]]] == link

    def to_dict(self) -> dict[str, list[str]]:
        """{"modules": [...], "links": [...]}: what `from_dict` (and conro.configuration) take."""
        return {"modules": self.modules, "links": self.links}

    # -- derived configurations (each validated, self unchanged) -------------------

    def with_link(self, link: str | Link) -> "Configuration":
        link = parse_link(link)
        slots = dict(self._slots)
        new = Configuration._wrap(slots, self._nlinks)
        for name in (link[0], link[2]):
            if name in slots:
                slots[name] = list(slots[name])
        new._attach(link)
        return new

    def without_link(self, link: str | Link) -> "Configuration":
        given = link
        link = parse_link(link)
        if not self.has_link(link):
            raise ConfigurationError(f"link {str(given)!r} is not in the configuration")
        slots = dict(self._slots)
        male, female = list(slots[link[0]]), list(slots[link[2]])
        male[_INDEX[link[1]]] = None
        female[FEMALE] = None
        slots[link[0]], slots[link[2]] = male, female
        return Configuration._wrap(slots, self._nlinks - 1)

    def with_module(self, name: str, links: str | Iterable[str | Link] = ()) -> "Configuration":
        """A new module `name`, joined by `links` (each must have `name` as one end)."""
        check_module_name(name)
        if name in self._slots:
            raise ConfigurationError(f"duplicate module name {name!r}")
        if isinstance(links, str):
            links = [links]
        slots = dict(self._slots)
        slots[name] = [None, None, None, None]
        new = Configuration._wrap(slots, self._nlinks)
        for item in links:
            link = parse_link(item)
            if name not in (link[0], link[2]):
                raise ConfigurationError(
                    f"link {str(item)!r} of new module {name!r} does not join {name!r}"
                )
            other = link[2] if link[0] == name else link[0]
            if other in slots:
                slots[other] = list(slots[other])
            new._attach(link, item)
        return new

    def without_module(self, name: str) -> "Configuration":
        """The configuration without module `name` and all its links."""
        slot = self._check_module(name)
        slots = dict(self._slots)
        del slots[name]
        removed = 0
        for i, link in enumerate(slot):
            if link is not None:
                other = link[2] if i != FEMALE else link[0]
                other_slot = list(slots[other])
                other_slot[FEMALE if i != FEMALE else _INDEX[link[1]]] = None
                slots[other] = other_slot
                removed += 1
        return Configuration._wrap(slots, self._nlinks - removed)

    # -- value behaviour -------------------------------------------------------------

    def __len__(self) -> int:
        return len(self._slots)

    def __contains__(self, module: object) -> bool:
        return module in self._slots

    @property
    def link_count(self) -> int:
        return self._nlinks

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Configuration):
            return NotImplemented
        return self._slots == other._slots

    def __hash__(self) -> int:
        if "hash" not in self._cache:
            self._cache["hash"] = hash((frozenset(self._slots), frozenset(self._iter_links())))
        return self._cache["hash"]

    def __repr__(self) -> str:
        if len(self._slots) <= 12:
            return f"Configuration(modules={self.modules!r}, links={self.links!r})"
        return f"<Configuration: {len(self._slots)} modules, {self._nlinks} links>"

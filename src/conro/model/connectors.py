"""Connector letters, the female/male rule, and ports (module, connector).

The numbering itself is owned by conro.core.ports (the controller uses the numbers);
this module only adds the letter-level view that users, links and observers use.
"""

from typing import NamedTuple

from conro.core.ports import CONNECTORS, FEMALE, MALES, NAMES, B, F, L, R, index, is_male
from conro.model.errors import ConfigurationError
from conro.model.names import check_module_name

__all__ = [
    "B",
    "L",
    "R",
    "F",
    "CONNECTORS",
    "FEMALE",
    "MALES",
    "NAMES",
    "LETTERS",
    "FEMALE_LETTER",
    "MALE_LETTERS",
    "index",
    "is_male",
    "letter",
    "is_male_letter",
    "check_letter",
    "Port",
    "parse_port",
]

LETTERS = tuple(NAMES)  # ('b', 'l', 'r', 'f'), in connector-number order
FEMALE_LETTER = NAMES[FEMALE]  # 'b'
MALE_LETTERS = tuple(NAMES[c] for c in MALES)  # ('l', 'r', 'f')


def letter(c: int) -> str:
    """Letter of connector number `c`."""
    return NAMES[c]


def check_letter(text: object) -> str:
    """Return `text` if it is a connector letter, else raise ConfigurationError naming it."""
    if not isinstance(text, str) or len(text) != 1 or text not in NAMES:
        raise ConfigurationError(
            f"unknown connector {text!r} (expected one of {', '.join(LETTERS)})"
        )
    return text


def is_male_letter(text: object) -> bool:
    return is_male(index(check_letter(text)))


class _PortFields(NamedTuple):
    module: str
    connector: str  # the letter


class Port(_PortFields):
    """One connector of one named module, e.g. Port('m1', 'f'), written 'm1.f'.

    A named tuple so that ports are cheap, immutable, hashable and sortable; the subclass
    checks the fields (a NamedTuple class cannot define __new__ itself).
    """

    __slots__ = ()

    def __new__(cls, module: object, connector: object) -> "Port":
        return tuple.__new__(cls, (check_module_name(module), check_letter(connector)))

    @property  # (it hides tuple.index: a Port is not searched, its connector is named)
    def index(self) -> int:  # type: ignore[override]
        """The connector number used by the controller (conro.core.ports)."""
        return NAMES.index(self[1])

    @property
    def is_male(self) -> bool:
        return self[1] != FEMALE_LETTER

    def __str__(self) -> str:
        return f"{self[0]}.{self[1]}"

    def __repr__(self) -> str:
        return f"Port({str(self)!r})"


def parse_port(text: object) -> Port:
    """Port from 'module.c'; ConfigurationError naming the text otherwise."""
    if not isinstance(text, str) or text.count(".") != 1:
        raise ConfigurationError(f"malformed port {text!r}: expected module.connector, e.g. 'm1.f'")
    module, connector = text.split(".")
    return Port(module, connector)

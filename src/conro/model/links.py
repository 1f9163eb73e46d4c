"""Links and their notation `A.f-B.b`.

A link always joins a male connector (l, r, f) of one module to the back connector (b)
of another, so it is fully described by (male module, male connector, female module).
Storing it that way makes each physical link have exactly one representation, and its
canonical text is written male end first: "m1.f-m2.b".
"""

import re
from typing import NamedTuple

from conro.core.ports import NAMES
from conro.model.connectors import FEMALE_LETTER, LETTERS, MALE_LETTERS, Port
from conro.model.errors import ConfigurationError
from conro.model.names import NAME_PATTERN, is_module_name

_RULE = (
    "a link joins a male connector (l, r or f) of one module to the back connector (b) of another"
)


class _LinkFields(NamedTuple):
    male_module: str
    male_connector: str  # letter of the male connector: 'l', 'r' or 'f'
    female_module: str


class Link(_LinkFields):
    """An immutable link: (male module, male connector letter, female module).

    A named tuple: cheap (a robot may have a million links), hashable, and usable as a
    dict key; the subclass checks the fields (a NamedTuple class cannot define __new__
    itself).  Build one from text with `parse_link`.
    """

    __slots__ = ()

    def __new__(cls, male_module: str, male_connector: str, female_module: str) -> "Link":
        text = f"{male_module}.{male_connector}-{female_module}.{FEMALE_LETTER}"
        for name in (male_module, female_module):
            if not is_module_name(name):
                raise ConfigurationError(f"link {text!r} has an invalid module name {name!r}")
        if male_connector not in MALE_LETTERS:
            raise ConfigurationError(
                f"link {text!r}: {male_connector!r} is not a male connector (expected l, r or f)"
            )
        if male_module == female_module:
            raise ConfigurationError(f"link {text!r} joins module {male_module} to itself")
        return tuple.__new__(cls, (male_module, male_connector, female_module))

    @classmethod
    def _trusted(cls, male_module: str, male_connector: str, female_module: str) -> "Link":
        """Build without checks: for generators that construct only valid links."""
        return tuple.__new__(cls, (male_module, male_connector, female_module))

    @property
    def male_index(self) -> int:
        """Connector number of the male end (conro.core.ports numbering)."""
        return NAMES.index(self[1])

    @property
    def male(self) -> Port:
        return Port(self[0], self[1])

    @property
    def female(self) -> Port:
        return Port(self[2], FEMALE_LETTER)

    @property
    def modules(self) -> tuple[str, str]:
        return (self[0], self[2])

    def end_at(self, module: str) -> str:
        """Connector letter by which `module` takes part in this link."""
        if module == self[0]:
            return self[1]
        if module == self[2]:
            return FEMALE_LETTER
        raise ConfigurationError(f"module {module!r} is not an end of link {str(self)!r}")

    def __str__(self) -> str:
        return f"{self[0]}.{self[1]}-{self[2]}.b"

    def __repr__(self) -> str:
        return f"Link({str(self)!r})"


def _split_end(text: str, end: str) -> tuple[str, str]:
    """(module, letter) of one end 'name.c' of the link `text`."""
    if end.count(".") != 1:
        raise ConfigurationError(
            f"malformed link {text!r}: expected A.c-B.c with connectors b, l, r, f, "
            "e.g. 'm1.f-m2.b'"
        )
    module, connector = end.split(".")
    if not is_module_name(module):
        raise ConfigurationError(f"link {text!r} has an invalid module name {module!r}")
    if connector not in LETTERS:
        raise ConfigurationError(
            f"link {text!r} names unknown connector {connector!r} (expected one of b, l, r, f)"
        )
    return module, connector


# The canonical text 'A.c-B.b' (male end first: how links are written and stored), names
# by names.py's rule: one match instead of the checks below, for the million links of a
# big robot's file (0.6 µs a link instead of 1.4).  Anything else takes the checks' path.
_CANONICAL = re.compile(
    rf"({NAME_PATTERN})\.([{''.join(MALE_LETTERS)}])-({NAME_PATTERN})\.{FEMALE_LETTER}"
)


def parse_link(text: object) -> Link:
    """Canonical Link from 'A.c-B.c' in either order; ConfigurationError naming the text."""
    if type(text) is str:
        m = _CANONICAL.fullmatch(text)
        if m is not None:
            male, c, female = m.groups()
            if male != female:
                return Link._trusted(male, c, female)
    if isinstance(text, Link):
        return text
    if not isinstance(text, str):
        raise ConfigurationError(f"link {text!r} is not a string like 'm1.f-m2.b'")
    if text.count("-") != 1:  # module names cannot contain '-', so exactly one
        raise ConfigurationError(
            f"malformed link {text!r}: expected A.c-B.c with connectors b, l, r, f, "
            "e.g. 'm1.f-m2.b'"
        )
    first, second = text.split("-")
    (m1, c1), (m2, c2) = _split_end(text, first), _split_end(text, second)
    female1, female2 = c1 == FEMALE_LETTER, c2 == FEMALE_LETTER
    if female1 and female2:
        raise ConfigurationError(
            f"link {text!r} joins two female connectors ({m1}.b and {m2}.b): {_RULE}"
        )
    if not female1 and not female2:
        raise ConfigurationError(
            f"link {text!r} joins two male connectors ({m1}.{c1} and {m2}.{c2}): {_RULE}"
        )
    if m1 == m2:
        raise ConfigurationError(f"link {text!r} joins module {m1} to itself")
    if female1:
        return Link._trusted(m2, c2, m1)
    return Link._trusted(m1, c1, m2)


def link_text(link: object) -> str:
    """Canonical text of a link given as text or Link."""
    return str(parse_link(link))

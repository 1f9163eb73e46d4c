"""The rule for module names.

Names exist for users and observers only (controllers never see them).  They must be
usable inside the link notation `A.f-B.b`, so they may not contain the two separators
'.' and '-', nor whitespace (which would make scenario files ambiguous).
"""

import re
from typing import TypeGuard

from conro.model.errors import ConfigurationError

NAME_PATTERN = r"[^\s.\-]+"  # (links.py matches canonical link texts with it)
_NAME = re.compile(NAME_PATTERN)


def is_module_name(name: object) -> TypeGuard[str]:
    return isinstance(name, str) and _NAME.fullmatch(name) is not None


def check_module_name(name: object) -> str:
    """Return `name` if it is a valid module name, else raise ConfigurationError naming it."""
    if not is_module_name(name):
        raise ConfigurationError(
            f"invalid module name {name!r}: a name is a non-empty string without '.', '-' or "
            "whitespace"
        )
    return name

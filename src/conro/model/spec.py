"""`configuration(spec)`: the one entry point that turns user input into a Configuration."""

from collections.abc import Mapping
from typing import Any

from conro.model.configuration import Configuration
from conro.model.errors import ConfigurationError
from conro.model.shapes import shape


def configuration(spec: Configuration | str | Mapping[str, Any]) -> Configuration:
    """Configuration from a shape string ('snake:5') or {"modules": [...], "links": [...]}.

    An existing Configuration is returned as is, so callers can accept either.
    """
    if isinstance(spec, Configuration):
        return spec
    if isinstance(spec, str):
        return shape(spec)
    if isinstance(spec, Mapping):
        return Configuration.from_dict(spec)
    raise ConfigurationError(
        "a configuration is a shape such as 'snake:5' or a dict with 'modules' and "
        f"'links', not {spec!r}"
    )
